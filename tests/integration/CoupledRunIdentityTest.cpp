// Identities of a coupled forming run with contact:
// (2) partitioned = monolithic in every increment, (3) the same for the equilibrium correction
// (both below, at their tests), and
// (1) Partitioned three-process run = in-process run, for a coupled forming scene with contact
// (coarse scene A, tests/integration/scenes/coarse_scene_a.textproto, to h = 8): the same sheet
// and die classes in threads joined by in-memory channels, against flexdie-coupler --launch with
// flexdie-sheet and flexdie-die as processes over ZeroMQ. The arithmetic is the same, so every
// committed increment (r_min, stroke, h, piston force, pole thickness) must agree to round-off of
// the wire format (doubles are sent bit-exact; history.csv keeps 12 digits): asserted 1e-8.
#include <gtest/gtest.h>

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "base/ResidualForceCorrection.hpp"
#include "base/SparseSolver.hpp"
#include "coupler/InProcessRun.hpp"
#include "coupler/InterfaceForceCorrection.hpp"
#include "coupler/InterfaceSystem.hpp"
#include "coupler/NodeToSegmentContact.hpp"
#include "coupler/RMinimumControl.hpp"
#include "die_efgm/DieModel.hpp"
#include "protocol/DieBlock.hpp"
#include "protocol/SceneLoader.hpp"
#include "protocol/SheetBlock.hpp"
#include "sheet_fem/SheetModel.hpp"

