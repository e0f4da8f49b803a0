// Clamped circular plate under uniform pressure (SheetModel driven directly, elastic).
//
// Mindlin thick-plate closed form (e.g. Reddy, "Theory and Analysis of Elastic Plates and
// Shells", 2nd ed., sec. 10.3): the shear part of the deflection of a clamped plate is
// w_s = p (a^2 - r^2) / (4 kappa G t), so at the centre
//   w0 = p a^4 / (64 D) [1 + 16 D / (kappa G t a^2)] = p a^4 / (64 D) [1 + 8/(3 kappa (1 - nu))
//   (t/a)^2]
// and with kappa = 5/6: 1 + 16/(5 (1 - nu)) (t/a)^2, D = E t^3 / (12 (1 - nu^2)).
// Kirchhoff limit: w0 = p a^4 / (64 D).
// Large deflection, immovable clamped edge (Timoshenko & Woinowsky-Krieger, "Theory of Plates
// and Shells", sec. 97, energy solution for nu = 0.3): w0/t + 0.488 (w0/t)^3 = p a^4 / (64 D t),
// and the converged von Karman solution (VonKarmanPlateReference.hpp).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "SheetTestDriver.hpp"
#include "VonKarmanPlateReference.hpp"

namespace flexdie {
namespace {

constexpr double kE = 69800, kNu = 0.3;

double rigidity(double t) {
  return kE * t * t * t / (12 * (1 - kNu * kNu));
}
double mindlinCentreDeflection(double p, double a, double t) {
  return p * std::pow(a, 4) / (64 * rigidity(t)) * (1 + 16 / (5 * (1 - kNu)) * (t / a) * (t / a));
}

// One small pressure increment from the flat state: the linear response (w0/t ~ 1e-5, so the
// geometric nonlinearity is ~1e-10 relative).
double linearCentreDeflection(double a, double t, int elements, double p) {
  SheetModel model =
      test::sheetModel(test::elasticPlateScene(a, t, elements, FollowerPressureControl::Pressure));
  IncrementLoad load;
  load.increment = 1;
  load.pressure_increment = p;
  model.condense(load);
  const Recovery rec = model.recover(Eigen::VectorXd());
  for (const StepLimit& l : rec.limits) EXPECT_GT(l.value, 1.0) << l.kind;
  return model.commit(1.0).at("h");
}

// Reference: Mindlin closed form above, t/a = 0.1; tolerance 1 % at the default mesh (33
// elements); the error falls as h^2 over 4 meshes (observed order within [1.8, 2.2]).
TEST(ClampedPlate, ThickPlateMatchesMindlinAndConvergesAtSecondOrder) {
  const double a = 10, t = 1, p = 1e-3;
  const double w_ref = mindlinCentreDeflection(p, a, t);
  const double w33 = linearCentreDeflection(a, t, 33, p);
  std::printf("t/a = 0.1, 33 elements: w0 = %.6e, Mindlin %.6e, error %.3f %%\n", w33, w_ref,
              100 * (w33 / w_ref - 1));
  EXPECT_LT(std::abs(w33 / w_ref - 1), 0.01);
  std::vector<double> errors;
  for (int n : {5, 10, 20, 40}) {
    errors.push_back(std::abs(linearCentreDeflection(a, t, n, p) / w_ref - 1));
    std::printf("  %2d elements: relative error %.4e%s\n", n, errors.back(),
                errors.size() > 1 ? "" : "");
  }
  for (size_t i = 1; i < errors.size(); ++i) {
    const double order = std::log2(errors[i - 1] / errors[i]);
    std::printf("  observed order %.3f\n", order);
    EXPECT_GT(order, 1.8);
    EXPECT_LT(order, 2.2);
  }
}

// Reference: Kirchhoff w0 = p a^4 / (64 D), t/a = 0.004 (scene A's a = 50 with H2's t0 = 0.2);
// tolerance 2 % (issue 3): no shear locking of the one-point-integrated element.
TEST(ClampedPlate, ThinPlateHasNoShearLocking) {
  const double a = 50, t = 0.2, p = 1e-7;
  const double w_ref = p * std::pow(a, 4) / (64 * rigidity(t));
  for (int n : {33, 10}) {
    const double w = linearCentreDeflection(a, t, n, p);
    std::printf("t/a = 0.004, %d elements: w0 = %.6e, Kirchhoff %.6e, error %.3f %%\n", n, w, w_ref,
                100 * (w / w_ref - 1));
    if (n == 33) {
      EXPECT_LT(std::abs(w / w_ref - 1), 0.02);
    }
  }
}

// Large deflection, immovable clamped edge, t/a = 0.01, pole-rise controlled so the driver lands
// exactly on w0/t = 0.5, 1, 1.5, 2 (the updated Lagrangian scheme's geometric nonlinearity).
// References:
//  (1) Timoshenko's formula w0/t + 0.488 (w0/t)^3 = p a^4/(64 D t) (issue 3 asks for 3 %). It
//      is the Ritz solution with ONE deflection term (1 - rho^2)^2 and two radial terms: the
//      independent Ritz solver of VonKarmanPlateReference.hpp reproduces its coefficient
//      (0.4835 with those 1 + 2 terms) and shows it is not converged: with 6 + 6 and 8 + 8
//      terms (identical to 1e-3) the exact von Karman curve is p a^4/(64 D t) = 0.5687, 1.5606,
//      3.4434, 6.7285 at w0/t = 0.5, 1, 1.5, 2, i.e. 1.3 %, 4.9 %, 9.9 %, 14.0 % above the
//      formula. So the formula is checked to 3 % only where it holds (w0/t <= 0.5).
//  (2) The converged 8 + 8-term von Karman Ritz solution: tolerance 1 % up to w0 = 2 t (the
//      sheet element is Mindlin with exact kinematics; the shear part is 5e-4 here, and the
//      moderate-rotation von Karman strains differ from the exact ones by O(w'^2) ~ 2e-3).
TEST(ClampedPlate, LargeDeflectionWithImmovableEdge) {
  const double a = 50, t = 0.5;
  SheetModel model =
      test::sheetModel(test::elasticPlateScene(a, t, 33, FollowerPressureControl::PoleRise));
  IncrementLoad trial;
  trial.control_increment = t / 50;
  const std::vector<double> w = {0.5 * t, 1.0 * t, 1.5 * t, 2.0 * t};
  const test::DriverRun run = test::driveLone(model, trial, "h", w);
  test::VonKarmanPlateReference ritz(a, t, kE, kNu, 8);
  const double scale = 64 * rigidity(t) * t / std::pow(a, 4);
  for (size_t i = 0; i < w.size(); ++i) {
    const double x = w[i] / t;
    const double p_formula = scale * (x + 0.488 * x * x * x);
    const double p_ritz = ritz.pressureAt(w[i]);
    const double p = run.at_targets[i].at("pressure");
    std::printf(
        "w0/t = %.1f: p = %.6e, von Karman (8+8 Ritz) %.6e (%+.2f %%), Timoshenko formula "
        "%.6e (%+.2f %%), residual %.1e\n",
        x, p, p_ritz, 100 * (p / p_ritz - 1), p_formula, 100 * (p / p_formula - 1),
        run.at_targets[i].at("residual_norm"));
    EXPECT_LT(std::abs(p / p_ritz - 1), 0.01);
    if (x <= 0.5) {
      EXPECT_LT(std::abs(p / p_formula - 1), 0.03);
    }
  }
  std::printf("large deflection: %ld increments\n", run.increments);
}

// The reference itself: with Timoshenko's assumed fields (1 + 2 terms) it reproduces his
// coefficient 0.488 (to 1 %), and 6 + 6 vs 8 + 8 terms agree to 1e-3 (converged).
TEST(ClampedPlate, VonKarmanReferenceReproducesTimoshenkoAndConverges) {
  const double a = 50, t = 0.5, scale = 64 * rigidity(t) * t / std::pow(a, 4);
  test::VonKarmanPlateReference two_term(a, t, kE, kNu, 1, 2);
  const double c = (two_term.pressureAt(2 * t) / scale - 2) / 8;
  EXPECT_NEAR(c, 0.488, 0.01 * 0.488);
  test::VonKarmanPlateReference six(a, t, kE, kNu, 6), eight(a, t, kE, kNu, 8);
  EXPECT_NEAR(six.pressureAt(2 * t) / eight.pressureAt(2 * t), 1.0, 1e-3);
}

}  // namespace
}  // namespace flexdie
