// Cost of one die increment (Google Benchmark; a benchmark, not a test: nothing is asserted).
// Scene A die (R = 50, H = 40, E = 10, nu = 0.49) at 24 x 19 = 456 nodes and 96 x 76 = 7296
// nodes. Parts: MLS shape functions at all material points (done once: Lagrangian kernels),
// tangent assembly, internal force, CHOLMOD factorisation, the 2m interface solves Y = K^-1 Gm^T,
// recovery + state update, and the whole DieModel increment (condense, a rigid-plate answer,
// recover, commit).
//   build-die/bin/bench_die_efgm --benchmark_min_time=0.5
#include <benchmark/benchmark.h>

#include "base/SparseSolver.hpp"
#include "die_efgm/BackgroundCellQuadrature.hpp"
#include "die_efgm/DieModel.hpp"
#include "die_efgm/HypoelasticJaumann.hpp"
#include "protocol/DieBlock.hpp"
#include "protocol/SceneLoader.hpp"
#include "tests/die_efgm/DieTestScenes.hpp"
#include "tests/fixtures/TestTree.hpp"

namespace flexdie {
namespace {

test::DieScene sceneA(int nr, int nz) {
  return test::sceneADie(nr, nz);
}

int radial(const benchmark::State& state) {
  return int(state.range(0));
}
int axial(const benchmark::State& state) {
  return int(state.range(0) == 24 ? 19 : 76);
}

void ShapeFunctions(benchmark::State& state) {
  const MeshfreeParameters mp;
  const RectangleDomain domain{0.0, 50.0, 0.0, 40.0};
  const NodeCloud cloud(domain, radial(state), axial(state), mp.dilation, CloudPerturbation{});
  const MlsShapeFunctions shapes(cloud, mp);
  const BackgroundCellQuadrature quadrature(domain, radial(state) - 1, axial(state) - 1,
                                            mp.gauss_order);
  for (auto _ : state)
    for (const QuadraturePoint& q : quadrature.points())
      benchmark::DoNotOptimize(shapes.evaluate(q.X, true, "bench"));
  state.counters["points"] = double(quadrature.points().size());
  state.counters["nodes"] = cloud.size();
}

struct Fixture {
  explicit Fixture(const benchmark::State& state)
      : body(RectangleDomain{0.0, 50.0, 0.0, 40.0}, radial(state), axial(state),
             MeshfreeParameters{}, CloudPerturbation{}, material()) {
    body.addPenalty(DomainSide::Inner, 0, 1e4);
    body.addPenalty(DomainSide::Outer, 0, 1e4);
    body.addPenalty(DomainSide::Bottom, 1, 1e4);
    std::vector<ShapeValues> top;
    for (int node : body.cloud().sideNodes(DomainSide::Top))
      top.push_back(body.shapeFunctions().evaluate(body.cloud().position(node), false, "top"));
    Gm = body.displacementMap(top);
    GmT = Eigen::MatrixXd(Gm.transpose());
  }
  static std::unique_ptr<const DieMaterialLaw> material() {
    return std::make_unique<HypoelasticJaumann>(HypoelasticMaterial{10.0, 0.49});
  }
  EfgSolidBody body;
  Eigen::SparseMatrix<double> Gm;
  Eigen::MatrixXd GmT;
};

void Assembly(benchmark::State& state) {
  Fixture f(state);
  for (auto _ : state) benchmark::DoNotOptimize(f.body.assembleTangent(1).nonZeros());
  state.counters["dofs"] = f.body.dofCount();
  state.counters["nonzeros"] = double(f.body.assembleTangent(1).nonZeros());
}

void InternalForce(benchmark::State& state) {
  Fixture f(state);
  for (auto _ : state) benchmark::DoNotOptimize(f.body.internalForce());
}

void Factorisation(benchmark::State& state) {
  Fixture f(state);
  const Eigen::SparseMatrix<double> K = f.body.assembleTangent(1);
  SparseSolver solver;
  for (auto _ : state) solver.factorize(K, Symmetry::SymmetricPositiveDefinite, "bench");
}

void InterfaceSolves(benchmark::State& state) {
  Fixture f(state);
  SparseSolver solver;
  solver.factorize(f.body.assembleTangent(1), Symmetry::SymmetricPositiveDefinite, "bench");
  for (auto _ : state) {
    const Eigen::MatrixXd Y = solver.solve(f.GmT);
    benchmark::DoNotOptimize(Eigen::MatrixXd(f.Gm * Y));
  }
  state.counters["rhs"] = double(f.GmT.cols());
}

void RecoveryAndUpdate(benchmark::State& state) {
  Fixture f(state);
  const Eigen::VectorXd du = Eigen::VectorXd::Constant(f.body.dofCount(), 1e-6);
  for (auto _ : state) {
    benchmark::DoNotOptimize(f.body.measureIncrement(du));
    f.body.commitIncrement(du * 1e-6, 1);
  }
}

void WholeIncrement(benchmark::State& state) {
  DieModel die = test::dieModel(sceneA(radial(state), axial(state)));
  long k = 0;
  for (auto _ : state) {
    IncrementLoad load;
    load.increment = ++k;
    load.stroke_increment = 1e-4;
    const CondensedSystem system = die.condense(load);
    Eigen::MatrixXd A = system.S;  // a rigid frictionless plate on the top face
    const double kp = 1e3 * system.S.diagonal().maxCoeff();
    for (Eigen::Index i = 1; i < A.rows(); i += 2) A(i, i) += kp;
    const Recovery recovery = die.recover(A.ldlt().solve(system.g));
    benchmark::DoNotOptimize(recovery);
    die.commit(1.0);
  }
  state.counters["nodes"] = radial(state) * axial(state);
}

// Scene A's own die, read from cases/al1060_elastic_die.textproto (stabilized nodal integration,
// Mooney-Rivlin, interface springs: what the coupled run factorises), after 40 increments of a
// rigid plate to a stroke of 2 mm (pressure and springs in place). One increment: condense (K,
// K', factorisation, the interface compliance), a plate answer, recover, commit. The coupled
// run's die takes more per increment (two equilibrium corrections on some; run.json phases).
struct SceneADie {
  static std::string scene() {
    return flexdie::test::sourcePath("cases/al1060_elastic_die.textproto");
  }
  SceneADie() : die(readDieBlock(scene(), "die"), loadScene(scene())) {
    for (int k = 0; k < 40; ++k) step(0.05);
  }
  void step(double stroke) {
    IncrementLoad load;
    load.increment = ++increment;
    load.stroke_increment = stroke;
    const CondensedSystem system = die.condense(load);
    benchmark::DoNotOptimize(die.recover(test::plateAnswer(system, 1e3)));
    die.commit(1.0);
  }
  DieModel die;
  long increment = 0;
};

void SceneAIncrement(benchmark::State& state) {
  SceneADie a;
  for (auto _ : state) a.step(1e-4);
  state.counters["dofs"] = double(a.die.stiffness().rows());
}

void SceneACondense(benchmark::State& state) {
  SceneADie a;
  IncrementLoad load;
  load.increment = a.increment + 1;
  load.stroke_increment = 1e-4;
  for (auto _ : state) benchmark::DoNotOptimize(a.die.condense(load));
}

// The phases of scene A's die one at a time, each against the same condensed increment (the
// others paused): the recovery of a plate answer, the commit, and one equilibrium correction
// (condense the out-of-balance force, apply the plate's answer to it; undone between iterations).
void SceneARecover(benchmark::State& state) {
  SceneADie a;
  IncrementLoad load{a.increment + 1, 1e-4, 0, 0, 1};
  const CondensedSystem system = a.die.condense(load);
  const Eigen::VectorXd answer = test::plateAnswer(system, 1e3);
  for (auto _ : state) benchmark::DoNotOptimize(a.die.recover(answer));
}

void SceneACommit(benchmark::State& state) {
  SceneADie a;
  for (auto _ : state) {
    state.PauseTiming();
    IncrementLoad load{++a.increment, 1e-5, 0, 0, 1};
    const CondensedSystem system = a.die.condense(load);
    a.die.recover(test::plateAnswer(system, 1e3));
    state.ResumeTiming();
    benchmark::DoNotOptimize(a.die.commit(1.0));
  }
}

void SceneACorrection(benchmark::State& state) {
  SceneADie a;
  const CondensedSystem system = a.die.condense({++a.increment, 1e-4, 0, 0, 1});
  a.die.recover(test::plateAnswer(system, 1e3));
  a.die.commit(1.0);
  for (auto _ : state) {
    const CorrectionSystem c = a.die.condenseCorrection();
    CondensedSystem correction = system;
    correction.g = c.g;
    a.die.applyCorrection(test::plateAnswer(correction, 1e3));
    state.PauseTiming();
    a.die.revertCorrection();
    state.ResumeTiming();
  }
}

BENCHMARK(SceneAIncrement)->Unit(benchmark::kMillisecond);
BENCHMARK(SceneACondense)->Unit(benchmark::kMillisecond);
BENCHMARK(SceneARecover)->Unit(benchmark::kMillisecond);
BENCHMARK(SceneACommit)->Unit(benchmark::kMillisecond);
BENCHMARK(SceneACorrection)->Unit(benchmark::kMillisecond);

BENCHMARK(ShapeFunctions)->Arg(24)->Arg(96)->Unit(benchmark::kMillisecond);
BENCHMARK(Assembly)->Arg(24)->Arg(96)->Unit(benchmark::kMillisecond);
BENCHMARK(InternalForce)->Arg(24)->Arg(96)->Unit(benchmark::kMillisecond);
BENCHMARK(Factorisation)->Arg(24)->Arg(96)->Unit(benchmark::kMillisecond);
BENCHMARK(InterfaceSolves)->Arg(24)->Arg(96)->Unit(benchmark::kMillisecond);
BENCHMARK(RecoveryAndUpdate)->Arg(24)->Arg(96)->Unit(benchmark::kMillisecond);
BENCHMARK(WholeIncrement)->Arg(24)->Arg(96)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace flexdie

// Diagnostics for base/SparseSolver (not used by the die): the numeric CHOLMOD factorisation
// alone, with the symbolic analysis done once (the die's pattern never changes), supernodal and
// simplicial, and Eigen's own SimplicialLDLT with the multi-rhs interface solve.
#include <Eigen/CholmodSupport>
#include <Eigen/SparseCholesky>
namespace flexdie {
namespace {
template <class Solver>
void NumericOnly(benchmark::State& state) {
  Fixture f(state);
  const Eigen::SparseMatrix<double> K = f.body.assembleTangent(1);
  Solver solver;
  solver.analyzePattern(K);
  for (auto _ : state) {
    solver.factorize(K);
    if (state.range(1)) benchmark::DoNotOptimize(Eigen::MatrixXd(solver.solve(f.GmT)));
  }
}
using Supernodal = Eigen::CholmodSupernodalLLT<Eigen::SparseMatrix<double>, Eigen::Lower>;
using Simplicial = Eigen::CholmodSimplicialLLT<Eigen::SparseMatrix<double>, Eigen::Lower>;
using EigenLdlt = Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>, Eigen::Lower>;
BENCHMARK(NumericOnly<Supernodal>)
    ->Args({24, 0})
    ->Args({24, 1})
    ->Args({96, 0})
    ->Unit(benchmark::kMillisecond);
BENCHMARK(NumericOnly<Simplicial>)
    ->Args({24, 0})
    ->Args({24, 1})
    ->Args({96, 0})
    ->Unit(benchmark::kMillisecond);
BENCHMARK(NumericOnly<EigenLdlt>)->Args({24, 0})->Args({24, 1})->Unit(benchmark::kMillisecond);
}  // namespace
}  // namespace flexdie
BENCHMARK_MAIN();
