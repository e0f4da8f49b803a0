// The die as a coupled participant (die_efgm/DieModel).
// - Condensation exactness. Reference: the full solve (K + Gm^T Kc Gm) du = f + Gm^T fc with
//   the same K, f, an interface stiffness Kc (random SPD, like a contact stiffness) and force
//   fc; condensing (S + Kc) d = g + fc and recovering must give the same du. Tolerance 1e-10
//   relative (from the issue), and Gm du = d to 1e-10.
// - Scene A (docs/architecture.md): 24 x 19 nodes, E = 10, nu = 0.49, a few increments against a
// flat
//   plate: interface geometry, summary keys, output file.
#include <gtest/gtest.h>
#include "base/ResidualForceCorrection.hpp"

#include <Eigen/SparseLU>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <random>
#include <sstream>

#include "base/Error.hpp"
#include "die_efgm/DieModel.hpp"
#include "tests/die_efgm/DieTestScenes.hpp"
#include "tests/fixtures/StateRoundTrip.hpp"
#include "tests/fixtures/TemporaryFolder.hpp"

namespace flexdie {
namespace {

using test::plateAnswer;
test::DieScene sceneA(int nr = 24, int nz = 19) {
  return test::sceneADie(nr, nz);
}

void advance(DieModel& die, int increments, double stroke_increment, bool print = false) {
  double last_r_min = 1;
  for (int k = 0; k < increments; ++k) {
    IncrementLoad load;
    load.increment = k + 1;
    load.stroke_increment = stroke_increment;
    load.residual_step_fraction = residualStepFraction(last_r_min);
    const CondensedSystem system = die.condense(load);
    const Recovery recovery = die.recover(plateAnswer(system, 1e3));
    double r = 1.0;
    for (const StepLimit& limit : recovery.limits) r = std::min(r, limit.value);
    const Summary s = die.commit(r);
    last_r_min = r;
    if (print)
      std::printf("increment %d r %.3f stroke %.4f force %.2f residual %.2e\n", k + 1, r,
                  s.at("stroke"), s.at("piston_force"), s.at("residual_norm"));
  }
}

TEST(DieModel, CondensationThenRecoveryReproducesTheFullSolve) {
  // The top face alone, and with the wall-face points less than 10 mm below the top corner.
  for (const auto& [perturbation, wall_depth] :
       {std::pair{0.0, 0.0}, std::pair{0.3, 0.0}, std::pair{0.0, 10.0}, std::pair{0.3, 10.0}}) {
    test::DieScene scene = sceneA(12, 10);
    scene.die.perturbation.fraction = perturbation;
    scene.die.wall_surface_depth = wall_depth;
    DieModel die = test::dieModel(scene);
    advance(die, 5, 0.2);  // a stressed, deformed state
    IncrementLoad load;
    load.increment = 6;
    load.stroke_increment = 0.2;
    const CondensedSystem system = die.condense(load);
    const Eigen::Index n = system.S.rows();
    std::mt19937 generator(1);
    std::normal_distribution<double> normal;
    Eigen::MatrixXd M(n, n);
    for (Eigen::Index i = 0; i < M.size(); ++i) M.data()[i] = normal(generator);
    const Eigen::MatrixXd Kc =
        10.0 * (M * M.transpose()) / double(n) + Eigen::MatrixXd::Identity(n, n);
    Eigen::VectorXd fc(n);
    for (Eigen::Index i = 0; i < n; ++i) fc(i) = 100.0 * normal(generator);
    const Eigen::VectorXd d = (system.S + Kc).ldlt().solve(system.g + fc);
    die.recover(d);
    const Eigen::VectorXd du = die.trialNodalIncrement();

    const Eigen::SparseMatrix<double>& Gm = die.interfaceMap();
    const Eigen::SparseMatrix<double> Kfull =
        die.stiffness() + Eigen::SparseMatrix<double>(Gm.transpose() * Kc.sparseView() * Gm);
    Eigen::SparseLU<Eigen::SparseMatrix<double>> lu(Kfull);
    const Eigen::VectorXd rhs = die.rightHandSide() + Gm.transpose() * fc;
    Eigen::VectorXd reference = lu.solve(rhs);
    // The plain SparseLU reference alone is only good to cond(K) eps ~ 1e-10 on the perturbed
    // cloud (penalty-dominated K): refine it so that the comparison measures the condensation,
    // not the reference solver.
    for (int refinement = 0; refinement < 3; ++refinement)
      reference += lu.solve(Eigen::VectorXd(rhs - Kfull * reference));
    EXPECT_LT((rhs - Kfull * du).norm(), 1e-13 * rhs.norm());  // backward error of the recovery
    const double error = (du - reference).norm() / reference.norm();
    const double interface_error = (Gm * du - d).norm() / d.norm();
    std::printf(
        "[ measured ] condensation vs full solve, perturbation %.1f, wall depth %.0f: relative "
        "error %.2e, |Gm du - d| / |d| = %.2e\n",
        perturbation, wall_depth, error, interface_error);
    EXPECT_LT(error, 1e-10);
    EXPECT_LT(interface_error, 1e-10);
    EXPECT_TRUE(system.geometry.G.isApprox(Eigen::MatrixXd::Identity(n, n).sparseView()));
  }
}

// The springs D on the interface points (die { interface_shift }) change the factorised matrix,
// K' = K + Gm^T D Gm, not the condensed system: S = S' - D and g = S' Gm K'^-1 f equal the
// unshifted (Gm K^-1 Gm^T)^-1 and S Gm K^-1 f (Woodbury). Two dies, shift 0 and 1, take the
// same six increments, each followed by one equilibrium correction; S, g, the recovered du and
// the correction's g_c agree to 1e-10 relative, the correction's du to cond_1(K) eps (below).
// Both ways of adding the springs: background cells (a sparse sum) and nodal integration (into
// K's own pattern, the scenes' case).
TEST(DieModel, InterfaceShiftLeavesTheCondensedSystemUnchanged) {
  for (const DieIntegration integration :
       {DieIntegration::BackgroundCells, DieIntegration::StabilizedNodal}) {
    test::DieScene plain = sceneA(12, 10);
    plain.die.meshfree.integration = integration;
    plain.die.meshfree.nodal_stabilization = 1.5;
    test::DieScene shifted = plain;
    plain.die.interface_shift = 0.0;
    shifted.die.interface_shift = 1.0;
    plain.die.wall_surface_depth = shifted.die.wall_surface_depth = 10.0;
    DieModel a = test::dieModel(plain);
    DieModel b = test::dieModel(shifted);
    for (int k = 1; k <= 6; ++k) {
      IncrementLoad load;
      load.increment = k;
      load.stroke_increment = 0.2;
      const CondensedSystem sa = a.condense(load), sb = b.condense(load);
      const double eS = (sa.S - sb.S).norm() / sa.S.norm(), eg = (sa.g - sb.g).norm() / sa.g.norm();
      const Eigen::VectorXd d = plateAnswer(sa, 1e3);
      a.recover(d);
      b.recover(d);
      const double eu = (a.trialNodalIncrement() - b.trialNodalIncrement()).norm() /
                        a.trialNodalIncrement().norm();
      if (k == 6)
        std::printf(
            "[ measured ] shifted vs plain condensation (%s), increment 6: S %.2e, "
            "g %.2e, du %.2e\n",
            integration == DieIntegration::StabilizedNodal ? "nodal" : "cells", eS, eg, eu);
      EXPECT_LT(eS, 1e-10) << "increment " << k;
      EXPECT_LT(eg, 1e-10) << "increment " << k;
      EXPECT_LT(eu, 1e-10) << "increment " << k;
      a.commit(1.0);
      b.commit(1.0);
      // The equilibrium correction with the same factorisation: g_c and the applied du.
      const CorrectionSystem ca = a.condenseCorrection(), cb = b.condenseCorrection();
      const double ec = (ca.g - cb.g).norm() / ca.g.norm();
      CondensedSystem correction = sa;
      correction.g = ca.g;
      const Eigen::VectorXd dc = plateAnswer(correction, 1e3);
      a.applyCorrection(dc);
      b.applyCorrection(dc);
      const double ecu = (a.trialNodalIncrement() - b.trialNodalIncrement()).norm() /
                         a.trialNodalIncrement().norm();
      const double condition =
          1.0 / Eigen::PartialPivLU<Eigen::MatrixXd>(Eigen::MatrixXd(a.stiffness())).rcond();
      if (k == 6)
        std::printf(
            "[ measured ] the same for the equilibrium correction: g_c %.2e, du %.2e, "
            "cond_1(K) %.2e\n",
            ec, ecu, condition);
      EXPECT_LT(ec, 1e-10) << "increment " << k;
      // The correction du solves for the committed state's small out-of-balance force; its
      // agreement is bounded by the forward error cond(K) eps of two backward-stable solves
      // (cond_1(K) 1.2-1.5e8 here, so 1.3-1.7e-8; measured 3e-11 and 1.2e-10). An error in the
      // spring algebra gives O(1).
      EXPECT_LT(ecu, condition * std::numeric_limits<double>::epsilon()) << "increment " << k;
    }
  }
}

// die { tangent_reuse: 2 }: increments 1, 4, 7 assemble and factorise a new tangent, the two
// after each reuse it. A reused increment sends exactly the S of the last new tangent (bitwise),
// and its condensation stays exact for that lagged K: Gm du = d (1e-10 relative, as the
// condensation test above) and K du - f lies in the range of Gm^T (the interface force,
// residual below 1e-8 of |f|: round-off of the least-squares fit at cond(K) ~ 1e8 times the
// solve's 1e-16). A new tangent changes S (the die stiffens under pressure): above 1e-6.
TEST(DieModel, TangentReuseKeepsTheCondensationExactForTheLaggedTangent) {
  test::DieScene scene = sceneA(12, 10);
  scene.die.meshfree.integration = DieIntegration::StabilizedNodal;
  scene.die.meshfree.nodal_stabilization = 1.5;
  scene.die.tangent_reuse = 2;
  DieModel die = test::dieModel(scene);
  Eigen::MatrixXd last_new_S;
  for (int k = 1; k <= 7; ++k) {
    IncrementLoad load;
    load.increment = k;
    load.stroke_increment = 0.2;
    const CondensedSystem system = die.condense(load);
    const bool new_tangent = (k - 1) % 3 == 0;
    if (new_tangent) {
      if (k > 1) {
        EXPECT_GT((system.S - last_new_S).norm() / last_new_S.norm(), 1e-6) << k;
      }
      last_new_S = system.S;
    } else {
      EXPECT_EQ((system.S - last_new_S).norm(), 0.0) << "increment " << k;
    }
    const Eigen::VectorXd d = plateAnswer(system, 1e3);
    die.recover(d);
    const Eigen::SparseMatrix<double>& K = die.stiffness();  // of the last new tangent
    const Eigen::SparseMatrix<double>& Gm = die.interfaceMap();
    const Eigen::VectorXd& du = die.trialNodalIncrement();
    const Eigen::VectorXd r = K * du - die.rightHandSide();
    const Eigen::MatrixXd GmT(Gm.transpose());
    const Eigen::VectorXd lambda = GmT.colPivHouseholderQr().solve(r);
    EXPECT_LT((Gm * du - d).norm() / d.norm(), 1e-10) << "increment " << k;
    EXPECT_LT((GmT * lambda - r).norm() / die.rightHandSide().norm(), 1e-8) << "increment " << k;
    die.commit(1.0);
  }
}

// Protocol version 3 condenses the next increment ahead, before the coupler decides whether it
// undoes the equilibrium iteration; when it does, the die returns to its committed trial's state
// and condenses that increment again. Reference: a twin die that never condensed ahead. The two
// must agree bitwise (same tangent decision, same state), on increments that reuse the tangent
// and on those that assemble a new one (tangent_reuse 2: a new one every third increment).
TEST(DieModel, CondensingAgainAfterAnUndoneIterationEqualsCondensingOnce) {
  test::DieScene scene = sceneA(12, 10);
  scene.die.meshfree.integration = DieIntegration::StabilizedNodal;
  scene.die.meshfree.nodal_stabilization = 1.5;
  scene.die.tangent_reuse = 2;
  DieModel ahead = test::dieModel(scene);
  DieModel once = test::dieModel(scene);
  IncrementLoad load;
  load.stroke_increment = 0.2;
  load.increment = 1;
  CondensedSystem system = once.condense(load);
  ahead.condense(load);
  for (int k = 1; k <= 7; ++k) {
    const Eigen::VectorXd d = plateAnswer(system, 1e3);
    for (DieModel* die : {&ahead, &once}) {
      die->recover(d);
      die->commit(1.0);
      (void)die->condenseCorrection();
      die->applyCorrection(1e-3 * d);  // an iteration that the coupler will undo
    }
    load.increment = k + 1;
    const CondensedSystem void_ahead = ahead.condense(load);  // at the corrected state
    ahead.revertCorrection();
    once.revertCorrection();
    const CondensedSystem again = ahead.condense(load);
    system = once.condense(load);
    EXPECT_GT((void_ahead.g - system.g).norm(), 0.0) << "the undone correction changed nothing";
    EXPECT_EQ((again.S - system.S).norm(), 0.0) << "increment " << k + 1;
    EXPECT_EQ((again.g - system.g).norm(), 0.0) << "increment " << k + 1;
  }
}

TEST(DieModel, SceneAInterfaceSummaryAndOutput) {
  DieModel die = test::dieModel(sceneA());
  const InterfaceGeometry g = die.interfaceGeometry();
  ASSERT_EQ(g.points.cols(), 24);
  EXPECT_EQ(g.surfaces.at(0).name, "top");
  EXPECT_EQ(g.surfaces.at(0).outward_side, +1);
  EXPECT_NEAR(g.points(0, 0), 0.0, 1e-14);
  EXPECT_NEAR(g.points(0, 23), 50.0, 1e-14);
  EXPECT_NEAR(g.points(1, 5), 40.0, 1e-14);
  advance(die, 1, 0.1);
  const double first_residual = die.summary().at("residual_norm");
  advance(die, 29, 0.1);
  const Summary s = die.summary();
  std::printf(
      "[ measured ] scene A, 30 increments: stroke %.4f mm, piston force %.2f N, "
      "top force %.2f N, residual_norm %.1e (after increment 1: %.1e)\n",
      s.at("stroke"), s.at("piston_force"), s.at("die_top_force_z"), s.at("residual_norm"),
      first_residual);
  EXPECT_GT(s.at("piston_force"), 0.0);
  // Residual-force correction: the out-of-balance stays at the one-step level (~ the strain
  // increment, forward Euler) instead of accumulating over the 30 increments.
  EXPECT_LT(s.at("residual_norm"), 5 * 0.002);
  EXPECT_LT(s.at("residual_norm"), 3 * first_residual);
  // Equilibrium of the whole die: piston force = force of the plate on the top (1 %).
  EXPECT_NEAR(s.at("piston_force"), s.at("die_top_force_z"), 0.01 * s.at("piston_force"));
  const std::string folder = test::temporaryFolder("flexdie_die_test");
  die.writeOutput(OutputRequest{"h0.5", folder});
  std::ifstream in(folder + "/die_h0.5.csv");
  int lines = 0;
  for (std::string line; std::getline(in, line);) ++lines;
  EXPECT_EQ(lines, 1 + 24 * 19);
}

// wall_surface_depth: the wall-face nodes less than that depth below the top corner follow the
// top-face points, from the top down, as the surface "wall" (outward +r); the corner stays on the
// top face only. Scene A's cloud: spacing 40/18 = 2.22 mm, so a depth of 10 mm takes the nodes
// at z = 37.8, 35.6, 33.3 and 31.1 (depths 2.2 to 8.9).
TEST(DieModel, WallSurfaceFollowsTheTopFace) {
  test::DieScene scene = sceneA();
  scene.die.wall_surface_depth = 10.0;
  DieModel die = test::dieModel(scene);
  const InterfaceGeometry g = die.interfaceGeometry();
  ASSERT_EQ(g.points.cols(), 24 + 4);
  ASSERT_EQ(g.surfaces.size(), 2u);
  EXPECT_EQ(g.surfaces[0].name, "top");
  EXPECT_EQ(g.surfaces[0].points.size(), 24u);
  EXPECT_EQ(g.surfaces[1].name, "wall");
  EXPECT_EQ(g.surfaces[1].outward_side, +1);
  ASSERT_EQ(g.surfaces[1].points, (std::vector<int>{24, 25, 26, 27}));
  for (int k = 0; k < 4; ++k) {
    EXPECT_NEAR(g.points(0, 24 + k), 50.0, 1e-12);
    EXPECT_NEAR(g.points(1, 24 + k), 40.0 - (k + 1) * 40.0 / 18, 1e-12);
  }
  EXPECT_EQ(g.dof_names.at(2 * 24), "wall point 0 u_r");
  EXPECT_EQ(g.G.rows(), 2 * 28);
}

// Scene B (26 x 21 nodes, Mooney-Rivlin, R = 45) and the die-side hard variants of scene A
// (H1: nu = 0.4999; H4: 30 % cloud perturbation; H5: E = 1) run cleanly against a plate:
// finite state, positive piston force, and the die in equilibrium (piston force = plate force,
// 1 %).
TEST(DieModel, SceneBAndHardVariantsRunCleanly) {
  std::vector<std::pair<std::string, test::DieScene>> cases;
  test::DieScene b = sceneA(26, 21);
  b.die.radius = 45.0;
  b.die.material = MooneyRivlinMaterial{4.0, 1.0, 2000.0};
  cases.emplace_back("scene B", b);
  test::DieScene h1 = sceneA();
  std::get<HypoelasticMaterial>(h1.die.material).nu = 0.4999;
  cases.emplace_back("H1 nu 0.4999", h1);
  test::DieScene h4 = sceneA();
  h4.die.perturbation.fraction = 0.3;
  h4.die.perturbation.seed = 2026;
  cases.emplace_back("H4 30 % perturbation", h4);
  test::DieScene h5 = sceneA();
  std::get<HypoelasticMaterial>(h5.die.material).E = 1.0;
  cases.emplace_back("H5 E = 1", h5);
  for (auto& [name, scene] : cases) {
    DieModel die = test::dieModel(scene);
    advance(die, 5, 0.1);
    const Summary s = die.summary();
    std::printf(
        "[ measured ] %s, 5 increments: stroke %.4f, piston force %.1f N, plate force "
        "%.1f N, residual_norm %.1e\n",
        name.c_str(), s.at("stroke"), s.at("piston_force"), s.at("die_top_force_z"),
        s.at("residual_norm"));
    EXPECT_GT(s.at("piston_force"), 0.0) << name;
    EXPECT_NEAR(s.at("piston_force"), s.at("die_top_force_z"), 0.01 * s.at("piston_force")) << name;
    EXPECT_LT(s.at("residual_norm"), 0.01) << name;
  }
}

// Scene A's die after condensing and recovering its first trial (stroke 1, a stiff plate on top).
std::unique_ptr<DieModel> dieWithFirstTrial(Recovery* recovery) {
  const test::DieScene scene = sceneA();
  auto die = std::make_unique<DieModel>(scene.die, scene);
  IncrementLoad load;
  load.increment = 1;
  load.stroke_increment = 1.0;
  const CondensedSystem system = die->condense(load);
  *recovery = die->recover(plateAnswer(system, 1e3));
  return die;
}

// The r2 limit names its kind, the material point and its place, and equals the limit over the
// largest principal strain increment; the stroke increment is reported.
TEST(DieModel, StrainIncrementLimit) {
  Recovery recovery;
  const auto die = dieWithFirstTrial(&recovery);
  ASSERT_EQ(recovery.limits.size(), 1u);
  const StepLimit& r2 = recovery.limits[0];
  EXPECT_EQ(r2.kind, "r2");
  EXPECT_NE(r2.where.find("die material point"), std::string::npos);
  EXPECT_NEAR(r2.value, 0.002 / die->body().measureIncrement(die->trialNodalIncrement()).largest,
              1e-14);
  EXPECT_LT(r2.value, 1.0);
  EXPECT_GE(r2.location(0), 0.0);
  EXPECT_LE(r2.location(1), 40.0 + 1e-9);
  EXPECT_EQ(recovery.quantity_increments.at("stroke"), 1.0);
}

// The paper's per-element r2 (strain_increment_cell_mean): each background cell's volume-mean
// strain increment. Reference 1, closed form: for the homogeneous increment u = (a r, b z),
// which linear MLS reproduces exactly, every point and every cell mean has the principal values
// of sym(dF (I + dF/2)^-1) with dF = diag(a, b, a), i.e. d / (1 + d/2) for d = a, b, a; the
// measure is the largest magnitude, |b| / (1 + b/2) for b = -2e-3, so both measures equal it to
// round-off. Reference 2, an inequality: the largest |eigenvalue| is a norm, hence convex, so on
// the first trial of scene A (inhomogeneous) the cell mean is at most the point maximum.
TEST(DieModel, CellMeanStrainIncrementIsNeverLargerThanThePointMaximum) {
  Recovery recovery;
  const auto die = dieWithFirstTrial(&recovery);
  const EfgSolidBody& body = die->body();
  const double a = 1e-3, b = -2e-3;
  Eigen::VectorXd homogeneous(body.dofCount());
  for (int n = 0; n < body.cloud().size(); ++n)
    homogeneous.segment<2>(2 * n) = Eigen::Vector2d(a, b).cwiseProduct(body.cloud().position(n));
  const double expected = std::abs(b) / (1 + b / 2);
  EXPECT_NEAR(body.measureIncrement(homogeneous, false).largest, expected, 1e-12);
  EXPECT_NEAR(body.measureIncrement(homogeneous, true).largest, expected, 1e-12);
  const double point = body.measureIncrement(die->trialNodalIncrement(), false).largest;
  const double cell = body.measureIncrement(die->trialNodalIncrement(), true).largest;
  EXPECT_GT(cell, 0.0);
  EXPECT_LE(cell, point * (1 + 1e-12));
  std::printf("  largest principal strain increment: point %.4e, cell mean %.4e\n", point, cell);
}

// A cloud too sparse for its supports stops at construction (increment 0) with the neighbour
// count in the message, never with a wrong answer.
TEST(DieModel, TooSmallSupportsStopWithADiagnostic) {
  test::DieScene scene = sceneA();
  scene.die.meshfree.dilation = 1.0;
  try {
    DieModel die = test::dieModel(scene);
    FAIL() << "expected NumericalBreakdown";
  } catch (const NumericalBreakdown& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("neighbours"), std::string::npos) << what;
    EXPECT_NE(what.find("increment 0"), std::string::npos) << what;
  }
}

TEST(DieModel, AnInvalidDieIsAUserError) {
  test::DieScene scene;  // no geometry, a material without moduli
  EXPECT_THROW({ DieModel die = test::dieModel(scene); }, UserError);
  scene = sceneA();
  scene.die.material = MooneyRivlinMaterial{4.0, 0.0, 0.0};  // no bulk modulus
  EXPECT_THROW({ DieModel die = test::dieModel(scene); }, UserError);
}

// Output with background cells of 2 nodal intervals (meshfree cell_intervals = 2): each node's
// stress in die_<tag>.csv is the stress of a material point near it (within one cell
// diagonal, 1e-9 MPa). Before the fix the output searched a one-interval cell grid, found no
// point in most cells and read points[-1] (garbage, or a segmentation fault at h = 19.5).
TEST(DieModel, OutputTakesEachNodesStressFromAPointOfItsOwnCell) {
  test::DieScene scene = sceneA(13, 11);
  scene.die.meshfree.cell_intervals = 2;
  DieModel die = test::dieModel(scene);
  advance(die, 5, 0.2);
  const std::string folder = test::temporaryFolder("flexdie_die_cells2");
  die.writeOutput(OutputRequest{"t", folder});
  std::ifstream in(folder + "/die_t.csv");
  std::string line;
  std::getline(in, line);
  const double diagonal = std::hypot(2 * 50.0 / 12, 2 * 40.0 / 10);
  int lines = 0;
  double largest = 0;
  while (std::getline(in, line)) {
    ++lines;
    std::vector<double> v;
    std::stringstream row(line);
    for (std::string cell; std::getline(row, cell, ',');) v.push_back(std::stod(cell));
    ASSERT_EQ(v.size(), 12u);
    const Eigen::Vector2d X(v[1], v[2]);
    double best = std::numeric_limits<double>::infinity();
    for (const MaterialPoint& p : die.body().points())
      if ((p.X - X).norm() <= diagonal)
        best = std::min(best, std::abs(p.sigma(0, 0) - v[7]) + std::abs(p.sigma(1, 1) - v[8]) +
                                  std::abs(p.sigma(2, 2) - v[9]) + std::abs(p.sigma(0, 1) - v[10]));
    largest = std::max(largest, std::abs(v[8]));
    EXPECT_LT(best, 1e-9) << "node " << v[0];
  }
  EXPECT_EQ(lines, 13 * 11);
  EXPECT_GT(largest, 0.01);  // the plate has loaded the die: the check compares real stresses
}

}  // namespace
}  // namespace flexdie

