#include "coupler/InProcessRun.hpp"

#include <exception>
#include <filesystem>
#include <functional>
#include <memory>
#include <mutex>
#include <thread>

#include "base/Error.hpp"
#include "base/StateFile.hpp"
#include "base/Version.hpp"
#include "coupler/Coupler.hpp"
#include "coupler/LocalParticipant.hpp"
#include "protocol/InprocChannel.hpp"
#include "protocol/ParticipantAdmission.hpp"
#include "protocol/ParticipantClient.hpp"
#include "protocol/RunRecordWriter.hpp"
#include "protocol/ZmqChannel.hpp"

namespace flexdie {
namespace {

using Participants = std::vector<std::pair<std::string, CoupledParticipant*>>;

CouplerOptions optionsOf(const SceneParameters& scene, const std::string& output_folder,
                         const std::string& endpoint) {
  CouplerOptions options;
  options.run_id = scene.name;
  options.output_folder = output_folder;
  options.endpoint = endpoint;
  if (std::filesystem::exists(scene.source_file))
    options.scene_text = readStateFile(scene.source_file);  // kept in its checkpoints
  return options;
}

// The coupler's run with the participants `connect` gives it; run.json also after a failure,
// which is returned.
std::exception_ptr runCoupler(
    Coupler& coupler, const std::string& output_folder, long& increments,
    const std::function<std::vector<std::unique_ptr<ParticipantLink>>()>& connect) {
  try {
    coupler.setParticipants(connect());
    increments = coupler.run();
    writeRunRecord(coupler.record(true, "end condition reached"), output_folder + "/run.json");
    return nullptr;
  } catch (const std::exception& e) {
    coupler.abortAll(e.what());
    writeRunRecord(coupler.record(false, e.what()), output_folder + "/run.json");
    return std::current_exception();
  }
}

long runDirect(const SceneParameters& scene, const Participants& participants,
               const std::string& output_folder, InterfaceSolveObserver* observer) {
  Coupler coupler(scene, optionsOf(scene, output_folder, "direct"));
  coupler.setObserver(observer);
  long increments = 0;
  const std::exception_ptr failure = runCoupler(coupler, output_folder, increments, [&] {
    std::vector<std::unique_ptr<ParticipantLink>> links;
    for (const auto& [role, participant] : participants)
      links.push_back(std::make_unique<LocalParticipant>(
          role, *participant, output_folder, std::string("flexdie ") + kSoftwareVersion));
    return links;
  });
  if (failure) std::rethrow_exception(failure);
  return increments;
}

// Each participant's ParticipantClient on a thread of its own, over its channel.
std::vector<std::thread> serveParticipants(const SceneParameters& scene,
                                           const Participants& participants,
                                           std::vector<std::unique_ptr<Channel>>& ends,
                                           std::mutex& mutex, std::exception_ptr& failure) {
  std::vector<std::thread> threads;
  for (std::size_t i = 0; i < participants.size(); ++i)
    threads.emplace_back([&, i] {
      try {
        ParticipantClient client(*ends[i], scene.name, 0.0);
        client.connect(*participants[i].second);
        client.exchange(*participants[i].second);
        client.close();
      } catch (...) {
        std::lock_guard lock(mutex);
        if (!failure) failure = std::current_exception();
      }
      ends[i].reset();  // closing tells the coupler this side is gone
    });
  return threads;
}

long runOverChannels(const SceneParameters& scene, const Participants& participants,
                     InProcessTransport transport, const std::string& output_folder,
                     InterfaceSolveObserver* observer) {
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
  std::exception_ptr participant_failure, coupler_failure;
  std::vector<std::thread> threads =
      serveParticipants(scene, participants, participant_ends, mutex, participant_failure);
  long increments = 0;
  {
    Coupler coupler(scene,
                    optionsOf(scene, output_folder,
                              transport == InProcessTransport::Memory ? "memory" : endpoint));
    coupler.setObserver(observer);
    ParticipantAdmission admission(scene, scene.name, output_folder);
    coupler_failure = runCoupler(coupler, output_folder, increments, [&] {
      if (hub)
        for (std::size_t i = 0; i < participants.size(); ++i) {
          auto channel = hub->accept(scene.numerics.handshake_timeout_s);
          if (!channel) throw UserError("in-process participant did not connect");
          coupler_ends.push_back(std::move(channel));
        }
      try {
        admission.admitAll(std::move(coupler_ends));
      } catch (const std::exception& e) {
        admission.abortAll(e.what());
        throw;
      }
      return admission.participants();
    });
    for (auto& t : threads) t.join();  // before the coupler's ends of the channels close
  }
  if (coupler_failure) std::rethrow_exception(coupler_failure);
  if (participant_failure) std::rethrow_exception(participant_failure);
  return increments;
}

}  // namespace

long runInProcess(const SceneParameters& scene, const Participants& participants,
                  InProcessTransport transport, const std::string& output_folder,
                  InterfaceSolveObserver* observer) {
  if (transport == InProcessTransport::Direct)
    return runDirect(scene, participants, output_folder, observer);
  return runOverChannels(scene, participants, transport, output_folder, observer);
}

}  // namespace flexdie
