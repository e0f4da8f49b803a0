// The hardening laws through their interface (sheet_fem/HardeningLaw, makeHardeningLaw): flow
// stress and slope against hand values of the closed forms, and the slope against a central
// difference of the flow stress.
#include <gtest/gtest.h>

#include <cmath>

#include "base/Error.hpp"
#include "sheet_fem/HardeningLaw.hpp"

namespace flexdie {
namespace {

// Central difference (sigma(e + h) - sigma(e - h)) / 2h: truncation error h^2 sigma''' / 6 and
// round-off about 1e-16 sigma / h. With h = 1e-6 at e >= 0.01 the truncation is below 1e-9 of
// the slope (Swift's worst: (1 - n)(2 - n) h^2 / (6 (eps0 + e)^2) = 9e-10) and the round-off
// below 1e-11, so 1e-8 relative is the test's tolerance.
void expectSlopeIsTheDerivative(const HardeningLaw& law) {
  const double h = 1e-6;
  for (double e : {0.01, 0.05, 0.2, 0.6}) {
    const double difference = (law.yieldStress(e + h) - law.yieldStress(e - h)) / (2 * h);
    EXPECT_NEAR(law.slope(e), difference, 1e-8 * law.slope(e)) << "epsp = " << e;
  }
}

// Swift, sigma = K (eps0 + e)^n, K = 163, n = 0.27, eps0 = 0.0055 (scene A's Al1060). Hand
// values: sigma(0) = 163 * 0.0055^0.27 = 40.0024 MPa; sigma(0.1) = 163 * 0.1055^0.27 = 88.8108;
// H'(0.1) = 0.27 sigma(0.1) / 0.1055 = 227.2883 MPa. Tolerance 5e-5 MPa: the hand values'
// rounding.
TEST(HardeningLaw, SwiftAgainstHandValues) {
  const auto law = makeHardeningLaw(SwiftHardeningParameters{163.0, 0.27, 0.0055});
  EXPECT_NEAR(law->initialYieldStress(), 40.0024, 5e-5);
  EXPECT_NEAR(law->yieldStress(0.1), 88.8108, 5e-5);
  EXPECT_NEAR(law->slope(0.1), 227.2883, 5e-4);
  expectSlopeIsTheDerivative(*law);
}

// Voce, sigma = sigma0 + Q (1 - exp(-b e)), sigma0 = 40, Q = 60, b = 12. Hand values:
// sigma(0) = 40; sigma(0.1) = 40 + 60 (1 - e^-1.2) = 81.9283 MPa; H'(0) = Q b = 720;
// H'(0.1) = 720 e^-1.2 = 216.8598 MPa; sigma -> 100 for large strain. Tolerance 5e-5 MPa (5e-4
// for the slope): the hand values' rounding.
TEST(HardeningLaw, VoceAgainstHandValues) {
  const auto law = makeHardeningLaw(VoceHardeningParameters{40.0, 60.0, 12.0});
  EXPECT_EQ(law->initialYieldStress(), 40.0);
  EXPECT_NEAR(law->yieldStress(0.1), 81.9283, 5e-5);
  EXPECT_EQ(law->slope(0.0), 720.0);
  EXPECT_NEAR(law->slope(0.1), 216.8598, 5e-4);
  EXPECT_NEAR(law->yieldStress(10.0), 100.0, 1e-12 * 100);  // e^-120: saturated
  expectSlopeIsTheDerivative(*law);
}

TEST(HardeningLaw, ParametersOutsideTheirRangeAreUserErrors) {
  EXPECT_THROW(makeHardeningLaw(SwiftHardeningParameters{163, 0.27, 0.0}), UserError);
  EXPECT_THROW(makeHardeningLaw(VoceHardeningParameters{0.0, 60, 12}), UserError);
  EXPECT_THROW(makeHardeningLaw(VoceHardeningParameters{40, -1, 12}), UserError);
  EXPECT_THROW(makeHardeningLaw(VoceHardeningParameters{40, 60, 0.0}), UserError);
}

}  // namespace
}  // namespace flexdie
