// A rigid rotation of 90 degrees in 100 increments must produce no stress.
// Reference: an objective update is exact for rigid motion: F = R, and the midpoint velocity
// gradient increment dL = dF F_mid^{-1} = 2 (R1 - R0)(R1 + R0)^{-1} is exactly skew (a Cayley
// transform), so the strain increment is zero; a pre-existing stress is rotated exactly by
// Hughes-Winget, sigma = R sigma0 R^T.
// A rotation in the meridian (r, z) plane is not a rigid motion of an axisymmetric body (it
// changes the ring radii, i.e. the hoop stretch r / R), so the test runs the same EFG body with
// plane-strain kinematics (Kinematics::PlaneStrain), on a regular and a 30 %-perturbed cloud.
// Tolerances: |sigma| <= 1e-10 E starting stress-free, |sigma - R sigma0 R^T| <= 1e-10 |sigma0|,
// |F - R| <= 1e-12 (round-off accumulated over 100 increments).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numbers>

#include "die_efgm/EfgSolidBody.hpp"
#include "die_efgm/HypoelasticJaumann.hpp"
#include "die_efgm/MooneyRivlin.hpp"

#include <Eigen/Geometry>

namespace flexdie {
namespace {

// A rotation in the (r, z) plane (components 0, 1), theta (component 2) untouched.
Eigen::Matrix3d planeRotation(double angle) {
  return Eigen::AngleAxisd(angle, Eigen::Vector3d::UnitZ()).toRotationMatrix();
}

struct RotationResult {
  double stress = 0;       // max |sigma - R sigma0 R^T| over the points
  double deformation = 0;  // max |F - R|
};

RotationResult rotate(std::unique_ptr<const DieMaterialLaw> material, double perturbation,
                      const Eigen::Matrix3d& sigma0) {
  MeshfreeParameters mp;
  CloudPerturbation cp;
  cp.fraction = perturbation;
  cp.seed = 5;
  EfgSolidBody body(RectangleDomain{0.0, 10.0, 0.0, 8.0}, 8, 7, mp, cp, std::move(material),
                    Kinematics::PlaneStrain);
  for (MaterialPoint& p : body.mutablePoints()) p.sigma = sigma0;
  const Eigen::Vector2d centre(5.0, 4.0);
  const int steps = 100;
  const double total = 0.5 * std::numbers::pi;
  for (int k = 0; k < steps; ++k) {
    const Eigen::Matrix2d dR = planeRotation(total * (k + 1) / steps).topLeftCorner<2, 2>() -
                               planeRotation(total * k / steps).topLeftCorner<2, 2>();
    Eigen::VectorXd du(body.dofCount());
    for (int node = 0; node < body.cloud().size(); ++node)
      du.segment<2>(2 * node) = dR * (body.cloud().position(node) - centre);
    body.commitIncrement(du, k + 1);
  }
  const Eigen::Matrix3d R = planeRotation(total);
  RotationResult result;
  for (const MaterialPoint& p : body.points()) {
    result.stress = std::max(result.stress, (p.sigma - R * sigma0 * R.transpose()).norm());
    result.deformation = std::max(result.deformation, (p.F - R).norm());
  }
  return result;
}

TEST(RigidRotation, NoStressFromRotation) {
  for (double perturbation : {0.0, 0.3}) {
    for (const bool hypoelastic : {true, false}) {
      std::unique_ptr<const DieMaterialLaw> law;
      if (hypoelastic)
        law = std::make_unique<HypoelasticJaumann>(HypoelasticMaterial{10.0, 0.49});
      else
        law = std::make_unique<MooneyRivlin>(MooneyRivlinMaterial{4.0, 1.0, 2000.0});
      const RotationResult r = rotate(std::move(law), perturbation, Eigen::Matrix3d::Zero());
      std::printf(
          "[ measured ] rotation 90 deg / 100 increments, %s, perturbation %.1f: "
          "max |sigma| %.2e MPa, max |F - R| %.2e\n",
          hypoelastic ? "hypoelastic" : "Mooney-Rivlin", perturbation, r.stress, r.deformation);
      EXPECT_LT(r.stress, 1e-10 * 10.0);
      EXPECT_LT(r.deformation, 1e-12);
    }
  }
}

TEST(RigidRotation, PrestressRotatesWithTheBody) {
  Eigen::Matrix3d sigma0;
  sigma0 << -2.0, 0.5, 0, 0.5, 1.0, 0, 0, 0, -0.3;
  const RotationResult r =
      rotate(std::make_unique<HypoelasticJaumann>(HypoelasticMaterial{10.0, 0.49}), 0.3, sigma0);
  std::printf("[ measured ] pre-stressed rotation: max |sigma - R sigma0 R^T| %.2e MPa\n",
              r.stress);
  EXPECT_LT(r.stress, 1e-10 * sigma0.norm());
}

}  // namespace
}  // namespace flexdie
