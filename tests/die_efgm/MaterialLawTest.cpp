// Material laws of the die against closed forms.
// - HypoelasticJaumann: D : eps = lambda tr(eps) I + 2 mu eps with lambda, mu from (E, nu)
//   (tolerance 1e-12 relative); a pure spin increment rotates the stress exactly (Hughes-Winget
//   with a Cayley spin is exact for rotations: 1e-12); the tangent is D - F(sigma) (1e-12).
// - MooneyRivlin: Cauchy principal stresses sigma_i = lambda_i / J dW/dlambda_i from the strain
//   energy W(lambda_1, lambda_2, lambda_3) = C10 (I1bar - 3) + C01 (I2bar - 3) + kappa/2 (J-1)^2
//   differentiated numerically (central differences, h = 1e-6: truncation ~1e-10, tolerance
//   1e-7 relative to kappa); stress-free at F = I and objective (1e-12); the tangent satisfies
//   sigma(F + eps d F) - sigma(F) = eps (C : d + d sigma + sigma d - tr(d) sigma) + O(eps^2)
//   (Truesdell rate, eps = 1e-6: tolerance 1e-5 relative).
#include <gtest/gtest.h>

#include <cmath>

#include "die_efgm/AxisymmetricVoigt.hpp"
#include "die_efgm/HypoelasticJaumann.hpp"
#include "die_efgm/MooneyRivlin.hpp"

#include <Eigen/Geometry>

