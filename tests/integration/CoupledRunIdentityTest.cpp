// Identities of a coupled forming run with contact (coarse scene A,
// tests/integration/scenes/coarse_scene_a.textproto, to h = 8), on the same sheet and die
// classes:
// (1) the three-process run (flexdie-coupler --launch, flexdie-sheet and flexdie-die over
//     ZeroMQ) = the in-process run over in-memory channels, every committed increment (r_min,
//     stroke, h, piston force, pole thickness) to 1e-8 (doubles travel bit-exact; history.csv
//     keeps 12 digits); and = the in-process run with local participants (no channel, no wire
//     format) in every non-timing column of history.csv, as printed;
// (2) partitioned = monolithic in every increment, (3) the same for the equilibrium correction:
//     the coupler's real loop (Coupler, driving the test's sheet and die as LocalParticipants)
//     shows each interface solve (InterfaceSolveObserver), which is solved again monolithically
//     from the same participant objects (both at their tests).
#include <gtest/gtest.h>

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <optional>
#include <sstream>

#include "base/SparseSolver.hpp"
#include "coupler/InProcessRun.hpp"
#include "coupler/InterfaceSolveObserver.hpp"
#include "coupler/InterfaceSystem.hpp"
#include "die_efgm/DieModel.hpp"
#include "protocol/DieBlock.hpp"
#include "protocol/SceneLoader.hpp"
#include "protocol/SheetBlock.hpp"
#include "sheet_fem/SheetModel.hpp"
#include "tests/fixtures/TestTree.hpp"

namespace flexdie {
namespace {

namespace fs = std::filesystem;

std::string coarseSceneA() {
  return flexdie::test::sourcePath("tests/integration/scenes/coarse_scene_a.textproto");
}

fs::path scratch(const std::string& name) {
  return fs::temp_directory_path() / ("flexdie_identity_" + std::to_string(::getpid())) / name;
}

// history.csv as printed: the header's names and each row's cells.
struct History {
  std::vector<std::string> names;
  std::vector<std::vector<std::string>> rows;

