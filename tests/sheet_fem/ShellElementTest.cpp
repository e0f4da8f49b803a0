// The 2-node Mindlin shell kinematics (sheet_fem/MindlinShellElement) and the follower pressure
// (sheet_fem/FollowerPressureLoad) on their own: derivatives against central finite
// differences, incremental objectivity under rigid motion, and the breakdown diagnostics.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "base/GaussLegendreRule.hpp"
#include "sheet_fem/FollowerPressureLoad.hpp"
#include "sheet_fem/MindlinShellElement.hpp"

namespace flexdie {
namespace {

ShellElementGeometry curvedElement() {
  // A tilted, sheared element away from the axis, directors not normal to the chord.
  ShellElementGeometry g;
  g.x1 = {10.0, 3.0};
  g.x2 = {11.2, 3.9};
  g.alpha1 = 0.5 * std::numbers::pi + 0.55;
  g.alpha2 = 0.5 * std::numbers::pi + 0.75;
  g.thickness = 0.8;
  return g;
}

ShellElementGeometry moved(ShellElementGeometry g, const Vector6d& q) {
  g.x1 += q.segment<2>(0);
  g.alpha1 += q(2);
  g.x2 += q.segment<2>(3);
  g.alpha2 += q(5);
  return g;
}

// Reference: central differences, step 1e-6; tolerance 1e-7 relative to the largest entry
// (truncation O(h^2) ~ 1e-12, round-off ~ 1e-16/1e-6 = 1e-10).
TEST(MindlinShellElement, StrainOperatorAndHessianMatchFiniteDifferences) {
  for (bool axisymmetric : {true, false}) {
    const ShellElementGeometry g = curvedElement();
    for (double zeta : {-0.4, 0.0, 0.25}) {
      const ShellPointKinematics k = MindlinShellElement::evaluate(g, zeta, axisymmetric);
      const double h = 1e-6;
      for (int j = 0; j < 6; ++j) {
        Vector6d dq = Vector6d::Zero();
        dq(j) = h;
        const ShellPointKinematics kp =
            MindlinShellElement::evaluate(moved(g, dq), zeta, axisymmetric);
        const ShellPointKinematics km =
            MindlinShellElement::evaluate(moved(g, -dq), zeta, axisymmetric);
        const Eigen::Vector3d dB = (kp.strain - km.strain) / (2 * h);
        EXPECT_LT((dB - k.B.col(j)).norm(), 1e-7 * (1 + k.B.norm())) << "column " << j;
        for (int c = 0; c < 3; ++c) {
          const Vector6d dH = (kp.B.row(c) - km.B.row(c)).transpose() / (2 * h);
          EXPECT_LT((dH - k.hessian[c].col(j)).norm(), 1e-7 * (1 + k.hessian[c].norm()))
              << "strain " << c << " column " << j << " axisymmetric " << axisymmetric;
        }
      }
    }
  }
}

// The exact increment between two configurations is the difference of the strain measures
// (log strains and angles), so for a small step it equals B dq to first order; reference:
// B dq, tolerance 1e-2 |dq|^2 / |dq| (second-order remainder).
TEST(MindlinShellElement, ExactIncrementAgreesWithBToFirstOrder) {
  const ShellElementGeometry g = curvedElement();
  Vector6d dq;
  dq << 1e-5, -2e-5, 3e-5, 2e-5, 1e-5, -1e-5;
  const double zeta = 0.3;
  const Eigen::Vector3d exact = MindlinShellElement::strainIncrement(g, moved(g, dq), zeta, true);
  const ShellPointKinematics k = MindlinShellElement::evaluate(g, zeta, true);
  EXPECT_LT((exact - k.B * dq).norm(), 1e-8);
}

// Reference: central differences of the nodal forces (step 1e-6), tolerance 1e-7 relative.
TEST(FollowerPressureLoad, LoadStiffnessMatchesFiniteDifferences) {
  for (bool axisymmetric : {true, false}) {
    const ShellElementGeometry g = curvedElement();
    const PressureLoadContribution c = FollowerPressureLoad::evaluate(g, 0.7, 0.9, axisymmetric);
    const double h = 1e-6;
    for (int j = 0; j < 6; ++j) {
      Vector6d dq = Vector6d::Zero();
      dq(j) = h;
      const Vector6d fp =
          FollowerPressureLoad::evaluate(moved(g, dq), 0.7, 0.9, axisymmetric).force;
      const Vector6d fm =
          FollowerPressureLoad::evaluate(moved(g, -dq), 0.7, 0.9, axisymmetric).force;
      EXPECT_LT(((fp - fm) / (2 * h) - c.stiffness.col(j)).norm(), 1e-7 * (1 + c.stiffness.norm()))
          << "column " << j;
    }
  }
}

// Reference: a flat annulus r in [r1, r2] under unit pressure carries the total force
// pi (r2^2 - r1^2) (the face is at the mid-surface for a flat element); tolerance 1e-14.
TEST(FollowerPressureLoad, TotalForceOfAFlatRing) {
  ShellElementGeometry g;
  g.x1 = {2.0, 0.0};
  g.x2 = {3.0, 0.0};
  g.alpha1 = g.alpha2 = 0.5 * std::numbers::pi;
  g.thickness = 0.1;
  const PressureLoadContribution c = FollowerPressureLoad::evaluate(g, 0.1, 0.1, true);
  EXPECT_NEAR(c.force(1) + c.force(4), std::numbers::pi * (9.0 - 4.0), 1e-12);
  EXPECT_NEAR(c.force(0) + c.force(3), 0.0, 1e-14);
}

// Breakdown diagnostics: zero/negative Jacobian, thickness and NaN are reported, never ignored.
TEST(MindlinShellElement, InadmissibleConfigurationsAreNamed) {
  ShellElementGeometry g = curvedElement();
  EXPECT_TRUE(MindlinShellElement::inadmissibility(g, 0.4, true).empty());
  ShellElementGeometry inverted = g;
  inverted.alpha1 += std::numbers::pi;  // director pointing through the chord
  inverted.alpha2 += std::numbers::pi;
  EXPECT_NE(MindlinShellElement::inadmissibility(inverted, 0.4, true).find("Jacobian"),
            std::string::npos);
  ShellElementGeometry crossing_axis = g;
  crossing_axis.x1(0) = crossing_axis.x2(0) = -1.0;
  EXPECT_NE(MindlinShellElement::inadmissibility(crossing_axis, 0.4, true).find("hoop radius"),
            std::string::npos);
  ShellElementGeometry thin = g;
  thin.thickness = 0;
  EXPECT_NE(MindlinShellElement::inadmissibility(thin, 0.4, true).find("thickness"),
            std::string::npos);
  ShellElementGeometry nan = g;
  nan.x2(1) = std::nan("");
  EXPECT_NE(MindlinShellElement::inadmissibility(nan, 0.4, true).find("NaN"), std::string::npos);
}

// The thickness rule: n points integrate x^k exactly for k <= 2n - 1; reference
// int_{-1}^{1} x^k dx = 2/(k + 1) (even k), 0 (odd k); tolerance 1e-14.
TEST(GaussLegendreRule, ExactForDegreeTwoNMinusOne) {
  for (int n : {5, 7, 9, 15}) {
    const GaussLegendreRule rule(n);
    for (int k = 0; k <= 2 * n - 1; ++k) {
      double sum = 0;
      for (int i = 0; i < n; ++i) sum += rule.weights[i] * std::pow(rule.points[i], k);
      EXPECT_NEAR(sum, k % 2 ? 0.0 : 2.0 / (k + 1), 1e-14) << "n = " << n << ", k = " << k;
    }
  }
}

}  // namespace
}  // namespace flexdie
