// Hydraulic bulge of scene A's sheet (Al1060, a = 50, t0 = 1, 33 elements) by pressure alone,
// pole-rise controlled to h = 30, past the pressure maximum; compared with Hill's membrane
// theory (R. Hill 1950, "A theory of the plastic bulging of a metal diaphragm by lateral
// pressure", Phil. Mag. 41: pole radius rho = (a^2 + h^2)/(2h), t = t0/(1 + (h/a)^2)^2,
// p = 2 sigma t / rho with sigma = K (eps0 + epsp)^n at the pole's equivalent strain
// epsp = -ln(t/t0) = 2 ln(1 + (h/a)^2)).
#include <gtest/gtest.h>

#include <filesystem>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>

#include "SheetTestDriver.hpp"
#include "tests/fixtures/TemporaryFolder.hpp"

namespace flexdie {
namespace {

// Outputs go to a temporary folder of this run, never into the source tree or the working
// directory.
const std::string& outputFolder() {
  static const std::string folder = test::temporaryFolder("flexdie_sheet_bulge").string();
  return folder;
}

constexpr double kA = 50, kT0 = 1.0, kK = 163.0, kN = 0.27, kEps0 = 0.0055;

double hillThickness(double h) {
  return kT0 / std::pow(1 + (h / kA) * (h / kA), 2);
}
double hillPressure(double h) {
  const double rho = (kA * kA + h * h) / (2 * h);
  const double t = hillThickness(h);
  const double sigma = kK * std::pow(kEps0 - std::log(t / kT0), kN);
  return 2 * sigma * t / rho;
}

std::vector<double> heights() {
  std::vector<double> h;
  for (int i = 1; i <= 30; ++i) h.push_back(i);
  h.insert(h.begin() + 19, 19.5);
  return h;
}

test::DriverRun bulgeRun(double strain_limit, const std::string& folder = "") {
  test::SheetScene scene = test::al1060Scene(FollowerPressureControl::PoleRise);
  scene.sheet.strain_increment_limit = strain_limit;
  SheetModel model = test::sheetModel(scene);
  IncrementLoad trial;
  trial.control_increment = 0.2;  // trial pole-rise increment [mm]; r1 r2 r3 cut it
  return test::driveLone(model, trial, "h", heights(), folder);
}

const test::DriverRun& defaultRun() {
  static const test::DriverRun run = bulgeRun(0.002, outputFolder());
  return run;
}

// The run itself: lands exactly on every reported height, reports the residual every increment,
// writes the profiles; wall time printed (Release: well under a second).
TEST(HydraulicBulge, ReachesThirtyLandingOnReportedHeights) {
  const test::DriverRun& run = defaultRun();
  std::printf("bulge: %ld increments, %.3f s wall\n", run.increments, run.seconds);
  std::map<std::string, int> kinds;
  for (const std::string& k : run.limiting_kinds) ++kinds[k];
  for (const auto& [k, count] : kinds)
    std::printf("  r_min set by %s: %d increments\n", k.c_str(), count);
  ASSERT_EQ(run.at_targets.size(), heights().size());
  EXPECT_NEAR(run.history.back().at("h"), 30.0, 1e-9);
  for (const Summary& s : run.history) {
    EXPECT_TRUE(s.count("residual_norm"));
    EXPECT_TRUE(std::isfinite(s.at("residual_norm")));
  }
  std::printf("  residual_norm at h = 10, 20, 30: %.2e %.2e %.2e\n",
              run.at_targets[9].at("residual_norm"), run.at_targets[20].at("residual_norm"),
              run.at_targets.back().at("residual_norm"));
  // Output at a reported height: header and one row per node, pole to clamp.
  std::ifstream csv(outputFolder() + "/profile_h19.5.csv");
  ASSERT_TRUE(csv.good());
  std::string line;
  std::getline(csv, line);
  EXPECT_EQ(line, "r0,r,z,t,eps_r,eps_theta,eps_t");
  int rows = 0;
  while (std::getline(csv, line)) ++rows;
  EXPECT_EQ(rows, 34);
}

// Hill's theory (header) against the run, printed for every height. Reference: Hill's formulas;
// they are approximations (spherical cap, particles moving on circles, no bending, no
// elasticity), so this is not a tolerance on numerical error: the bounds below are the
// envelope of the differences measured at 33 elements (thickness <= 5.6 %, pressure <= 6.2 %
// for 5 <= h <= 20), rounded up, as a regression guard; beyond h = 20 the differences are only
// printed (thickness 5.6 .. 6.4 %, pressure up to +11 % at h = 30). Where they come from: the
// computed bulge is not spherical (pole radius of curvature 51.7 mm at h = 30 against Hill's
// 56.7 mm) and thins less at the pole (t = 0.567 against 0.541) -- a strain-hardening sheet
// spreads the strain, and Hill's thickness formula contains no n at all.
// Mesh (33 / 66 / 132 elements) and step (r2 = 0.002 / 0.001) refinement change the pole
// thickness at h = 30 by < 0.6 %, so the difference is Hill's, not the discretisation's.
TEST(HydraulicBulge, AgainstHillsTheory) {
  const test::DriverRun& run = defaultRun();
  std::printf("%6s %10s %10s %8s %10s %10s %8s\n", "h", "t_pole", "t_Hill", "dt[%]", "p", "p_Hill",
              "dp[%]");
  for (const Summary& s : run.at_targets) {
    const double h = s.at("h");
    const double dt = s.at("pole_thickness") / hillThickness(h) - 1;
    const double dp = s.at("pressure") / hillPressure(h) - 1;
    std::printf("%6.1f %10.5f %10.5f %8.2f %10.5f %10.5f %8.2f\n", h, s.at("pole_thickness"),
                hillThickness(h), 100 * dt, s.at("pressure"), hillPressure(h), 100 * dp);
    if (h >= 5 && h <= 20) {
      EXPECT_LT(std::abs(dt), 0.06) << "h = " << h;
      EXPECT_LT(std::abs(dp), 0.065) << "h = " << h;
    }
  }
}

// The pressure maximum. Hill's p(h) peaks near h = 28 (computed here); the shell model's peak
// lies later, because it thins less at the pole (previous test). The pole-rise control (pressure
// as the bordered unknown) carries the run through the maximum: the run is continued to h = 36
// and the pressure must fall after its peak. Reference: Hill's peak location, printed; the
// computed peak is asserted to lie in (28, 36) with a falling pressure after it.
TEST(HydraulicBulge, PassesThePressureMaximum) {
  double hill_peak_h = 0, hill_peak_p = 0;
  for (double h = 10; h <= 40; h += 0.01)
    if (hillPressure(h) > hill_peak_p) hill_peak_p = hillPressure(h), hill_peak_h = h;
  test::SheetScene scene = test::al1060Scene(FollowerPressureControl::PoleRise);
  SheetModel model = test::sheetModel(scene);
  IncrementLoad trial;
  trial.control_increment = 0.2;
  const test::DriverRun run = test::driveLone(model, trial, "h", {30, 36});
  double peak_p = 0, peak_h = 0;
  for (const Summary& s : run.history)
    if (s.at("pressure") > peak_p) peak_p = s.at("pressure"), peak_h = s.at("h");
  std::printf(
      "pressure maximum: computed p = %.4f at h = %.2f; Hill p = %.4f "
      "at h = %.2f; p at h = 36: %.4f\n",
      peak_p, peak_h, hill_peak_p, hill_peak_h, run.history.back().at("pressure"));
  EXPECT_NEAR(hill_peak_h, 28.0, 1.0);
  EXPECT_GT(peak_h, 28.0);
  EXPECT_LT(peak_h, 35.5);
  EXPECT_LT(run.history.back().at("pressure"), peak_p * (1 - 1e-3));
}

// Step-size independence: halving the r2 limit (0.002 -> 0.001) changes the pole thickness at
// h = 30 by < 1 % (issue 3).
TEST(HydraulicBulge, HalvingTheStrainLimitChangesThePoleThicknessByLessThanOnePercent) {
  const double t_default = defaultRun().at_targets.back().at("pole_thickness");
  const test::DriverRun fine = bulgeRun(0.001);
  const double t_fine = fine.at_targets.back().at("pole_thickness");
  std::printf(
      "pole thickness at h = 30: r2 = 0.002: %.5f (%ld increments), r2 = 0.001: %.5f "
      "(%ld increments), change %.3f %%\n",
      t_default, defaultRun().increments, t_fine, fine.increments, 100 * (t_default / t_fine - 1));
  EXPECT_LT(std::abs(t_default / t_fine - 1), 0.01);
}

// Drift correction: |f| / sigma_y <= 1e-3 at every plastic point after the whole run (issue 3;
// the correction itself iterates to 1e-12).
TEST(HydraulicBulge, PlasticPointsStayOnTheYieldSurface) {
  const Summary& last = defaultRun().history.back();
  std::printf("after the bulge: %g plastic points, max |f|/sigma_y = %.3e\n",
              last.at("plastic_points"), last.at("max_yield_violation"));
  EXPECT_GT(last.at("plastic_points"), 0);
  EXPECT_LE(last.at("max_yield_violation"), 1e-3);
}

// Pressure control and pole-rise control describe the same equilibrium path: a run under
// pressure control to p = 2.0 MPa lands at the h the pole-rise run has at that pressure
// (interpolated); tolerance 0.5 % (the two paths are discretised differently).
TEST(HydraulicBulge, PressureControlFollowsTheSamePath) {
  SheetModel model = test::sheetModel(test::al1060Scene(FollowerPressureControl::Pressure));
  IncrementLoad trial;
  trial.pressure_increment = 0.02;
  const test::DriverRun run = test::driveLone(model, trial, "pressure", {2.0});
  const double h_pressure = run.history.back().at("h");
  const auto& hist = defaultRun().history;
  double h_rise = 0;
  for (size_t i = 1; i < hist.size(); ++i)
    if (hist[i - 1].at("pressure") <= 2.0 && hist[i].at("pressure") > 2.0) {
      const double f = (2.0 - hist[i - 1].at("pressure")) /
                       (hist[i].at("pressure") - hist[i - 1].at("pressure"));
      h_rise = hist[i - 1].at("h") + f * (hist[i].at("h") - hist[i - 1].at("h"));
      break;
    }
  std::printf("p = 2.0: h = %.4f under pressure control (%ld increments), %.4f under pole-rise\n",
              h_pressure, run.increments, h_rise);
  EXPECT_NEAR(h_pressure / h_rise, 1.0, 0.005);
}

// Hard variant H2's sheet (t0 = 0.2) in the hydraulic bulge: no shear locking with plasticity.
// A membrane scales with t0 (p/t0 and t/t0 are functions of h alone); two effects do not: the
// bending stiffness, and the pressure acting on the bottom (inner) face, whose radius is
// rho - t/2, so p = 2 sigma t / rho (1 + t/rho) roughly: +1.8 % for t0 = 1 at h = 30, +0.4 % for
// t0 = 0.2. Measured: the thin sheet needs 1.8 .. 2.2 % less p/t0 and thins 0.2 .. 1.2 % more.
// Reference: the t0 = 1 run scaled by t0; tolerance 3 % on both, and the thin sheet must not be
// stiffer (p/t0 at most +0.5 %): a shear-locking element would make it orders of magnitude
// stiffer.
TEST(HydraulicBulge, ThinSheetOfVariantH2ScalesLikeAMembrane) {
  test::SheetScene scene = test::al1060Scene(FollowerPressureControl::PoleRise);
  scene.sheet.thickness = 0.2;
  scene.sheet.mid_surface_z = 40.1;
  SheetModel model = test::sheetModel(scene);
  IncrementLoad trial;
  trial.control_increment = 0.2;
  const test::DriverRun thin = test::driveLone(model, trial, "h", {10, 20, 30});
  const test::DriverRun& thick = defaultRun();
  const int index[3] = {9, 20, 30};  // h = 10, 20, 30 in heights()
  for (int i = 0; i < 3; ++i) {
    const Summary& a = thin.at_targets[i];
    const Summary& b = thick.at_targets[index[i]];
    const double dt = (a.at("pole_thickness") / 0.2) / b.at("pole_thickness") - 1;
    const double dp = (a.at("pressure") / 0.2) / b.at("pressure") - 1;
    std::printf(
        "h = %4.1f: t0 = 0.2 vs t0 = 1 scaled: t/t0 %+.3f %%, p/t0 %+.3f %% (%ld increments)\n",
        a.at("h"), 100 * dt, 100 * dp, thin.increments);
    EXPECT_LT(std::abs(dt), 0.03);
    EXPECT_LT(std::abs(dp), 0.03);
    EXPECT_LT(dp, 0.005);
  }
}

}  // namespace
}  // namespace flexdie