namespace flexdie {
namespace {

// A rotation in the (r, z) plane (components 0, 1), theta (component 2) untouched.
Eigen::Matrix3d rotationRz(double angle) {
  return Eigen::AngleAxisd(angle, Eigen::Vector3d::UnitZ()).toRotationMatrix();
}

TEST(HypoelasticJaumann, ElasticResponseIsIsotropicHooke) {
  const HypoelasticJaumann law(HypoelasticMaterial{10.0, 0.49});
  const double E = 10.0, nu = 0.49;
  Eigen::Matrix3d eps = Eigen::Matrix3d::Zero();
  eps(1, 1) = -1e-3;  // uniaxial strain
  const Eigen::Matrix3d s = law.elasticResponse(eps);
  const double M = E * (1 - nu) / ((1 + nu) * (1 - 2 * nu));
  EXPECT_NEAR(s(1, 1), M * eps(1, 1), 1e-12 * M);
  EXPECT_NEAR(s(0, 0), E * nu / ((1 + nu) * (1 - 2 * nu)) * eps(1, 1), 1e-12 * M);
  // Uniaxial stress: eps = diag(-nu, 1, -nu) e gives sigma_zz = E e and zero laterally.
  eps = Eigen::Vector3d(-nu, 1.0, -nu).asDiagonal() * 1e-3;
  const Eigen::Matrix3d u = law.elasticResponse(eps);
  EXPECT_NEAR(u(1, 1), E * 1e-3, 1e-12 * E);
  EXPECT_NEAR(u(0, 0), 0.0, 1e-12 * E);
  EXPECT_NEAR(u(2, 2), 0.0, 1e-12 * E);
}

TEST(HypoelasticJaumann, SpinIncrementRotatesTheStressExactly) {
  const HypoelasticJaumann law(HypoelasticMaterial{10.0, 0.3});
  Eigen::Matrix3d sigma;
  sigma << 2.0, 0.7, 0, 0.7, -1.0, 0, 0, 0, 0.4;
  const double dtheta = 0.9;  // a large step on purpose
  // dL for a rigid rotation from the midpoint rule: dW = 2 tan(dtheta/2) [[0,-1],[1,0]].
  Eigen::Matrix3d dW = Eigen::Matrix3d::Zero();
  dW(0, 1) = -2.0 * std::tan(dtheta / 2);
  dW(1, 0) = -dW(0, 1);
  const Eigen::Matrix3d R = rotationRz(dtheta);
  const Eigen::Matrix3d rotated = law.update(sigma, Eigen::Matrix3d::Zero(), dW);
  EXPECT_LT((rotated - R * sigma * R.transpose()).norm(), 1e-12 * sigma.norm());
}

TEST(HypoelasticJaumann, TangentIsElasticityMinusStressCorrection) {
  const HypoelasticJaumann law(HypoelasticMaterial{10.0, 0.3});
  Eigen::Matrix3d sigma;
  sigma << 2.0, 0.7, 0, 0.7, -1.0, 0, 0, 0, 0.4;
  const Eigen::Matrix4d C = law.tangent(sigma);
  EXPECT_LT((C - C.transpose()).norm(), 1e-12);
  // Apply to a strain rate d: C : d = D : d - (sigma d + d sigma).
  Eigen::Matrix3d d;
  d << 0.1, 0.03, 0, 0.03, -0.2, 0, 0, 0, 0.05;
  Eigen::Vector4d dv = voigt::fromTensor(d);
  dv(3) *= 2.0;  // engineering shear
  const Eigen::Matrix3d expected = law.elasticResponse(d) - (sigma * d + d * sigma);
  EXPECT_LT((voigt::toTensor(C * dv) - expected).norm(), 1e-12 * expected.norm());
}

double mooneyRivlinEnergy(const MooneyRivlinMaterial& m, const Eigen::Vector3d& l) {
  const double J = l.prod();
  const Eigen::Vector3d l2 = l.cwiseProduct(l);
  const double I1 = std::pow(J, -2.0 / 3.0) * l2.sum();
  const double I2 = std::pow(J, -4.0 / 3.0) * (l2(0) * l2(1) + l2(1) * l2(2) + l2(2) * l2(0));
  const double U = m.volumetric == MooneyRivlinMaterial::Volumetric::SimoTaylor
                       ? 0.25 * m.bulk_modulus * (J * J - 1 - 2 * std::log(J))
                       : 0.5 * m.bulk_modulus * (J - 1) * (J - 1);
  return m.C10 * (I1 - 3) + m.C01 * (I2 - 3) + U;
}

class MooneyRivlinVolumetric : public ::testing::TestWithParam<MooneyRivlinMaterial::Volumetric> {};
INSTANTIATE_TEST_SUITE_P(BothForms, MooneyRivlinVolumetric,
                         ::testing::Values(MooneyRivlinMaterial::Volumetric::Quadratic,
                                           MooneyRivlinMaterial::Volumetric::SimoTaylor),
                         [](const auto& info) {
                           return info.param == MooneyRivlinMaterial::Volumetric::SimoTaylor
                                      ? "SimoTaylor"
                                      : "Quadratic";
                         });

// sigma_i = lambda_i / J dW/dlambda_i, dW by central differences of the energy written out
// (h = 1e-6: the difference error ~ h^2 W''' is far below the 1e-7 kappa tolerance).
TEST_P(MooneyRivlinVolumetric, PrincipalStressesFollowFromTheStrainEnergy) {
  MooneyRivlinMaterial m{4.0, 1.0, 2000.0};
  m.volumetric = GetParam();
  const MooneyRivlin law(m);
  for (const Eigen::Vector3d& l : {Eigen::Vector3d(1.2, 0.6, 1.3), Eigen::Vector3d(0.9, 0.6, 1.05),
                                   Eigen::Vector3d(1.0, 1.0, 1.0)}) {
    const Eigen::Matrix3d sigma = law.cauchyStress(l.asDiagonal());
    for (int i = 0; i < 3; ++i) {
      const double h = 1e-6;
      Eigen::Vector3d lp = l, lm = l;
      lp(i) += h;
      lm(i) -= h;
      const double dW = (mooneyRivlinEnergy(m, lp) - mooneyRivlinEnergy(m, lm)) / (2 * h);
      EXPECT_NEAR(sigma(i, i), l(i) / l.prod() * dW, 1e-7 * m.bulk_modulus) << i;
    }
  }
}

TEST(MooneyRivlin, StressFreeAtIdentityAndObjective) {
  const MooneyRivlin law(MooneyRivlinMaterial{4.0, 1.0, 2000.0});
  EXPECT_LT(law.cauchyStress(Eigen::Matrix3d::Identity()).norm(), 1e-12);
  Eigen::Matrix3d F;
  F << 0.8, 0.3, 0, -0.1, 1.1, 0, 0, 0, 1.05;
  const Eigen::Matrix3d R = rotationRz(1.1);
  const Eigen::Matrix3d s = law.cauchyStress(F), sr = law.cauchyStress(R * F);
  EXPECT_LT((sr - R * s * R.transpose()).norm(), 1e-12 * s.norm());
  EXPECT_NEAR(law.shearModulus(), 10.0, 1e-14);
}

// Hydrostatic compression F = J^(1/3) I, closed forms (the deviatoric part vanishes):
//   Quadratic:  Kirchhoff pressure -kappa J (J - 1), its slope d(tau)/dJ = kappa (2J - 1) is zero
//               at J = 1/2 (a crushed point loses its volumetric stiffness);
//   SimoTaylor: Cauchy sigma = kappa/2 (J - 1/J), d(tau)/dJ = kappa J > 0 for every J.
// Stresses to 1e-12 relative (closed forms, rounding only); slopes by central differences,
// h = 1e-6, to 1e-6 kappa (the difference error is ~ h^2, the rounding ~ 1e-16 kappa / h).
TEST(MooneyRivlin, HydrostaticCompressionClosedForms) {
  const double kappa = 166.6666667;
  MooneyRivlinMaterial quadratic{1.677852349, 0.0, kappa};
  MooneyRivlinMaterial simo = quadratic;
  simo.volumetric = MooneyRivlinMaterial::Volumetric::SimoTaylor;
  const MooneyRivlin q(quadratic), st(simo);
  for (const double J : {0.3, 0.5, 0.56, 0.8, 1.0, 1.2}) {
    const Eigen::Matrix3d F = std::cbrt(J) * Eigen::Matrix3d::Identity();
    EXPECT_NEAR(q.kirchhoffStress(F)(0, 0), kappa * J * (J - 1), 1e-12 * kappa) << J;
    EXPECT_NEAR(st.cauchyStress(F)(1, 1), 0.5 * kappa * (J - 1 / J), 1e-12 * kappa / J) << J;
  }
  const double h = 1e-6;
  auto slope = [h](const MooneyRivlin& law, double J) {
    return (law.volumetricKirchhoff(J + h) - law.volumetricKirchhoff(J - h)) / (2 * h);
  };
  EXPECT_NEAR(slope(q, 0.5), 0.0, 1e-6 * kappa);
  EXPECT_NEAR(slope(q, 0.56), 0.12 * kappa, 1e-6 * kappa);
  for (const double J : {0.2, 0.5, 0.56, 1.0}) EXPECT_NEAR(slope(st, J), kappa * J, 1e-6 * kappa);
  EXPECT_NEAR(slope(q, 1.0), kappa, 1e-6 * kappa);  // the same small-strain bulk modulus
}

TEST_P(MooneyRivlinVolumetric, TangentIsTheTruesdellRateModulus) {
  MooneyRivlinMaterial m{4.0, 1.0, 2000.0};
  m.volumetric = GetParam();
  const MooneyRivlin law(m);
  Eigen::Matrix3d F;
  F << 0.8, 0.3, 0, -0.1, 1.1, 0, 0, 0, 1.05;
  const Eigen::Matrix4d C = law.tangent(F);
  EXPECT_LT((C - C.transpose()).norm(), 1e-5 * C.norm());
  Eigen::Matrix3d d;
  d << 0.1, 0.03, 0, 0.03, -0.2, 0, 0, 0, 0.05;
  const double eps = 1e-6;
  const Eigen::Matrix3d s = law.cauchyStress(F);
  const Eigen::Matrix3d ds =
      (law.cauchyStress(F + eps * d * F) - law.cauchyStress(F - eps * d * F)) / (2 * eps);
  Eigen::Vector4d dv = voigt::fromTensor(d);
  dv(3) *= 2.0;
  const Eigen::Matrix3d predicted = voigt::toTensor(C * dv) + d * s + s * d - d.trace() * s;
  EXPECT_LT((predicted - ds).norm(), 1e-5 * ds.norm());
}

}  // namespace
}  // namespace flexdie
