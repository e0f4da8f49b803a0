// Google Benchmark of the sheet: one static-explicit increment of the hydraulic bulge (condense,
// recover, commit) in a plastic state, at 33 (scene A) and 132 (H6, 4x) elements, and the
// whole bulge to h = 30 at 33 elements.
#include <benchmark/benchmark.h>
#include "base/ResidualForceCorrection.hpp"

#include "SheetTestDriver.hpp"

namespace flexdie {
namespace {

void BM_BulgeIncrement(benchmark::State& state) {
  SheetModel model =
      test::sheetModel(test::al1060Scene(FollowerPressureControl::PoleRise, state.range(0)));
  IncrementLoad trial;
  trial.control_increment = 0.2;
  test::driveLone(model, trial, "h", {10.0});
  long k = model.committedIncrements();
  double last_r_min = 1;
  for (auto _ : state) {
    IncrementLoad load = trial;
    load.increment = ++k;
    load.residual_step_fraction = residualStepFraction(last_r_min);
    model.condense(load);
    const Recovery rec = model.recover(Eigen::VectorXd());
    double r = 1;
    for (const StepLimit& l : rec.limits) r = std::min(r, l.value);
    benchmark::DoNotOptimize(model.commit(r));
    last_r_min = r;
  }
}
BENCHMARK(BM_BulgeIncrement)->Arg(33)->Arg(132)->Unit(benchmark::kMicrosecond);

void BM_WholeBulge(benchmark::State& state) {
  for (auto _ : state) {
    SheetModel model = test::sheetModel(test::al1060Scene(FollowerPressureControl::PoleRise));
    IncrementLoad trial;
    trial.control_increment = 0.2;
    benchmark::DoNotOptimize(test::driveLone(model, trial, "h", {30.0}));
  }
}
BENCHMARK(BM_WholeBulge)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace flexdie

BENCHMARK_MAIN();
