// The sheet as a coupled participant with interface DOFs (bottom and top faces): the Schur
// complement condensation against the uncondensed solve, the lever arm in G, the surfaces.
#include <gtest/gtest.h>
#include "base/ResidualForceCorrection.hpp"

#include <cmath>

#include "SheetTestDriver.hpp"
#include "base/Error.hpp"
#include "tests/fixtures/StateRoundTrip.hpp"

namespace flexdie {
namespace {

test::SheetScene contactScene(FollowerPressureControl control) {
  test::SheetScene scene = test::al1060Scene(control, 12);
  scene.sheet.bottom_face_contact = true;
  scene.sheet.top_face_contact = true;
  return scene;
}

// A lone participant with interface DOFs: the coupler's answer without contact is x = S^-1 g.
void advanceAlone(SheetModel& model, const IncrementLoad& trial, int increments) {
  double last_r_min = 1;
  for (int k = 0; k < increments; ++k) {
    IncrementLoad load = trial;
    load.increment = model.committedIncrements() + 1;
    load.residual_step_fraction = residualStepFraction(last_r_min);
    const CondensedSystem cs = model.condense(load);
    const Recovery rec = model.recover(cs.S.fullPivLu().solve(cs.g));
    double r = 1;
    for (const StepLimit& l : rec.limits) r = std::min(r, l.value);
    model.commit(r);
    last_r_min = r;
  }
}

// Reference: the uncondensed reduced system (K + E G^T Kc G E^T) y = f + E f_c solved densely,
// with Kc a penalty spring on every face point (what the coupler adds); tolerance 1e-12
// relative (issue 3). Done in a plastic state, under both pressure controls.
TEST(SheetCondensation, CondensationThenRecoveryReproducesTheFullSolve) {
  for (FollowerPressureControl control :
       {FollowerPressureControl::PoleRise, FollowerPressureControl::Pressure}) {
    SheetModel model = test::sheetModel(contactScene(control));
    IncrementLoad trial;
    trial.control_increment = 0.2;
    trial.pressure_increment = 0.02;
    advanceAlone(model, trial, 40);
    ASSERT_GT(model.body().plasticPointCount(), 0);

    IncrementLoad load = trial;
    load.increment = model.committedIncrements() + 1;
    const CondensedSystem cs = model.condense(load);
    const Eigen::Index n = cs.S.rows(), m = cs.geometry.points.cols();
    ASSERT_EQ(n, static_cast<Eigen::Index>(cs.geometry.dof_names.size()));
    ASSERT_EQ(cs.geometry.G.rows(), 2 * m);
    Eigen::VectorXd kc(2 * m);
    for (Eigen::Index i = 0; i < 2 * m; ++i) kc(i) = 1e3 * (1 + (i % 5));
    const Eigen::MatrixXd G = Eigen::MatrixXd(cs.geometry.G);
    const Eigen::MatrixXd Kadd = G.transpose() * kc.asDiagonal() * G;
    const Eigen::VectorXd x = (cs.S + Kadd).fullPivLu().solve(cs.g);
    model.recover(x);
    const Eigen::VectorXd y_condensed = model.lastSolution();

    const auto& sys = model.lastSystem();
    Eigen::MatrixXd K = Eigen::MatrixXd(sys.K);
    for (Eigen::Index a = 0; a < n; ++a)
      for (Eigen::Index b = 0; b < n; ++b) K(sys.interface[a], sys.interface[b]) += Kadd(a, b);
    const Eigen::VectorXd y_full = K.fullPivLu().solve(sys.f);
    const double error = (y_condensed - y_full).norm() / y_full.norm();
    std::printf("%s control: n = %ld interface DOFs of %ld unknowns, relative difference %.2e\n",
                control == FollowerPressureControl::PoleRise ? "pole-rise" : "pressure",
                static_cast<long>(n), static_cast<long>(y_full.size()), error);
    EXPECT_LT(error, 1e-12);
  }
}

// G carries the rotation's lever arm: the face points of the committed state move by r G x to
// first order; reference: the positions after commit, tolerance 1e-3 |r G x| (second order).
// Surfaces: "bottom" outward_side -1, "top" +1, pole to clamp; the bottom face lies t/2 below.
TEST(SheetCondensation, InterfacePointsMoveByGTimesTheInterfaceIncrement) {
  SheetModel model = test::sheetModel(contactScene(FollowerPressureControl::Pressure));
  IncrementLoad trial;
  trial.pressure_increment = 0.02;
  advanceAlone(model, trial, 30);
  IncrementLoad load = trial;
  load.increment = model.committedIncrements() + 1;
  const CondensedSystem cs = model.condense(load);
  ASSERT_EQ(cs.geometry.surfaces.size(), 2u);
  EXPECT_EQ(cs.geometry.surfaces[0].name, "bottom");
  EXPECT_EQ(cs.geometry.surfaces[0].outward_side, -1);
  EXPECT_EQ(cs.geometry.surfaces[1].name, "top");
  EXPECT_EQ(cs.geometry.surfaces[1].outward_side, +1);
  const SheetNode& pole = model.body().nodes()[0];
  EXPECT_NEAR(cs.geometry.points(1, cs.geometry.surfaces[0].points[0]),
              pole.x(1) - 0.5 * pole.thickness, 1e-12);
  const Eigen::VectorXd x = cs.S.fullPivLu().solve(cs.g);
  model.recover(x);
  const double r = 0.01;
  const Eigen::VectorXd predicted = r * (cs.geometry.G * x);
  model.commit(r);
  const InterfaceGeometry after = model.interfaceGeometry();
  const Eigen::Matrix2Xd moved = after.points - cs.geometry.points;
  const Eigen::VectorXd actual = Eigen::Map<const Eigen::VectorXd>(moved.data(), moved.size());
  EXPECT_LT((actual - predicted).norm(), 1e-3 * predicted.norm());
}

// With neither face in contact the participant has n = 0 and S is 0 x 0.
TEST(SheetCondensation, NoContactFacesMeansNoInterface) {
  SheetModel model = test::sheetModel(test::al1060Scene(FollowerPressureControl::PoleRise));
  IncrementLoad load;
  load.increment = 1;
  load.control_increment = 0.1;
  const CondensedSystem cs = model.condense(load);
  EXPECT_EQ(cs.S.rows(), 0);
  EXPECT_EQ(cs.S.cols(), 0);
  EXPECT_EQ(cs.g.size(), 0);
  EXPECT_EQ(cs.geometry.points.cols(), 0);
  EXPECT_TRUE(cs.geometry.surfaces.empty());
}

// SchurCondensation on its own, on the sheet's real (non-symmetric, bordered) system with an
// arbitrary interface subset (every third unknown), so that the interior block is large:
// reference the dense solve of the same system with the interface values imposed through an
// added interface stiffness; tolerance 1e-12 relative.
TEST(SheetCondensation, SchurComplementOnAnArbitrarySubset) {
  SheetModel model = test::sheetModel(test::al1060Scene(FollowerPressureControl::PoleRise));
  IncrementLoad trial;
  trial.control_increment = 0.2;
  test::driveLone(model, trial, "h", {8.0});
  IncrementLoad load = trial;
  load.increment = model.committedIncrements() + 1;
  model.condense(load);
  const auto& sys = model.lastSystem();
  std::vector<int> subset;
  // Not the pole u_z (unknown 0) nor the pressure (last): their bordered pair must stay interior.
  for (int i = 1; i + 1 < sys.K.rows(); i += 3) subset.push_back(i);
  SchurCondensation schur;
  schur.condense(sys.K, sys.f, subset, "test");
  const Eigen::Index n = static_cast<Eigen::Index>(subset.size());
  const Eigen::MatrixXd Kadd = 1e4 * Eigen::MatrixXd::Identity(n, n);
  const Eigen::VectorXd x = (schur.S() + Kadd).fullPivLu().solve(schur.g());
  const Eigen::VectorXd y = schur.recover(x);
  Eigen::MatrixXd K = Eigen::MatrixXd(sys.K);
  for (Eigen::Index a = 0; a < n; ++a) K(subset[a], subset[a]) += Kadd(a, a);
  const Eigen::VectorXd y_full = K.fullPivLu().solve(sys.f);
  const double error = (y - y_full).norm() / y_full.norm();
  std::printf("Schur complement, %ld of %ld unknowns on the interface: relative difference %.2e\n",
              static_cast<long>(n), static_cast<long>(K.rows()), error);
  EXPECT_LT(error, 1e-12);
}

// setContactForces: the contact's total forces do not enter the right-hand side (the sheet keeps
// the interface forces it was given; the coupler corrects their lag behind the contact,
// coupler/InterfaceForceCorrection.hpp), only the residual norm: at the flat, stress-free start
// (f_int = 0) R = G^T f is the whole external force, so residual_norm = |R| / |f_ext| = 1.
// Tolerances: g bitwise unchanged; the norm 1e-14 (one division of two equal sums).
TEST(SheetCondensation, ContactForcesEnterTheResidualNormOnly) {
  test::SheetScene scene = contactScene(FollowerPressureControl::None);
  SheetModel plain = test::sheetModel(scene);
  SheetModel touched = test::sheetModel(scene);
  const InterfaceGeometry geo = touched.interfaceGeometry();
  Eigen::VectorXd f(2 * geo.points.cols());
  for (Eigen::Index i = 0; i < f.size(); ++i) f(i) = std::sin(1.0 + i);
  IncrementLoad load;
  load.increment = 1;
  load.stroke_increment = 0.1;
  touched.setContactForces(f);
  EXPECT_EQ(plain.condense(load).g, touched.condense(load).g);
  EXPECT_NEAR(touched.currentSummary().at("residual_norm"), 1.0, 1e-14);
  EXPECT_EQ(plain.currentSummary().at("residual_norm"), 0.0);
  EXPECT_THROW(touched.setContactForces(Eigen::VectorXd::Zero(3)), UserError);
}

}  // namespace
}  // namespace flexdie

