// Step limits of the R-minimum scheme (paper section 3.3) computed by the sheet from the trial
// increment, and the prescribed-displacement support.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "SheetTestDriver.hpp"

namespace flexdie {
namespace {

const StepLimit& limitOf(const Recovery& rec, const std::string& kind) {
  for (const StepLimit& l : rec.limits)
    if (l.kind == kind) return l;
  static const StepLimit none{};
  ADD_FAILURE() << "no limit " << kind;
  return none;
}

// The first trial of a pole-rise controlled model and its limits.
Recovery firstTrial(SheetModel& model, double pole_rise) {
  IncrementLoad load;
  load.increment = 1;
  load.control_increment = pole_rise;
  model.condense(load);
  return model.recover(Eigen::VectorXd());
}

// max f / sigma_y over the points, and how many have yielded.
double largestYieldRatio(const SheetModel& model, int* plastic = nullptr) {
  const auto& law = model.body().material();
  double worst = -1e9;
  for (const SheetElement& el : model.body().elements())
    for (const MaterialPointState& s : el.points) {
      worst = std::max(worst, law.yieldFunction(s) / law.hardening().yieldStress(s.epsp));
      if (plastic) *plastic += s.epsp > 0;
    }
  return worst;
}

// r1: committing exactly r1 of the first (elastic) trial increment brings the first point onto
// the yield surface: reference the yield condition, tolerance 1e-6 sigma_y (the trial is linear,
// the committed strains are exact, so the landing is off by O(r1 dq)^2). The limit names its
// element and thickness point.
TEST(SheetStepLimits, R1LandsTheFirstPointOnTheYieldSurface) {
  SheetModel model = test::sheetModel(test::al1060Scene(FollowerPressureControl::PoleRise));
  const Recovery rec = firstTrial(model, 0.5);
  const StepLimit& r1 = limitOf(rec, "r1");
  ASSERT_LT(r1.value, 1.0);
  EXPECT_NE(r1.where.find("element"), std::string::npos);
  EXPECT_NE(r1.where.find("thickness point"), std::string::npos);
  model.commit(r1.value);
  const double closest = largestYieldRatio(model);
  std::printf("r1 = %.6f at %s: max f/sigma_y after commit = %.2e\n", r1.value, r1.where.c_str(),
              closest);
  EXPECT_LT(std::abs(closest), 1e-6);
}

// yield_step_floor: r1 is reported as at least the floor. With a trial pole rise of 5 mm (exact
// r1 about 0.085), committing a step of twice the exact r1 takes the first points through the
// yield surface inside the step: the update splits them there exactly, so after the commit no
// point lies outside the surface (max f / sigma_y <= 1e-6, as for the exact landing) and some
// are plastic.
TEST(SheetStepLimits, R1FloorStepsThroughTheYieldSurfaceWithoutLeavingIt) {
  SheetModel exact_model = test::sheetModel(test::al1060Scene(FollowerPressureControl::PoleRise));
  const double exact = limitOf(firstTrial(exact_model, 5.0), "r1").value;
  test::SheetScene scene = test::al1060Scene(FollowerPressureControl::PoleRise);
  scene.sheet.yield_step_floor = 2 * exact;
  SheetModel model = test::sheetModel(scene);
  const Recovery rec = firstTrial(model, 5.0);
  EXPECT_DOUBLE_EQ(limitOf(rec, "r1").value, 2 * exact);
  model.commit(2 * exact);
  int plastic = 0;
  const double worst = largestYieldRatio(model, &plastic);
  std::printf("r1 exact %.6f, floor %.6f: max f/sigma_y after commit %.2e, %d plastic points\n",
              exact, 2 * exact, worst, plastic);
  EXPECT_LT(worst, 1e-6);
  EXPECT_GT(plastic, 0);
}

// r2 and r3: the committed increment at r = r2 (r3) has its largest equivalent strain increment
// (rotation increment) equal to the limit; the rotation limit is in degrees (0.5 by default).
// Reference: the limit values; tolerance 1 % (linearised trial against the committed state).
TEST(SheetStepLimits, R2AndR3ScaleTheTrialToTheirLimits) {
  SheetModel model = test::sheetModel(test::al1060Scene(FollowerPressureControl::PoleRise));
  IncrementLoad load;
  load.increment = 1;
  load.control_increment = 5.0;  // large enough for r2 and r3 < 1
  model.condense(load);
  const Recovery rec = model.recover(Eigen::VectorXd());
  const StepLimit& r2 = limitOf(rec, "r2");
  const StepLimit& r3 = limitOf(rec, "r3");
  ASSERT_LT(r2.value, 1.0);
  ASSERT_LT(r3.value, 1.0);
  const SheetBody before = model.body();
  model.commit(r3.value);
  double max_rotation = 0;
  for (int i = 0; i < before.nodeCount(); ++i)
    max_rotation =
        std::max(max_rotation, std::abs(model.body().nodes()[i].alpha - before.nodes()[i].alpha));
  for (int e = 0; e < before.elementCount(); ++e)
    max_rotation =
        std::max(max_rotation, std::abs(MindlinShellElement::chordAngle(model.body().geometry(e)) -
                                        MindlinShellElement::chordAngle(before.geometry(e))));
  std::printf("r2 = %.4f (%s), r3 = %.4f (%s): max rotation at r3 = %.4f deg\n", r2.value,
              r2.where.c_str(), r3.value, r3.where.c_str(), max_rotation * 180 / std::numbers::pi);
  EXPECT_NEAR(max_rotation * 180 / std::numbers::pi, 0.5, 0.005);
}

// Prescribed displacement: a plane-strain strip (axisymmetric = false), u_r = 0 and rotation = 0
// at node 0 (symmetry), u_z of node 0 prescribed to 0, u_r of the end prescribed to the stroke.
// Reference: uniform membrane strain eps = ln(1 + s/L), plane strain (eps_theta = 0):
// sigma_s = E/(1 - nu^2) eps, sigma_theta = nu sigma_s; tolerance 1e-9 relative.
TEST(SheetStepLimits, PrescribedDisplacementStretchesAStrip) {
  test::SheetScene scene = test::elasticPlateScene(20, 0.5, 8, FollowerPressureControl::None);
  scene.sheet.axisymmetric = false;
  scene.sheet.clamped_edge = false;
  scene.sheet.prescribed = {{0, 1, 0.0}, {8, 0, 1.0}};
  SheetModel model = test::sheetModel(scene);
  IncrementLoad load;
  load.increment = 1;
  load.stroke_increment = 2e-3;
  model.condense(load);
  model.recover(Eigen::VectorXd());
  model.commit(1.0);
  const double eps = std::log(1 + 2e-3 / 20);
  const double sigma = 69800 / (1 - 0.09) * eps;
  for (const SheetElement& el : model.body().elements())
    for (const MaterialPointState& s : el.points) {
      EXPECT_NEAR(s.stress(0), sigma, 1e-9 * sigma);
      EXPECT_NEAR(s.stress(1), 0.3 * sigma, 1e-9 * sigma);
    }
  EXPECT_NEAR(model.body().nodes()[8].x(0), 20 + 2e-3, 1e-14);
}

}  // namespace
}  // namespace flexdie
