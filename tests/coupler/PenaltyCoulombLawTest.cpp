// coupler/PenaltyCoulombLaw on its own: one contact point's force law (paper eqs. 13-16) in a
// frame turned by 30 degrees, against the closed forms written out in each test. Tolerances are
// a few ulps of the numbers compared (1e-12 relative): every closed form is the same
// arithmetic in another order.
#include "coupler/PenaltyCoulombLaw.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

using namespace flexdie;

namespace {

const double kAngle = std::numbers::pi / 6;
const Eigen::Vector2d kNormal(-std::sin(kAngle), std::cos(kAngle));
const Eigen::Vector2d kTangent(std::cos(kAngle), std::sin(kAngle));

ContactForceState point(ContactState state, double lambda_n, double lambda_t) {
  ContactForceState c;
  c.state = state;
  c.lambda_n = lambda_n;
  c.lambda_t = lambda_t;
  c.beta_n = 1000;
  c.beta_t = 400;
  return c;
}

}  // namespace

// Stick: E = beta_n n n^T + beta_t t t^T (symmetric); slip with s = +1: E = beta_n (n - mu t) n^T,
// not symmetric for mu > 0; fc = -beta_n g0 / r_est m.
TEST(PenaltyCoulombLaw, TangentAndGapForceAreTheClosedForms) {
  const PenaltyCoulombLaw law(0.2);
  ContactForceState c = point(ContactState::Stick, 50, 0);
  const Eigen::Matrix2d stick =
      1000 * kNormal * kNormal.transpose() + 400 * kTangent * kTangent.transpose();
  EXPECT_LT((law.tangent(c, kNormal, kTangent, kNormal) - stick).norm(), 1e-12 * stick.norm());
  EXPECT_FALSE(law.unsymmetric(c));
  const Eigen::Vector2d f = law.gapForce(c, -0.01, 0.5, kNormal, kTangent);
  EXPECT_LT((f - 1000 * 0.01 / 0.5 * kNormal).norm(), 1e-12 * 20);

  c.state = ContactState::Slip;
  c.slip_sign = +1;
  const Eigen::Vector2d m = kNormal - 0.2 * kTangent;
  const Eigen::Matrix2d slip = 1000 * m * kNormal.transpose();
  EXPECT_LT((law.tangent(c, kNormal, kTangent, kNormal) - slip).norm(), 1e-12 * slip.norm());
  EXPECT_TRUE(law.unsymmetric(c));
  EXPECT_FALSE(PenaltyCoulombLaw(0.0).unsymmetric(c));
  EXPECT_EQ(PenaltyCoulombLaw(0.0).touchState(), ContactState::Slip);
  EXPECT_EQ(law.touchState(), ContactState::Stick);
}

// Force increments. Stick: d(lambda_n) = -beta_n (dg_n + g0 / r_est), d(lambda_t) = -beta_t dg_t.
// Slip (s = -1): lambda_t + d(lambda_t) = +mu (lambda_n + d(lambda_n)), on the cone.
TEST(PenaltyCoulombLaw, ForceIncrementsAreEquations13To16) {
  const PenaltyCoulombLaw law(0.3);
  ContactForceState c = point(ContactState::Stick, 50, 4);
  c.dgap_n = -0.02;
  c.dgap_t = 0.005;
  law.forceIncrements(c, -0.001, 0.25);
  EXPECT_NEAR(c.dlambda_n, 1000 * (0.02 + 0.004), 1e-12 * 24);
  EXPECT_NEAR(c.dlambda_t, -400 * 0.005, 1e-12 * 2);

  c.state = ContactState::Slip;
  c.slip_sign = -1;
  law.forceIncrements(c, -0.001, 0.25);
  EXPECT_NEAR(c.lambda_t + c.dlambda_t, 0.3 * (c.lambda_n + c.dlambda_n), 1e-12 * 25);
}

