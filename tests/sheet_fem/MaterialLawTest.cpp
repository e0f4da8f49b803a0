// The material laws on their own (sheet_fem/SwiftHardening, sheet_fem/J2PlaneStressPlasticity;
// the hardening laws through their interface in HardeningLawTest.cpp): pure functions against
// closed forms.
#include <gtest/gtest.h>

#include <cmath>

#include "base/Error.hpp"
#include "sheet_fem/J2PlaneStressPlasticity.hpp"
#include "sheet_fem/SwiftHardening.hpp"

namespace flexdie {
namespace {

ElastoplasticMaterial al1060() {
  ElastoplasticMaterial m;
  m.E = 69800;
  m.nu = 0.3;
  m.hardening = SwiftHardeningParameters{163.0, 0.27, 0.0055};
  return m;
}

// Reference: eq. (9) evaluated by hand; sigma_s = 163 * 0.0055^0.27 = 40.0 (docs/architecture.md,
// scene A). Tolerances: 1e-12 relative (closed form), 0.05 MPa on the rounded table value.
TEST(SwiftHardening, ClosedFormSlopeAndInverse) {
  const SwiftHardening s(std::get<SwiftHardeningParameters>(al1060().hardening));
  EXPECT_NEAR(s.initialYieldStress(), 40.0, 0.05);
  for (double e : {0.0, 0.01, 0.1, 0.6}) {
    const double sy = 163.0 * std::pow(0.0055 + e, 0.27);
    EXPECT_NEAR(s.yieldStress(e), sy, 1e-12 * sy);
    EXPECT_NEAR(s.slope(e), 0.27 * sy / (0.0055 + e), 1e-12 * sy / (0.0055 + e));
    EXPECT_NEAR(s.plasticStrainAt(sy), e, 1e-12);
  }
  EXPECT_THROW(SwiftHardening(SwiftHardeningParameters{163, 0.27, 0.0}), UserError);
}

// eq. (10) tangent: consistency (a^T D_ep d eps = H' d epsp along the surface) and the limit
// H' -> inf (elastic), reference: the algebra of eq. (10); tolerance 1e-10 relative.
TEST(J2PlaneStressPlasticity, TangentIsConsistentWithTheYieldSurface) {
  const J2PlaneStressPlasticity law(al1060());
  MaterialPointState s;
  s.epsp = 0.05;
  const double sy = law.hardening().yieldStress(s.epsp);
  s.stress = Eigen::Vector3d(1.0, 0.4, 0.05);
  s.stress *= sy / J2PlaneStressPlasticity::equivalentStress(s.stress);
  s.plastic = true;
  const Eigen::Matrix3d D = law.tangent(s);
  const Eigen::Vector3d a = J2PlaneStressPlasticity::flowDirection(s.stress);
  const Eigen::Vector3d de(1e-3, -2e-4, 3e-4);
  const double dlambda = a.dot(law.elasticMatrix() * de) /
                         (a.dot(law.elasticMatrix() * a) + law.hardening().slope(s.epsp));
  // d sigma_bar = a . d sigma must equal H' d epsp.
  EXPECT_NEAR(a.dot(D * de), law.hardening().slope(s.epsp) * dlambda, 1e-10 * sy);
  EXPECT_LT((D - D.transpose()).norm(), 1e-10 * D.norm());
  s.plastic = false;
  EXPECT_LT((law.tangent(s) - law.elasticMatrix()).norm(), 1e-12 * D.norm());
}

// r1: the exact root of the quadratic sigma_bar(sigma + r d sigma) = sigma_y; reference: the
// point on the ray, tolerance 1e-12 relative.
TEST(J2PlaneStressPlasticity, YieldFractionLandsOnTheSurface) {
  const J2PlaneStressPlasticity law(al1060());
  MaterialPointState s;
  s.stress = Eigen::Vector3d(10, -5, 1);
  const Eigen::Vector3d ds(30, 12, -2);
  const double r = law.yieldFraction(s, ds);
  EXPECT_GT(r, 0);
  EXPECT_NEAR(J2PlaneStressPlasticity::equivalentStress(s.stress + r * ds), 40.0 * (1 + 0 * r),
              0.05);
  EXPECT_NEAR(J2PlaneStressPlasticity::equivalentStress(s.stress + r * ds),
              law.hardening().initialYieldStress(), 1e-12 * 40);
}

// A material point driven along a strain path: strain increments de (with the free lateral
// strain chosen from the tangent so that the lateral stress stays 0 for uniaxial stress), the
// elastic-plastic transition caught by r1 (the step is cut at the yield fraction, as the
// R-minimum scheme does), the rate update of eq. (10) and the drift correction.
struct PathPoint {
  double strain, stress;
};

std::vector<PathPoint> drivePath(const J2PlaneStressPlasticity& law, bool equibiaxial,
                                 double strain_step, double final_strain, double* yield_strain) {
  MaterialPointState s;
  double eps = 0;
  std::vector<PathPoint> path;
  *yield_strain = -1;
  while (eps < final_strain - 1e-15) {
    double step = std::min(strain_step, final_strain - eps);
    auto increment = [&](double ds) {
      const Eigen::Matrix3d D = law.tangent(s);
      Eigen::Vector3d de(ds, equibiaxial ? ds : -D(1, 0) / D(1, 1) * ds, 0);
      return de;
    };
    if (!s.plastic) {  // r1: cut the step where the point just reaches yield
      const double r = law.yieldFraction(s, law.elasticMatrix() * increment(step));
      if (r < 1) {
        step *= r;
        *yield_strain = eps + step;
      }
    }
    const MaterialPointUpdate u = law.update(s, increment(step));
    s = u.state;
    if (*yield_strain >= 0 && !s.plastic && std::abs(eps + step - *yield_strain) < 1e-15)
      s.plastic = law.onYieldSurface(s);
    eps += step;
    path.push_back({eps, s.stress(0)});
  }
  return path;
}

// Closed forms. Uniaxial: sigma = E eps below yield, else sigma = K (eps0 + eps - sigma/E)^n.
// Equibiaxial: sigma = E eps/(1 - nu) below yield, else eps = sigma (1 - nu)/E + epsp/2 with
// sigma = K (eps0 + epsp)^n (the flow direction a = (1/2, 1/2, 0)). Solved by bisection.
double closedForm(const ElastoplasticMaterial& m, bool equibiaxial, double eps) {
  const double c = equibiaxial ? m.E / (1 - m.nu) : m.E;
  const SwiftHardeningParameters& swift = std::get<SwiftHardeningParameters>(m.hardening);
  const double sy0 = swift.K * std::pow(swift.eps0, swift.n);
  if (c * eps <= sy0) return c * eps;
  double lo = sy0, hi = c * eps;
  for (int i = 0; i < 200; ++i) {
    const double sigma = 0.5 * (lo + hi);
    const double epsp = (eps - sigma / c) * (equibiaxial ? 2.0 : 1.0);
    const double sy = swift.K * std::pow(swift.eps0 + epsp, swift.n);
    (sy > sigma ? lo : hi) = sigma;
  }
  return 0.5 * (lo + hi);
}

// Reference: the closed forms above; tolerance 0.5 % of the stress (issue 3), and the yield
// strain caught by r1 to 1e-12 relative.
TEST(J2PlaneStressPlasticity, UniaxialAndEquibiaxialPathsReproduceSwift) {
  const ElastoplasticMaterial m = al1060();
  const J2PlaneStressPlasticity law(m);
  for (bool equibiaxial : {false, true}) {
    double yield_strain = -1;
    const auto path = drivePath(law, equibiaxial, 0.002, 0.5, &yield_strain);
    const double c = equibiaxial ? m.E / (1 - m.nu) : m.E;
    EXPECT_NEAR(yield_strain, law.hardening().initialYieldStress() / c, 1e-12 * yield_strain);
    double worst = 0;
    for (const PathPoint& p : path)
      worst = std::max(worst, std::abs(p.stress / closedForm(m, equibiaxial, p.strain) - 1));
    std::printf("%s path: %zu steps, max relative stress error %.3e\n",
                equibiaxial ? "equibiaxial" : "uniaxial", path.size(), worst);
    EXPECT_LT(worst, 0.005);
  }
}

// Drift correction: a state pushed off the surface comes back to |f|/sigma_y <= 1e-12 with
// epsp growing (consistent correction); reference: the yield condition.
TEST(J2PlaneStressPlasticity, DriftCorrectionReturnsToTheSurface) {
  const J2PlaneStressPlasticity law(al1060());
  MaterialPointState s;
  s.epsp = 0.02;
  s.stress = Eigen::Vector3d(90, 30, 4);
  s.plastic = true;
  const MaterialPointState c = law.correctDrift(s);
  EXPECT_LT(std::abs(law.yieldFunction(c)) / law.hardening().yieldStress(c.epsp), 1e-12);
  EXPECT_GT(c.epsp, s.epsp);
}

// Thickness strain of an equibiaxial plastic increment: d eps_nn = -(d eps_s + d eps_t) +
// (1 - 2 nu)/E (d sigma_s + d sigma_t); reference: incompressibility, tolerance 1e-15.
TEST(J2PlaneStressPlasticity, ThicknessStrainIsPlasticallyIncompressible) {
  const J2PlaneStressPlasticity law(al1060());
  const Eigen::Vector3d de(1e-3, 1e-3, 0);
  EXPECT_NEAR(law.thicknessStrainIncrement(de, Eigen::Vector3d::Zero()), -2e-3, 1e-15);
  const Eigen::Vector3d ds = law.elasticMatrix() * de;  // elastic: -2 nu/(1 - nu) d eps
  EXPECT_NEAR(law.thicknessStrainIncrement(de, ds), -2 * 0.3 / 0.7 * 1e-3, 1e-15);
}

// Elastic unloading from the yield surface: a plastic point under an unloading increment goes
// back elastically (stress change C d eps exactly, epsp unchanged, f < 0), also when it sits a
// round-off above the surface; reference: Hooke's law, tolerance 1e-12 relative.
TEST(J2PlaneStressPlasticity, UnloadingFromTheSurfaceIsElastic) {
  const J2PlaneStressPlasticity law(al1060());
  for (double offset : {0.0, 1e-13, -1e-13}) {
    MaterialPointState s;
    s.epsp = 0.1;
    s.stress = Eigen::Vector3d(1.0, 0.8, 0.0);
    s.stress *= law.hardening().yieldStress(s.epsp) * (1 + offset) /
                J2PlaneStressPlasticity::equivalentStress(s.stress);
    for (bool plastic : {true, false}) {
      s.plastic = plastic;
      const Eigen::Vector3d de(-1e-4, -0.5e-4, 0);
      const MaterialPointUpdate u = law.update(s, de);
      EXPECT_FALSE(u.state.plastic);
      EXPECT_EQ(u.state.epsp, s.epsp);
      EXPECT_LT((u.state.stress - s.stress - law.elasticMatrix() * de).norm(),
                1e-12 * s.stress.norm());
      EXPECT_LT(law.yieldFunction(u.state), 0);
    }
  }
}

}  // namespace
}  // namespace flexdie
