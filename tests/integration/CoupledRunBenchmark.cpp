// Benchmark (not a test): the cost of the three processes and ZeroMQ against the same coupled run
// in one process. Both run the scene given by FLEXDIE_BENCH_SCENE (default: coarse scene A,
// tests/integration/scenes/coarse_scene_a.textproto) to its end: in-process with local
// participants (no channel, no wire format), with in-memory channels, with ZeroMQ inproc:// and
// with ZeroMQ ipc://, and flexdie-coupler
// --launch (three processes over ipc://). Each iteration is a whole run: 3, or
// FLEXDIE_BENCH_ITERATIONS (1 lets a script alternate single runs, the fairest comparison on a
// machine whose speed drifts). `./flexdie bench` reads the JSON output.
#include <benchmark/benchmark.h>
#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <string>

#include "base/ProcessMemory.hpp"
#include "coupler/InProcessRun.hpp"
#include "die_efgm/DieModel.hpp"
#include "protocol/DieBlock.hpp"
#include "protocol/SceneLoader.hpp"
#include "protocol/SheetBlock.hpp"
#include "sheet_fem/SheetModel.hpp"
#include "tests/fixtures/TestTree.hpp"

namespace {

std::string scenePath() {
  const char* scene = std::getenv("FLEXDIE_BENCH_SCENE");
  return scene ? scene
               : flexdie::test::sourceTree() + "/tests/integration/scenes/coarse_scene_a.textproto";
}

std::string scratch(const char* name) {
  return (std::filesystem::temp_directory_path() /
          ("flexdie_bench_" + std::to_string(::getpid()) + "_" + name))
      .string();
}

void inProcess(benchmark::State& state, flexdie::InProcessTransport transport) {
  flexdie::retainFreedMemory();  // as every process's main does
  const flexdie::SceneParameters scene = flexdie::loadScene(scenePath());
  long increments = 0;
  for (auto _ : state) {
    flexdie::SheetModel sheet(flexdie::readSheetBlock(scene.source_file, "sheet"), scene);
    flexdie::DieModel die(flexdie::readDieBlock(scene.source_file, "die"), scene);
    increments = flexdie::runInProcess(scene, {{"sheet", &sheet}, {"die", &die}}, transport,
                                       scratch("inprocess"));
  }
  state.counters["increments"] = double(increments);
}

void BM_InProcessDirect(benchmark::State& state) {
  inProcess(state, flexdie::InProcessTransport::Direct);
}
void BM_InProcessMemory(benchmark::State& state) {
  inProcess(state, flexdie::InProcessTransport::Memory);
}
void BM_InProcessZmqInproc(benchmark::State& state) {
  inProcess(state, flexdie::InProcessTransport::ZmqInproc);
}
// ZeroMQ over ipc:// between threads: the three-process run's message path (I/O threads, the
// kernel's socket) without the process boundary. One run per process (Iterations(1) below):
// a later run in the same process can find its participants not connecting to the new ipc://
// endpoint, and a run always starts in a fresh process in practice.
void BM_InProcessZmqIpc(benchmark::State& state) {
  inProcess(state, flexdie::InProcessTransport::ZmqIpc);
}

void BM_ThreeProcesses(benchmark::State& state) {
  const std::string command = flexdie::test::buildTree() + "/bin/flexdie-coupler --scene " +
                              scenePath() + " --launch --output " + scratch("processes") +
                              " > /dev/null 2>&1";
  for (auto _ : state)
    if (std::system(command.c_str()) != 0) state.SkipWithError("flexdie-coupler failed");
}

int iterations() {
  const char* n = std::getenv("FLEXDIE_BENCH_ITERATIONS");
  return n ? std::max(1, std::atoi(n)) : 3;
}

}  // namespace

BENCHMARK(BM_InProcessDirect)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->Iterations(iterations());
BENCHMARK(BM_InProcessMemory)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->Iterations(iterations());
BENCHMARK(BM_InProcessZmqInproc)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->Iterations(iterations());
BENCHMARK(BM_InProcessZmqIpc)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(1);
BENCHMARK(BM_ThreeProcesses)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->Iterations(iterations());
BENCHMARK_MAIN();