// r5 for lambda_n = 100, lambda_t = 10, d(lambda_n) = 20, d(lambda_t) = 40, mu = 0.25: the cone
// 10 + 40 r = 0.25 (100 + 20 r) at r = 15 / 35; with d(lambda_t) = -60 the other side,
// 10 - 60 r = -0.25 (100 + 20 r), at r = 35 / 55; inside the cone after the trial: 1; already
// on it and pushed outward: 0; a slipping point has no r5.
TEST(PenaltyCoulombLaw, StickSlipFractionIsWhereTheTrialMeetsTheCone) {
  const PenaltyCoulombLaw law(0.25);
  ContactForceState c = point(ContactState::Stick, 100, 10);
  c.dlambda_n = 20;
  c.dlambda_t = 40;
  EXPECT_NEAR(law.stickSlipFraction(c), 15.0 / 35.0, 1e-12);
  c.dlambda_t = -60;
  EXPECT_NEAR(law.stickSlipFraction(c), 35.0 / 55.0, 1e-12);
  c.dlambda_t = 5;  // 15 <= 0.25 * 120
  EXPECT_EQ(law.stickSlipFraction(c), 1.0);
  c.lambda_t = 25;  // on the cone, pushed outward
  c.dlambda_t = 40;
  EXPECT_EQ(law.stickSlipFraction(c), 0.0);
  c.state = ContactState::Slip;
  EXPECT_EQ(law.stickSlipFraction(c), 1.0);
  EXPECT_EQ(PenaltyCoulombLaw(0.0).stickSlipFraction(point(ContactState::Stick, 1, 5)), 1.0);
}

// r4's force part: lambda_n = 30 taken to 30 - 80 = -50 by the trial separates at r = 30 / 80;
// a force that stays compressive, or a point without force, gives no limit (1).
TEST(PenaltyCoulombLaw, SeparationFractionIsWhereTheNormalForceVanishes) {
  const PenaltyCoulombLaw law(0.1);
  ContactForceState c = point(ContactState::Stick, 30, 0);
  c.dlambda_n = -80;
  EXPECT_EQ(law.separationFraction(c), 30.0 / 80.0);
  c.dlambda_n = -20;
  EXPECT_EQ(law.separationFraction(c), 1.0);
  c.lambda_n = 0;
  c.dlambda_n = -80;
  EXPECT_EQ(law.separationFraction(c), 1.0);
}

// land(r): the forces advance by r times the increments; at the separation fraction the point
// is free with no force; at r5 it slips with lambda_t = -s mu lambda_n, s against lambda_t.
TEST(PenaltyCoulombLaw, LandingAtALimitChangesTheState) {
  const PenaltyCoulombLaw law(0.25);
  ContactForceState c = point(ContactState::Stick, 30, 2);
  c.dlambda_n = -80;
  law.land(c, law.separationFraction(c));
  EXPECT_EQ(c.state, ContactState::Free);
  EXPECT_EQ(c.lambda_n, 0.0);
  EXPECT_EQ(c.lambda_t, 0.0);

  c = point(ContactState::Stick, 100, 10);
  c.dlambda_n = 20;
  c.dlambda_t = 40;
  const double r = law.stickSlipFraction(c);
  law.land(c, r);
  EXPECT_EQ(c.state, ContactState::Slip);
  EXPECT_EQ(c.slip_sign, -1);  // lambda_t > 0: the slave slides along -t
  EXPECT_NEAR(c.lambda_n, 100 + 20 * 15.0 / 35.0, 1e-12 * 110);
  EXPECT_EQ(c.lambda_t, 0.25 * c.lambda_n);

  c = point(ContactState::Stick, 100, 10);
  c.dlambda_n = 20;
  c.dlambda_t = 5;
  law.land(c, 1.0);  // inside the cone: still sticking
  EXPECT_EQ(c.state, ContactState::Stick);
  EXPECT_EQ(c.lambda_n, 120.0);
  EXPECT_EQ(c.lambda_t, 15.0);
}