namespace flexdie {
namespace {

// Checkpoint round trip (docs/protocol.md, "Checkpoint and restart"): a sheet restored from the
// state of another, built from the same scene, in a plastic state, writes the same bytes and then
// computes the same increments to the last bit (exact equality: restart must be bitwise).
TEST(SheetCondensation, RestoredStateContinuesBitwise) {
  const test::SheetScene scene = contactScene(FollowerPressureControl::Pressure);
  SheetModel original = test::sheetModel(scene);
  IncrementLoad trial;
  trial.pressure_increment = 0.02;
  advanceAlone(original, trial, 30);
  ASSERT_GT(original.body().plasticPointCount(), 0);
  SheetModel restored = test::sheetModel(scene);
  const auto [saved, again] = test::restoreFrom(original, restored, "sheet");
  EXPECT_EQ(again, saved);
  ASSERT_EQ(restored.committedIncrements(), original.committedIncrements());

  for (int k = 0; k < 5; ++k) {
    IncrementLoad load = trial;
    load.increment = original.committedIncrements() + 1;
    const CondensedSystem a = original.condense(load), b = restored.condense(load);
    ASSERT_EQ((a.S - b.S).cwiseAbs().maxCoeff(), 0.0) << "increment " << load.increment;
    ASSERT_EQ((a.g - b.g).cwiseAbs().maxCoeff(), 0.0) << "increment " << load.increment;
    const Eigen::VectorXd dx = a.S.fullPivLu().solve(a.g);
    original.recover(dx);
    restored.recover(dx);
    EXPECT_EQ(original.commit(0.5), restored.commit(0.5)) << "increment " << load.increment;
  }
}

}  // namespace
}  // namespace flexdie
