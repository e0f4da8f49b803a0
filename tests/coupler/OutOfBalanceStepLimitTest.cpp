#include "coupler/OutOfBalanceStepLimit.hpp"

#include <gtest/gtest.h>

#include <cmath>

using namespace flexdie;

// Closed form: a residual that scales as the step squared, R(r) = c r^2, observed after a step
// r_last gives r6 = r_last sqrt(tol / (c r_last^2)) = sqrt(tol / c), whatever r_last is; the
// next step of that size leaves R = tol exactly (to round-off).
TEST(OutOfBalanceStepLimit, AResidualGrowingAsTheStepSquaredGivesTheStepThatLeavesTheTolerance) {
  const double c = 25.0, tol = 0.01;  // r6 = sqrt(0.01 / 25) = 0.02
  for (double r_last : {0.015, 0.02, 0.025}) {
    OutOfBalanceStepLimit limit(tol);
    limit.observe(r_last, c * r_last * r_last);
    const auto r6 = limit.limit(0.03);  // the other limits' step: its floor 0.015 is below r6
    ASSERT_TRUE(r6.has_value());
    EXPECT_NEAR(r6->value, 0.02, 1e-15) << "r_last " << r_last;
    EXPECT_NEAR(c * r6->value * r6->value, tol, 1e-15);
    EXPECT_EQ(r6->kind, "r6");
    EXPECT_EQ(r6->who, "coupler");
  }
}

// Iterated on the same closed form from far off, the limit reaches sqrt(tol / c) and stays
// there: each step moves by at most the growth or shrink bound.
TEST(OutOfBalanceStepLimit, ConvergesOnTheClosedFormWithinItsBounds) {
  const double c = 4.0, tol = 1e-4;  // sqrt(tol / c) = 0.005
  for (double r : {1e-4, 0.5}) {
    OutOfBalanceStepLimit limit(tol);
    for (int k = 0; k < 40; ++k) {
      limit.observe(r, c * r * r);
      const double next = limit.limit(1e-4)->value;  // floor 5e-5, below every step here
      EXPECT_LE(next, OutOfBalanceStepLimit::kGrowth * r * (1 + 1e-15));
      EXPECT_GE(next, OutOfBalanceStepLimit::kShrink * r * (1 - 1e-15));
      r = next;
    }
    EXPECT_NEAR(r, 0.005, 1e-15);
  }
}

// The bounds: after a residual far below the tolerance (an equilibrium iteration removed it) the
// step grows by at most kGrowth; after one far above by at most kShrink; and never below kFloor
// times the other limits' step, so that a residual the step does not make cannot shrink it
// without end. None without a tolerance or before a step is observed.
TEST(OutOfBalanceStepLimit, GrowthShrinkAndFloorBoundTheStep) {
  const double others = 0.015;  // the other limits' step: floor 0.0075
  OutOfBalanceStepLimit limit(0.01);
  EXPECT_FALSE(limit.limit(others).has_value());
  limit.observe(0.02, 1e-9);
  EXPECT_DOUBLE_EQ(limit.limit(others)->value, OutOfBalanceStepLimit::kGrowth * 0.02);
  limit.observe(0.02, 1.0);
  EXPECT_DOUBLE_EQ(limit.limit(others)->value, OutOfBalanceStepLimit::kShrink * 0.02);
  EXPECT_DOUBLE_EQ(limit.limit(0.05)->value, OutOfBalanceStepLimit::kFloor * 0.05);
  limit.observe(0.02, 0.0);
  EXPECT_DOUBLE_EQ(limit.limit(others)->value, OutOfBalanceStepLimit::kGrowth * 0.02);
  limit.observe(0.02, std::nan(""));
  EXPECT_DOUBLE_EQ(limit.limit(others)->value, OutOfBalanceStepLimit::kShrink * 0.02);
  OutOfBalanceStepLimit off(0.0);
  off.observe(0.02, 1.0);
  EXPECT_FALSE(off.limit(others).has_value());
}
