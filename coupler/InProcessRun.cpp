#include "coupler/InProcessRun.hpp"

#include <exception>
#include <filesystem>
#include <mutex>
#include <thread>

#include "base/Error.hpp"
#include "coupler/Coupler.hpp"
#include "protocol/InprocChannel.hpp"
#include "protocol/ParticipantClient.hpp"
#include "protocol/ZmqChannel.hpp"

namespace flexdie {

long runInProcess(const SceneParameters& scene,
                  const std::vector<std::pair<std::string, CoupledParticipant*>>& participants,
                  InProcessTransport transport, const std::string& output_folder) {
  // A new endpoint per run: a closed socket's ipc:// file is removed asynchronously, which could
  // remove the next run's file of the same name.
  static int run_counter = 0;
  const std::string run = std::to_string(++run_counter);
  const std::string endpoint = transport == InProcessTransport::ZmqIpc
                                   ? "ipc://" + output_folder + "/coupler-" + run + ".ipc"
                                   : "inproc://flexdie-" + scene.name + "-" + run;
  std::unique_ptr<ZmqRouterHub> hub;
  if (transport != InProcessTransport::Memory) {
    std::filesystem::create_directories(output_folder);
    hub = std::make_unique<ZmqRouterHub>(endpoint);
  }

  std::vector<std::unique_ptr<Channel>> coupler_ends, participant_ends;
  for (const auto& [role, participant] : participants) {
    if (transport == InProcessTransport::Memory) {
      auto [c, p] = InprocChannel::makePair(role);
      coupler_ends.push_back(std::move(c));
      participant_ends.push_back(std::move(p));
    } else {
      participant_ends.push_back(std::make_unique<ZmqChannel>(endpoint, role));
    }
  }

  std::mutex mutex;
  std::exception_ptr participant_failure;
  std::vector<std::thread> threads;
  for (std::size_t i = 0; i < participants.size(); ++i)
    threads.emplace_back([&, i] {
      try {
        ParticipantClient client(*participant_ends[i], scene.name, 0.0);
        client.connect(*participants[i].second);
        client.exchange(*participants[i].second);
        client.close();
      } catch (...) {
        std::lock_guard lock(mutex);
        if (!participant_failure) participant_failure = std::current_exception();
      }
      participant_ends[i].reset();  // closing tells the coupler this side is gone
    });

  CouplerOptions options;
  options.run_id = scene.name;
  options.output_folder = output_folder;
  options.endpoint = transport == InProcessTransport::Memory ? "memory" : endpoint;
  long increments = 0;
  std::exception_ptr coupler_failure;
  {
    Coupler coupler(scene, options);
    try {
      if (hub)
        for (std::size_t i = 0; i < participants.size(); ++i) {
          auto channel = hub->accept(scene.numerics.handshake_timeout_s);
          if (!channel) throw UserError("in-process participant did not connect");
          coupler_ends.push_back(std::move(channel));
        }
      coupler.handshake(std::move(coupler_ends));
      increments = coupler.run();
      coupler.writeRecord(true, "end condition reached");
    } catch (const std::exception& e) {
      coupler.abortAll(e.what());
      coupler.writeRecord(false, e.what());
      coupler_failure = std::current_exception();
    }
    for (auto& t : threads) t.join();
  }
  if (coupler_failure) std::rethrow_exception(coupler_failure);
  if (participant_failure) std::rethrow_exception(participant_failure);
  return increments;
}

}  // namespace flexdie