  std::size_t column(const std::string& name) const {
    const auto it = std::find(names.begin(), names.end(), name);
    EXPECT_NE(it, names.end()) << name;
    return std::size_t(it - names.begin());
  }
  double value(std::size_t row, const std::string& name) const {
    return std::stod(rows.at(row).at(column(name)));
  }
};

History readHistory(const fs::path& path) {
  std::ifstream in(path);
  EXPECT_TRUE(in.good()) << "missing " << path;
  History h;
  std::string line, cell;
  std::getline(in, line);
  for (std::stringstream header(line); std::getline(header, cell, ',');) h.names.push_back(cell);
  while (std::getline(in, line)) {
    std::vector<std::string> cells;
    std::stringstream row(line);
    for (std::size_t c = 0; c < h.names.size(); ++c) {
      if (!std::getline(row, cell, ',')) cell.clear();
      cells.push_back(cell);
    }
    h.rows.push_back(cells);
  }
  return h;
}

// flexdie-coupler --launch on the scene, into `folder`; returns its wall time [s].
double runThreeProcesses(const fs::path& folder) {
  const auto start = std::chrono::steady_clock::now();
  const std::string command = flexdie::test::buildTree() + "/bin/flexdie-coupler --scene " +
                              coarseSceneA() + " --launch --output " + folder.string() + " > " +
                              folder.string() + ".log 2>&1";
  EXPECT_EQ(std::system(command.c_str()), 0) << "see " << folder.string() << ".log";
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

// The in-process run of the scene's sheet and die; returns its wall time [s].
double runInOneProcess(InProcessTransport transport, const fs::path& folder, long& increments) {
  const SceneParameters scene = loadScene(coarseSceneA());
  SheetModel sheet(readSheetBlock(coarseSceneA(), "sheet"), scene);
  DieModel die(readDieBlock(coarseSceneA(), "die"), scene);
  const auto start = std::chrono::steady_clock::now();
  increments = runInProcess(scene, {{"sheet", &sheet}, {"die", &die}}, transport, folder.string());
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

TEST(CoupledRunIdentity, ThreeProcessesEqualTheInProcessRunOnCoarseSceneA) {
  long increments = 0;
  const double in_process =
      runInOneProcess(InProcessTransport::Memory, scratch("inprocess"), increments);
  const double processes = runThreeProcesses(scratch("processes"));
  // Reported, not asserted (timings are benchmarks): the cost of the processes and ZeroMQ.
  std::printf("  wall time: in-process %.2f s, three processes %.2f s (%+.0f %%)\n", in_process,
              processes, 100 * (processes / in_process - 1));
  const std::vector<std::string> columns = {"r_min", "stroke", "h", "piston_force",
                                            "pole_thickness"};
  const History a = readHistory(scratch("inprocess") / "history.csv");
  const History b = readHistory(scratch("processes") / "history.csv");
  ASSERT_EQ(long(a.rows.size()), increments);
  ASSERT_EQ(a.rows.size(), b.rows.size());
  double worst = 0;
  for (std::size_t i = 0; i < a.rows.size(); ++i)
    for (const auto& c : columns) {
      const double x = a.value(i, c), y = b.value(i, c);
      const double scale = std::max(std::abs(x), 1e-300);
      worst = std::max(worst, std::abs(x - y) / scale);
      EXPECT_LE(std::abs(x - y), 1e-8 * scale) << c << " at increment " << i + 1;
    }
  std::printf("  %ld increments, largest relative difference %.1e\n", increments, worst);
  EXPECT_NEAR(b.value(b.rows.size() - 1, "h"), 8.0, 1e-9 * 8);
}

// The loop drives local participants exactly as it drives remote ones, and ParticipantClient
// answers with the same ParticipantResponder a LocalParticipant calls: the history is the same
// to the last printed digit in every column but the timings (seconds.*) and the bytes moved.
TEST(CoupledRunIdentity, LocalParticipantsEqualThreeProcessesToTheLastDigitOnCoarseSceneA) {
  long increments = 0;
  const double direct = runInOneProcess(InProcessTransport::Direct, scratch("direct"), increments);
  const double processes = runThreeProcesses(scratch("processes_direct"));
  std::printf("  wall time: local participants %.2f s, three processes %.2f s\n", direct,
              processes);
  const History a = readHistory(scratch("direct") / "history.csv");
  const History b = readHistory(scratch("processes_direct") / "history.csv");
  ASSERT_EQ(long(a.rows.size()), increments);
  ASSERT_EQ(a.rows.size(), b.rows.size());
  ASSERT_EQ(a.names, b.names);
  std::size_t compared = 0;
  for (std::size_t c = 0; c < a.names.size(); ++c) {
    const std::string& name = a.names[c];
    if (name.rfind("seconds.", 0) == 0 || name.rfind("bytes.", 0) == 0) continue;
    for (std::size_t i = 0; i < a.rows.size(); ++i, ++compared)
      EXPECT_EQ(a.rows[i][c], b.rows[i][c]) << name << " at increment " << i + 1;
  }
  std::printf("  %ld increments, %zu cells identical\n", increments, compared);
}

// The monolithic solve of the last condensed system (trial or correction): the sheet's reduced
// system and the die's full system side by side, joined by the contact matrix on the stacked
// point displacements D = B z,
//   (blockdiag(K_sheet, K_die) + B^T Kc B) z = [f_sheet; f_die] + B^T fc,
// B = [G_sheet E_sheet, 0; 0, G_die] (E_sheet picks the interface unknowns), and the coupler's
// interface mismatch forces `delta` (InterfaceForceCorrection, in each participant's interface
// DOFs) on the interface DOFs.
Eigen::VectorXd monolithicSolve(const SheetModel& sheet, const DieModel& die,
                                const Eigen::SparseMatrix<double>& Gs,
                                const Eigen::SparseMatrix<double>& Gd, const ContactContribution& c,
                                const std::vector<Eigen::VectorXd>& delta) {
  const auto& S = sheet.lastSystem();
  const Eigen::SparseMatrix<double>& Kd = die.stiffness();
  const Eigen::Index ns = S.K.rows(), nd = Kd.rows(), ms = Gs.rows(), md = Gd.rows();
  Eigen::SparseMatrix<double> E(Eigen::Index(S.interface.size()), ns);
  std::vector<Eigen::Triplet<double>> t;
  for (std::size_t j = 0; j < S.interface.size(); ++j)
    t.emplace_back(Eigen::Index(j), S.interface[j], 1.0);
  E.setFromTriplets(t.begin(), t.end());
  const Eigen::SparseMatrix<double> Bs = Gs * E, Bd = Gd * die.interfaceMap();
  t.clear();
  for (int k = 0; k < Bs.outerSize(); ++k)
    for (Eigen::SparseMatrix<double>::InnerIterator it(Bs, k); it; ++it)
      t.emplace_back(it.row(), it.col(), it.value());
  for (int k = 0; k < Bd.outerSize(); ++k)
    for (Eigen::SparseMatrix<double>::InnerIterator it(Bd, k); it; ++it)
      t.emplace_back(ms + it.row(), ns + it.col(), it.value());
  Eigen::SparseMatrix<double> B(ms + md, ns + nd), K(ns + nd, ns + nd);
  B.setFromTriplets(t.begin(), t.end());
  t.clear();
  for (int k = 0; k < S.K.outerSize(); ++k)
    for (Eigen::SparseMatrix<double>::InnerIterator it(S.K, k); it; ++it)
      t.emplace_back(it.row(), it.col(), it.value());
  for (int k = 0; k < Kd.outerSize(); ++k)
    for (Eigen::SparseMatrix<double>::InnerIterator it(Kd, k); it; ++it)
      t.emplace_back(ns + it.row(), ns + it.col(), it.value());
  K.setFromTriplets(t.begin(), t.end());
  K += Eigen::SparseMatrix<double>(B.transpose() * c.K * B);
  Eigen::VectorXd f(ns + nd);
  f << S.f, die.rightHandSide();
  f += B.transpose() * c.f;
  f.head(ns) += E.transpose() * delta[0];
  f.tail(nd) += die.interfaceMap().transpose() * delta[1];
  SparseSolver monolithic;
  monolithic.factorize(K, Symmetry::General, "monolithic identity test");
  return monolithic.solve(f);
}

double relativeDifference(const Eigen::VectorXd& a, const Eigen::VectorXd& b) {
  return (a - b).norm() / b.norm();
}

// Partitioned = monolithic in every interface solve of the coupler's loop: each solve the loop
// shows (InterfaceSolveObserver::solved, while the participants hold the state they condensed it
// from) is solved again without condensation (monolithicSolve), and once the participants have
// taken it (answered) their recovered increments are compared with it: the sheet's reduced-
// system solution and the die's nodal increment. The Schur complements are exact, so they must
// agree; asserted 1e-8 relative (the penalty makes the coupled matrix ~1e6 times stiffer than
// the bodies).
class MonolithicComparison : public InterfaceSolveObserver {
 public:
  MonolithicComparison(const SheetModel& sheet, const DieModel& die) : sheet_(sheet), die_(die) {}

  void solved(const InterfaceSolve& solve) override {
    const std::size_t s = block(solve, "sheet"), d = block(solve, "die");
    const auto& blocks = solve.system.blocks();
    std::vector<Eigen::VectorXd> delta = {Eigen::VectorXd::Zero(blocks[s].g.size()),
                                          Eigen::VectorXd::Zero(blocks[d].g.size())};
    if (!solve.mismatch.empty()) delta = {solve.mismatch[s], solve.mismatch[d]};
    z_ = monolithicSolve(sheet_, die_, blocks[s].geometry.G, blocks[d].geometry.G, solve.contact,
                         delta);
    sheet_unknowns_ = sheet_.lastSystem().K.rows();
  }

  void answered(const InterfaceSolve& solve) override {
    const char* what = solve.correction ? "correction" : "trial";
    const double ds = relativeDifference(z_.head(sheet_unknowns_), sheet_.lastSolution());
    const double dd =
        relativeDifference(z_.tail(z_.size() - sheet_unknowns_), die_.trialNodalIncrement());
    EXPECT_LE(ds, 1e-8) << "sheet, " << what << ", increment " << solve.increment;
    EXPECT_LE(dd, 1e-8) << "die, " << what << ", increment " << solve.increment;
    double& worst = solve.correction ? compared.worst_correction : compared.worst_trial;
    worst = std::max({worst, ds, dd});
    ++(solve.correction ? compared.corrections : compared.trials);
  }

  struct Compared {
    long trials = 0, corrections = 0;              // solves compared
    double worst_trial = 0, worst_correction = 0;  // largest relative differences
  } compared;

 private:
  static std::size_t block(const InterfaceSolve& solve, const std::string& role) {
    for (std::size_t i = 0; i < solve.system.blocks().size(); ++i)
      if (solve.system.role(i) == role) return i;
    ADD_FAILURE() << "no " << role << " in the interface system";
    return 0;
  }

  const SheetModel& sheet_;
  const DieModel& die_;
  Eigen::VectorXd z_;
  Eigen::Index sheet_unknowns_ = 0;
};

// Coarse scene A with `equilibrium_iterations` corrections per increment, to its end or to
// `increments`, with the monolithic comparison watching every interface solve.
struct IdentityRun {
  long increments = 0;
  double h = 0;
  MonolithicComparison::Compared compared;
  History history;
};

IdentityRun runCoarseSceneA(int equilibrium_iterations, std::optional<long> increments,
                            const std::string& folder) {
  SceneParameters scene = loadScene(coarseSceneA());
  scene.numerics.equilibrium_iterations = equilibrium_iterations;
  scene.end.increments = increments;
  SheetModel sheet(readSheetBlock(coarseSceneA(), "sheet"), scene);
  DieModel die(readDieBlock(coarseSceneA(), "die"), scene);
  MonolithicComparison comparison(sheet, die);
  IdentityRun run;
  run.increments = runInProcess(scene, {{"sheet", &sheet}, {"die", &die}},
                                InProcessTransport::Direct, scratch(folder).string(), &comparison);
  run.h = sheet.poleRise();
  run.compared = comparison.compared;
  run.history = readHistory(scratch(folder) / "history.csv");
  return run;
}

TEST(CoupledRunIdentity, PartitionedEqualsMonolithicInEveryIncrementOfCoarseSceneA) {
  const IdentityRun run = runCoarseSceneA(0, std::nullopt, "trial");
  EXPECT_NEAR(run.h, 8.0, 1e-9 * 8);
  EXPECT_EQ(run.compared.trials, run.increments);
  std::printf(
      "  %ld increments to h = %g, largest relative difference partitioned vs monolithic "
      "%.1e\n",
      run.increments, run.h, run.compared.worst_trial);
}

// The equilibrium correction is the same exact condensation: with the sheet's tangent assembled
// again at the committed state and the die's of the increment, its partitioned solve equals the
// monolithic one (asserted 1e-8, as the trial's). One correction per increment
// (numerics.equilibrium_iterations 1) over 60 increments; in the first three (elastic) it
// removes at least 99 % of the trial's residual (residual_norm.committed -> residual_norm of
// history.csv; measured: 0.701 -> 0.00188, i.e. 99.7 %).
TEST(CoupledRunIdentity, EquilibriumCorrectionPartitionedEqualsMonolithic) {
  const IdentityRun run = runCoarseSceneA(1, 60, "correction");
  EXPECT_EQ(run.increments, 60);
  EXPECT_GE(run.compared.corrections, 50);
  const History& h = run.history;
  ASSERT_GE(h.rows.size(), 3u);
  for (std::size_t k = 0; k < 3; ++k) {
    ASSERT_EQ(h.rows[k][h.column("equilibrium.corrections")], "1") << "increment " << k + 1;
    EXPECT_LT(h.value(k, "residual_norm"), 0.01 * h.value(k, "residual_norm.committed"))
        << "increment " << k + 1;
  }
  std::printf(
      "  %ld increments, %ld corrections: largest relative difference partitioned vs "
      "monolithic %.1e (trial %.1e); increment 1 residual %.3g -> %.3g\n",
      run.increments, run.compared.corrections, run.compared.worst_correction,
      run.compared.worst_trial, h.value(0, "residual_norm.committed"), h.value(0, "residual_norm"));
}

}  // namespace
}  // namespace flexdie
