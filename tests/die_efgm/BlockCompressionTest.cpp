// A cylindrical block (R = 10, H = 10, 6 x 6 nodes) compressed by the piston to 40 % nominal
// strain against a fixed frictionless top plate, driven through the participant interface
// (condense -> plate "coupler" -> recover -> commit with r_min = min(1, r2)), either free
// laterally (uniaxial stress) or confined by the container wall (uniaxial strain).
// References (closed forms, homogeneous deformation, axial stretch l = 0.6):
//  - hypoelastic-Jaumann, no spin, so sigma_dot = D : d exactly and d = d(ln stretch):
//      uniaxial:  sigma_zz = E ln l, lateral stretch l^-nu, force = -sigma_zz pi R^2 l^(-2 nu);
//      confined:  sigma_zz = (lambda + 2 mu) ln l, force = -sigma_zz pi R^2;
//  - Mooney-Rivlin: principal Cauchy stresses sigma_i = l_i / J dW/dl_i from the strain energy
//      (derivative by central differences, h = 1e-7); uniaxial: the lateral stretch solves
//      sigma_rr = 0 (bisection to 1e-14), force = -sigma_zz pi R^2 l_r^2; confined: l_r = 1.
// Tolerance (from the issue): the piston force within 1 % of the closed form at 40 %.
#include <gtest/gtest.h>
#include "base/ResidualForceCorrection.hpp"

#include <cmath>
#include <cstdio>
#include <numbers>
#include <vector>

#include "die_efgm/DieModel.hpp"
#include "tests/die_efgm/DieTestScenes.hpp"

