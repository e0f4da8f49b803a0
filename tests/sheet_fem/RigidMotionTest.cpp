// Incremental objectivity of the updated Lagrangian scheme (SheetBody driven directly by exact
// rigid-motion increments). A rotation in the meridional plane is no rigid motion of an
// axisymmetric body (it changes the radii, hence the hoop strain), so the rotation test uses the
// same element in its plane-strain limit (SheetParameters::axisymmetric = false, r -> inf); the
// axisymmetric body is checked with its only rigid motion, a translation along z.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "SheetTestDriver.hpp"
#include "sheet_fem/SheetBody.hpp"

namespace flexdie {
namespace {

SheetParameters freeSheet(bool axisymmetric) {
  SheetParameters s = test::al1060Scene(FollowerPressureControl::None, 10).sheet;
  s.clamped_edge = false;
  s.symmetry_axis = false;
  s.axisymmetric = axisymmetric;
  if (!axisymmetric) {  // a strip away from the axis
    s.blank_radius = 20;
    s.mid_surface_z = 5;
  }
  return s;
}

// dq taking every node from the rotation angle theta0 to theta1 about c (exact, not linearised).
Eigen::VectorXd rotationIncrement(const SheetBody& body, const std::vector<Eigen::Vector2d>& x0,
                                  const Eigen::Vector2d& c, double theta0, double theta1) {
  Eigen::VectorXd dq(body.dofCount());
  const Eigen::Rotation2Dd R0(theta0), R1(theta1);
  for (int i = 0; i < body.nodeCount(); ++i) {
    dq.segment<2>(3 * i) = (R1 * (x0[i] - c)) - (R0 * (x0[i] - c));
    dq(3 * i + 2) = theta1 - theta0;
  }
  return dq;
}

double maxStress(const SheetBody& body) {
  double m = 0;
  for (const SheetElement& el : body.elements())
    for (const MaterialPointState& s : el.points) m = std::max(m, s.stress.cwiseAbs().maxCoeff());
  return m;
}

// Reference: zero stress and t = t0 under rigid rotation; tolerance 1e-8 sigma_y (issue 3) and
// 1e-12 relative on the thickness.
TEST(RigidMotion, FreeSheetRotatedByNinetyDegreesStaysStressFree) {
  SheetBody body(freeSheet(false));
  std::vector<Eigen::Vector2d> x0;
  for (const SheetNode& n : body.nodes()) x0.push_back(n.x);
  const Eigen::Vector2d c(3.0, -2.0);
  const int steps = 100;
  for (int k = 0; k < steps; ++k)
    body.advance(rotationIncrement(body, x0, c, 0.5 * std::numbers::pi * k / steps,
                                   0.5 * std::numbers::pi * (k + 1) / steps),
                 k + 1);
  const double sigma_y = body.material().hardening().initialYieldStress();
  std::printf("after 90 degrees: max |stress| = %.3e sigma_y\n", maxStress(body) / sigma_y);
  EXPECT_LE(maxStress(body), 1e-8 * sigma_y);
  for (const SheetElement& el : body.elements())
    EXPECT_NEAR(el.thickness, el.thickness0, 1e-12 * el.thickness0);
  // The directors turned with the body.
  for (const SheetNode& n : body.nodes()) EXPECT_NEAR(n.alpha, std::numbers::pi, 1e-12);
}

// A pre-stressed strip rotated rigidly keeps its corotational stress components (Jaumann /
// corotational rate: no spurious stress rotation); reference: the stress before the rotation,
// tolerance 1e-8 sigma_y.
TEST(RigidMotion, PrestressIsCarriedUnchangedThroughARotation) {
  SheetBody body(freeSheet(false));
  Eigen::VectorXd stretch = Eigen::VectorXd::Zero(body.dofCount());
  for (int i = 0; i < body.nodeCount(); ++i) stretch(3 * i) = 2e-4 * body.nodes()[i].x(0);
  body.advance(stretch, 1);  // eps_s = ln(1 + 2e-4): elastic, about 14 MPa
  const Eigen::Vector3d before = body.elements()[4].points[2].stress;
  ASSERT_GT(before(0), 10.0);
  std::vector<Eigen::Vector2d> x0;
  for (const SheetNode& n : body.nodes()) x0.push_back(n.x);
  for (int k = 0; k < 100; ++k)
    body.advance(rotationIncrement(body, x0, {0, 0}, 0.5 * std::numbers::pi * k / 100,
                                   0.5 * std::numbers::pi * (k + 1) / 100),
                 k + 2);
  const double sigma_y = body.material().hardening().initialYieldStress();
  EXPECT_LE((body.elements()[4].points[2].stress - before).norm(), 1e-8 * sigma_y);
}

// The axisymmetric body's rigid motion: translation along z; reference zero stress, 1e-8 sigma_y.
TEST(RigidMotion, AxisymmetricSheetTranslatedAlongZStaysStressFree) {
  SheetBody body(freeSheet(true));
  Eigen::VectorXd dq = Eigen::VectorXd::Zero(body.dofCount());
  for (int i = 0; i < body.nodeCount(); ++i) dq(3 * i + 1) = 0.37;
  for (int k = 0; k < 100; ++k) body.advance(dq, k + 1);
  EXPECT_LE(maxStress(body), 1e-8 * body.material().hardening().initialYieldStress());
}

}  // namespace
}  // namespace flexdie