namespace flexdie {
namespace {

const std::string kScene =
    std::string(FLEXDIE_SOURCE_DIR) + "/tests/integration/scenes/coarse_scene_a.textproto";

std::vector<std::vector<double>> history(const std::filesystem::path& path,
                                         const std::vector<std::string>& columns) {
  std::ifstream in(path);
  std::string header, line, cell;
  std::getline(in, header);
  std::vector<std::string> names;
  for (std::stringstream h(header); std::getline(h, cell, ',');) names.push_back(cell);
  std::vector<std::vector<double>> rows;
  while (std::getline(in, line)) {
    std::vector<std::string> cells;
    for (std::stringstream row(line); std::getline(row, cell, ',');) cells.push_back(cell);
    std::vector<double> values;
    for (const auto& c : columns) {
      const auto it = std::find(names.begin(), names.end(), c);
      EXPECT_NE(it, names.end()) << c;
      values.push_back(std::stod(cells.at(std::size_t(it - names.begin()))));
    }
    rows.push_back(values);
  }
  return rows;
}

TEST(CoupledRunIdentity, ThreeProcessesEqualTheInProcessRunOnCoarseSceneA) {
  const auto base = std::filesystem::temp_directory_path() /
                    ("flexdie_identity_" + std::to_string(::getpid()));
  const SceneParameters scene = loadScene(kScene);
  SheetModel sheet(readSheetBlock(kScene, "sheet"), scene);
  DieModel die(readDieBlock(kScene, "die"), scene);
  const auto t0 = std::chrono::steady_clock::now();
  const long increments = runInProcess(scene, {{"sheet", &sheet}, {"die", &die}},
                                       InProcessTransport::Memory, (base / "inprocess").string());
  const auto t1 = std::chrono::steady_clock::now();
  const std::string command = std::string(FLEXDIE_BINARY_DIR) + "/bin/flexdie-coupler --scene " +
                              kScene + " --launch --output " + (base / "processes").string() +
                              " > " + (base / "processes.log").string() + " 2>&1";
  ASSERT_EQ(std::system(command.c_str()), 0) << "see " << (base / "processes.log");
  const auto t2 = std::chrono::steady_clock::now();
  // Reported, not asserted (timings are benchmarks): the cost of the processes and ZeroMQ.
  const double in_process = std::chrono::duration<double>(t1 - t0).count(),
               processes = std::chrono::duration<double>(t2 - t1).count();
  std::printf("  wall time: in-process %.2f s, three processes %.2f s (%+.0f %%)\n", in_process,
              processes, 100 * (processes / in_process - 1));
  const std::vector<std::string> columns = {"r_min", "stroke", "h", "piston_force",
                                            "pole_thickness"};
  const auto a = history(base / "inprocess" / "history.csv", columns);
  const auto b = history(base / "processes" / "history.csv", columns);
  ASSERT_EQ(long(a.size()), increments);
  ASSERT_EQ(a.size(), b.size());
  double worst = 0;
  for (std::size_t i = 0; i < a.size(); ++i)
    for (std::size_t c = 0; c < columns.size(); ++c) {
      const double scale = std::max(std::abs(a[i][c]), 1e-300);
      worst = std::max(worst, std::abs(a[i][c] - b[i][c]) / scale);
      EXPECT_LE(std::abs(a[i][c] - b[i][c]), 1e-8 * scale)
          << columns[c] << " at increment " << i + 1;
    }
  std::printf("  %ld increments, largest relative difference %.1e\n", increments, worst);
  EXPECT_NEAR(b.back()[2], 8.0, 1e-9 * 8);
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
  for (std::size_t j = 0; j < S.interface.size(); ++j) t.emplace_back(Eigen::Index(j), S.interface[j], 1.0);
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

// Partitioned = monolithic over the whole coarse run: the participants are driven as the
// coupler drives them (condense, interface solve with contact and its state switches, recover,
// R-minimum, commit, contact totals), and in every increment the same increment is also solved
// monolithically, without condensation (monolithicSolve). The Schur complements are exact, so every participant's trial increment must agree; asserted 1e-8
// relative (the penalty makes the coupled matrix ~1e6 times stiffer than the bodies).
// Drives sheet, die and contact as the coupler does over the first `max_increments` increments
// of coarse scene A (or to its end) and solves every trial also monolithically; with `correct`,
// also one equilibrium correction per increment (condenseCorrection, the interface solve with
// the contact's correction terms, applyCorrection), likewise against its monolithic solve.
struct IdentityRun {
  long increments = 0;
  double h = 0;
  double worst_trial = 0, worst_correction = 0;
  std::vector<std::pair<double, double>> residuals;  // per correction: before, after
};

IdentityRun runCoarseSceneA(long max_increments, bool correct) {
  const SceneParameters scene = loadScene(kScene);
  SheetModel sheet(readSheetBlock(kScene, "sheet"), scene);
  DieModel die(readDieBlock(kScene, "die"), scene);
  NodeToSegmentContact contact(scene);
  std::vector<Target> targets = {{"h", *scene.end.bulge_height, "", true}};
  RMinimumControl control(targets);
  std::map<std::string, double> state = {{"h", 0.0}};
  IdentityRun run;
  // The interface part of the residual-force correction, as the coupler does it.
  InterfaceForceCorrection forces(2);
  double last_r = 1;
  auto compare = [&](const Eigen::SparseMatrix<double>& Gs, const Eigen::SparseMatrix<double>& Gd,
                     const ContactContribution& c, const std::vector<Eigen::VectorXd>& delta,
                     double& worst, const char* what) {
    const Eigen::VectorXd z = monolithicSolve(sheet, die, Gs, Gd, c, delta);
    const Eigen::Index ns = sheet.lastSystem().K.rows();
    const double ds = relativeDifference(z.head(ns), sheet.lastSolution());
    const double dd = relativeDifference(z.tail(z.size() - ns), die.trialNodalIncrement());
    EXPECT_LE(ds, 1e-8) << "sheet, " << what << ", increment " << run.increments;
    EXPECT_LE(dd, 1e-8) << "die, " << what << ", increment " << run.increments;
    worst = std::max({worst, ds, dd});
  };
  auto setContactForces = [&](Eigen::Index points, Eigen::Index sheet_rows) {
    const Eigen::VectorXd f = contact.pointForces(points);
    sheet.setContactForces(f.head(sheet_rows));
    die.setContactForces(f.tail(f.size() - sheet_rows));
    forces.setContactForces(0, f.head(sheet_rows));
    forces.setContactForces(1, f.tail(f.size() - sheet_rows));
  };
  // delta_i / r_est added to both participants' g; returns the delta_i / r_est.
  auto addMismatch = [&](CondensedSystem& s, CondensedSystem& d, double r_est) {
    const std::vector<Eigen::VectorXd> delta = {forces.mismatch(0, s.geometry.G) / r_est,
                                                forces.mismatch(1, d.geometry.G) / r_est};
    s.g += delta[0];
    d.g += delta[1];
    return delta;
  };
  for (bool ends = false; !ends && run.increments < max_increments;) {
    IncrementLoad load;
    load.increment = ++run.increments;
    load.stroke_increment = scene.loading.trial_increment;
    load.residual_step_fraction = correctionStepEstimate(last_r);
    CondensedSystem cs = sheet.condense(load), cd = die.condense(load);
    const Eigen::VectorXd gs = cs.g, gd = cd.g;
    const std::vector<Eigen::VectorXd> delta = addMismatch(cs, cd, load.residual_step_fraction);
    const InterfaceSystem system({"sheet", "die"}, {cs, cd});
    contact.prepare(system);
    InterfaceSolution solution;
    ContactContribution c;
    for (int pass = 0;; ++pass) {
      EXPECT_LT(pass, 100);
      if (pass >= 100) return run;
      c = contact.contribution(system);
      solution = system.solve(c, "identity test");
      if (contact.evaluate(solution.point_displacements) == 0) break;
    }
    const Recovery rs = sheet.recover(solution.dx[0]), rd = die.recover(solution.dx[1]);
    compare(cs.geometry.G, cd.geometry.G, c, delta, run.worst_trial, "trial");

    std::vector<LimitCandidate> limits;
    for (const auto* r : {&rs, &rd})
      for (const auto& l : r->limits) limits.push_back({l.value, l.kind, "participant", l.where});
    for (const auto& l : contact.limits()) limits.push_back(l);
    std::map<std::string, double> quantities = rs.quantity_increments;
    const StepDecision decision = control.decide(limits, state, quantities);
    EXPECT_GT(decision.r_min, scene.numerics.min_step_fraction) << decision.controlling;
    contact.commit(decision.r_min);
    const Summary s = sheet.commit(decision.r_min);
    die.commit(decision.r_min);
    forces.addGiven(0, decision.r_min * (cs.S * solution.dx[0] - gs));
    forces.addGiven(1, decision.r_min * (cd.S * solution.dx[1] - gd));
    last_r = decision.r_min;
    setContactForces(system.pointCount(), cs.geometry.G.rows());
    state["h"] = s.at("h");
    ends = decision.ends;
    if (!correct || ends) continue;

    // One equilibrium correction (Coupler::iterateEquilibrium with numerics.equilibrium_iterations 1,
    // kept whatever the residual does).
    const CorrectionSystem xs = sheet.condenseCorrection(), xd = die.condenseCorrection();
    CondensedSystem bs = cs, bd = cd;
    bs.S = *xs.S;
    bs.symmetric = xs.symmetric;
    bs.g = xs.g;
    bs.geometry = xs.geometry;
    bd.g = xd.g;
    bd.geometry = xd.geometry;
    const std::vector<Eigen::VectorXd> delta_c = addMismatch(bs, bd, 1.0);
    const InterfaceSystem correction({"sheet", "die"}, {bs, bd});
    contact.prepareCorrection(correction);
    const ContactContribution cc = contact.contribution(correction);
    const InterfaceSolution x = correction.solve(cc, "identity test, correction");
    contact.commitCorrection(x.point_displacements);
    sheet.applyCorrection(x.dx[0]);
    die.applyCorrection(x.dx[1]);
    forces.addGiven(0, bs.S * x.dx[0] - xs.g);
    forces.addGiven(1, bd.S * x.dx[1] - xd.g);
    compare(xs.geometry.G, xd.geometry.G, cc, delta_c, run.worst_correction, "correction");
    setContactForces(correction.pointCount(), xs.geometry.G.rows());
    const double after = std::max(sheet.condenseCorrection().residual_norm,
                                  die.condenseCorrection().residual_norm);
    run.residuals.emplace_back(std::max(xs.residual_norm, xd.residual_norm), after);
    state["h"] = sheet.poleRise();
  }
  run.h = state["h"];
  return run;
}

TEST(CoupledRunIdentity, PartitionedEqualsMonolithicInEveryIncrementOfCoarseSceneA) {
  const IdentityRun run = runCoarseSceneA(400, false);
  EXPECT_NEAR(run.h, 8.0, 1e-9 * 8);
  std::printf("  %ld increments to h = %g, largest relative difference partitioned vs monolithic %.1e\n",
              run.increments, run.h, run.worst_trial);
}

// The equilibrium correction is the same exact condensation: with the sheet's tangent assembled
// again at the committed state and the die's of the increment, its partitioned solve equals the
// monolithic one (asserted 1e-8, as the trial's). In the first three increments (elastic) one
// correction removes at least 99 % of the trial's residual (measured: 0.705 -> 0.0019, i.e. 99.7 %).
TEST(CoupledRunIdentity, EquilibriumCorrectionPartitionedEqualsMonolithic) {
  const IdentityRun run = runCoarseSceneA(60, true);
  ASSERT_GE(run.residuals.size(), 3u);
  for (int k = 0; k < 3; ++k)
    EXPECT_LT(run.residuals[k].second, 0.01 * run.residuals[k].first) << "increment " << k + 1;
  std::printf("  %ld increments with a correction: largest relative difference partitioned vs "
              "monolithic %.1e (trial %.1e); increment 1 residual %.3g -> %.3g\n",
              run.increments, run.worst_correction, run.worst_trial, run.residuals[0].first,
              run.residuals[0].second);
}

}  // namespace
}  // namespace flexdie