namespace flexdie {
namespace {

constexpr double kRadius = 10.0, kHeight = 10.0, kStretch = 0.6;

test::DieScene blockScene(bool confined, bool mooney_rivlin,
                          DieIntegration integration = DieIntegration::BackgroundCells) {
  test::DieScene scene;
  scene.name = "block";
  DieParameters die;
  die.radius = kRadius;
  die.height = kHeight;
  die.nodes_radial = 6;
  die.nodes_axial = 6;
  if (mooney_rivlin)
    die.material = MooneyRivlinMaterial{4.0, 1.0, 2000.0};
  else
    die.material = HypoelasticMaterial{10.0, 0.49};
  die.container_wall = confined;
  die.meshfree.integration = integration;
  scene.die = die;
  return scene;
}

using test::plateAnswer;

// Compress to the given nominal strains in turn, landing exactly on each; returns the piston
// forces there.
std::vector<double> compress(DieModel& die, const std::vector<double>& strains, int* increments) {
  std::vector<double> forces;
  long k = 0;
  double last_r_min = 1;
  for (double strain : strains) {
    const double target = strain * kHeight;
    while (die.stroke() < target - 1e-12 && k < 5000) {
      IncrementLoad load;
      load.increment = ++k;
      load.stroke_increment = std::min(0.05, target - die.stroke());
      load.residual_step_fraction = residualStepFraction(last_r_min);
      const CondensedSystem system = die.condense(load);
      const Recovery recovery = die.recover(plateAnswer(system, 1e6));
      double r = 1.0;
      for (const StepLimit& limit : recovery.limits) r = std::min(r, limit.value);
      die.commit(r);
      last_r_min = r;
    }
    forces.push_back(die.pistonForce());
  }
  *increments = int(k);
  return forces;
}

double mrEnergy(const Eigen::Vector3d& l) {
  const double C10 = 4.0, C01 = 1.0, kappa = 2000.0;
  const double J = l.prod();
  const Eigen::Vector3d l2 = l.cwiseProduct(l);
  const double I1 = std::pow(J, -2.0 / 3.0) * l2.sum();
  const double I2 = std::pow(J, -4.0 / 3.0) * (l2(0) * l2(1) + l2(1) * l2(2) + l2(2) * l2(0));
  return C10 * (I1 - 3) + C01 * (I2 - 3) + 0.5 * kappa * (J - 1) * (J - 1);
}

double mrPrincipalStress(const Eigen::Vector3d& l, int i) {
  const double h = 1e-7;
  Eigen::Vector3d lp = l, lm = l;
  lp(i) += h;
  lm(i) -= h;
  return l(i) / l.prod() * (mrEnergy(lp) - mrEnergy(lm)) / (2 * h);
}

double mrUniaxialForce(double stretch, double* lateral = nullptr) {
  double lo = 1.0, hi = 2.0;  // lateral stretch (r = theta), sigma_rr(lo) < 0 < sigma_rr(hi)
  for (int it = 0; it < 200 && hi - lo > 1e-14; ++it) {
    const double mid = 0.5 * (lo + hi);
    (mrPrincipalStress({mid, stretch, mid}, 0) < 0 ? lo : hi) = mid;
  }
  const double lr = 0.5 * (lo + hi);
  if (lateral) *lateral = lr;
  return -mrPrincipalStress({lr, stretch, lr}, 1) * std::numbers::pi * kRadius * kRadius * lr * lr;
}

double hypoelasticForce(bool confined, double E, double nu, double stretch) {
  const double area = std::numbers::pi * kRadius * kRadius;
  if (confined) return -E * (1 - nu) / ((1 + nu) * (1 - 2 * nu)) * std::log(stretch) * area;
  return -E * std::log(stretch) * area * std::pow(stretch, -2 * nu);
}

double closedForm(bool confined, bool mooney_rivlin, double stretch = kStretch) {
  const double area = std::numbers::pi * kRadius * kRadius;
  if (mooney_rivlin)
    return confined ? -mrPrincipalStress({1.0, stretch, 1.0}, 1) * area : mrUniaxialForce(stretch);
  return hypoelasticForce(confined, 10.0, 0.49, stretch);
}

void checkBlock(bool confined, bool mooney_rivlin,
                DieIntegration integration = DieIntegration::BackgroundCells) {
  DieModel die = test::dieModel(blockScene(confined, mooney_rivlin, integration));
  int increments = 0;
  const double force = compress(die, {1.0 - kStretch}, &increments).back();
  const double reference = closedForm(confined, mooney_rivlin);
  const Summary s = die.summary();
  std::printf(
      "[ measured ] block %s %s%s: piston force %.6g N, closed form %.6g N, error %.2e, "
      "%d increments, residual_norm %.1e\n",
      mooney_rivlin ? "Mooney-Rivlin" : "hypoelastic", confined ? "confined" : "uniaxial",
      integration == DieIntegration::StabilizedNodal ? " (nodal integration)" : "", force,
      reference, force / reference - 1.0, increments, s.at("residual_norm"));
  EXPECT_NEAR(die.stroke(), (1 - kStretch) * kHeight, 1e-12);
  EXPECT_LT(std::abs(force / reference - 1.0), 0.01);
}

TEST(BlockCompression, HypoelasticUniaxial) {
  checkBlock(false, false);
}
TEST(BlockCompression, HypoelasticConfined) {
  checkBlock(true, false);
}
TEST(BlockCompression, MooneyRivlinUniaxial) {
  checkBlock(false, true);
}
TEST(BlockCompression, MooneyRivlinConfined) {
  checkBlock(true, true);
}
// The same closed forms with stabilized conforming nodal integration (one volume per node).
TEST(BlockCompression, MooneyRivlinUniaxialNodalIntegration) {
  checkBlock(false, true, DieIntegration::StabilizedNodal);
}
TEST(BlockCompression, MooneyRivlinConfinedNodalIntegration) {
  checkBlock(true, true, DieIntegration::StabilizedNodal);
}
TEST(BlockCompression, HypoelasticUniaxialNodalIntegration) {
  checkBlock(false, false, DieIntegration::StabilizedNodal);
}

// Scene B (docs/architecture.md): how far a hypoelastic die's uniaxial-compression curve lies from
// the Mooney-Rivlin polyurethane up to 40 % nominal strain. The hypoelastic model gets the same
// small-strain moduli (E = 9 kappa G / (3 kappa + G) = 29.95 MPa, nu = (3 kappa - 2 G) / (2 (3
// kappa + G)) = 0.4975). Nominal stress = piston force / initial area. The EFG die is run for both
// laws and must match its own closed form within 1 % at every tabulated strain; the table goes to
// docs/validation-die.md.
TEST(BlockCompression, HypoelasticVersusMooneyRivlinCurve) {
  const double G = 10.0, kappa = 2000.0;
  const double E = 9 * kappa * G / (3 * kappa + G),
               nu = (3 * kappa - 2 * G) / (2 * (3 * kappa + G));
  const std::vector<double> strains = {0.05, 0.1, 0.2, 0.3, 0.4};
  test::DieScene hypo_scene = blockScene(false, false);
  hypo_scene.die.material = HypoelasticMaterial{E, nu};
  DieModel hypo = test::dieModel(hypo_scene);
  DieModel mr = test::dieModel(blockScene(false, true));
  int increments = 0;
  const std::vector<double> hypo_forces = compress(hypo, strains, &increments);
  const std::vector<double> mr_forces = compress(mr, strains, &increments);
  const double area = std::numbers::pi * kRadius * kRadius;
  std::printf(
      "[ measured ] | nominal strain | MR closed form [MPa] | MR EFG [MPa] | hypoelastic "
      "closed form [MPa] | hypoelastic EFG [MPa] | hypo / MR - 1 |\n");
  for (size_t i = 0; i < strains.size(); ++i) {
    const double stretch = 1.0 - strains[i];
    const double mr_exact = mrUniaxialForce(stretch),
                 hypo_exact = hypoelasticForce(false, E, nu, stretch);
    std::printf("[ measured ] | %.2f | %.4f | %.4f | %.4f | %.4f | %+.1f %% |\n", strains[i],
                mr_exact / area, mr_forces[i] / area, hypo_exact / area, hypo_forces[i] / area,
                100.0 * (hypo_exact / mr_exact - 1.0));
    EXPECT_LT(std::abs(mr_forces[i] / mr_exact - 1.0), 0.01);
    EXPECT_LT(std::abs(hypo_forces[i] / hypo_exact - 1.0), 0.01);
  }
}

}  // namespace
}  // namespace flexdie
