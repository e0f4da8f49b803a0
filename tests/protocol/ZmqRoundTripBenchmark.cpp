// The floor under the three-process run: one ZeroMQ round trip (ROUTER <-> DEALER, as the coupler
// and a participant talk) of a message of N bytes each way, between two processes over ipc://
// and between two threads over ipc:// and inproc://. Wall time per round trip (the benchmark's
// real time per iteration); the child process or thread echoes every message.
//   build/bin/bench_zmq_round_trip --benchmark_filter=Process
#include <benchmark/benchmark.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <string>
#include <thread>
#include <zmq.hpp>

namespace {

std::string ipcEndpoint() {
  return "ipc:///tmp/flexdie_bench_rt_" + std::to_string(::getpid()) + ".ipc";
}

// Echoes `count` messages back on a DEALER connected to `endpoint`.
void echo(zmq::context_t& context, const std::string& endpoint, long count) {
  zmq::socket_t dealer(context, zmq::socket_type::dealer);
  dealer.set(zmq::sockopt::routing_id, "peer");
  dealer.connect(endpoint);
  dealer.send(zmq::str_buffer("ready"), zmq::send_flags::none);
  for (long i = 0; i < count; ++i) {
    zmq::message_t message;
    if (!dealer.recv(message)) return;
    dealer.send(message, zmq::send_flags::none);
  }
}

// The coupler's side: ROUTER bound, one message of `bytes` out and its echo back per iteration.
void pingPong(benchmark::State& state, zmq::context_t& context, zmq::socket_t& router) {
  zmq::message_t id, ready;
  (void)router.recv(id);
  (void)router.recv(ready);
  const std::string payload(size_t(state.range(0)), 'x');
  for (auto _ : state) {
    router.send(zmq::buffer(id.to_string()), zmq::send_flags::sndmore);
    router.send(zmq::buffer(payload), zmq::send_flags::none);
    zmq::message_t from, back;
    (void)router.recv(from);
    (void)router.recv(back);
    benchmark::DoNotOptimize(back.data());
  }
  (void)context;
  state.SetBytesProcessed(2 * state.iterations() * state.range(0));
}

void Process(benchmark::State& state) {
  const std::string endpoint = ipcEndpoint();
  const long count = state.max_iterations;
  const pid_t child = ::fork();
  if (child == 0) {  // a fresh context after fork, as a participant process has
    {
      zmq::context_t context;
      echo(context, endpoint, count);
    }
    std::_Exit(0);
  }
  {
    zmq::context_t context;
    zmq::socket_t router(context, zmq::socket_type::router);
    router.bind(endpoint);
    pingPong(state, context, router);
  }
  int status = 0;
  ::waitpid(child, &status, 0);
  ::unlink(endpoint.substr(6).c_str());
}

template <bool kInproc>
void Thread(benchmark::State& state) {
  const std::string endpoint = kInproc ? "inproc://flexdie_bench_rt" : ipcEndpoint();
  zmq::context_t context;
  zmq::socket_t router(context, zmq::socket_type::router);
  router.bind(endpoint);
  std::thread peer([&] { echo(context, endpoint, state.max_iterations); });
  pingPong(state, context, router);
  peer.join();
  if (!kInproc) ::unlink(endpoint.substr(6).c_str());
}

BENCHMARK(Process)->Arg(1024)->Arg(60 * 1024)->Unit(benchmark::kMicrosecond)->UseRealTime();
BENCHMARK(Thread<false>)->Arg(1024)->Arg(60 * 1024)->Unit(benchmark::kMicrosecond)->UseRealTime();
BENCHMARK(Thread<true>)->Arg(1024)->Arg(60 * 1024)->Unit(benchmark::kMicrosecond)->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