namespace flexdie {
namespace {

// Checkpoint round trip (docs/protocol.md, "Checkpoint and restart"): a die restored from the
// state of another, built from the same scene, writes the same bytes and then computes the same
// increments to the last bit (exact equality: restart must be bitwise). Scene A's die with
// tangent reuse, so that the restored die reuses the saved tangent rather than a new one.
TEST(DieModel, RestoredStateContinuesBitwise) {
  test::DieScene scene = sceneA();
  scene.die.tangent_reuse = 4;
  DieModel original = test::dieModel(scene);
  advance(original, 10, 0.1);
  DieModel restored = test::dieModel(scene);
  const auto [saved, again] = test::restoreFrom(original, restored, "die");
  EXPECT_EQ(again, saved);

  for (int k = 11; k <= 16; ++k) {
    IncrementLoad load;
    load.increment = k;
    load.stroke_increment = 0.1;
    const CondensedSystem a = original.condense(load), b = restored.condense(load);
    ASSERT_EQ((a.S - b.S).cwiseAbs().maxCoeff(), 0.0) << "increment " << k;
    ASSERT_EQ((a.g - b.g).cwiseAbs().maxCoeff(), 0.0) << "increment " << k;
    const Eigen::VectorXd dx = plateAnswer(a, 1e3);
    original.recover(dx);
    restored.recover(dx);
    EXPECT_EQ(original.commit(0.5), restored.commit(0.5)) << "increment " << k;
  }
}

}  // namespace
}  // namespace flexdie
