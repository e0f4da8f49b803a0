// The sub-cell stabilization of nodal integration (die_efgm/NodalStabilization.hpp). References:
//  - the pressure-adaptive factor alpha(p) = alpha0 + alpha1 clamp((|p| / G - p_on) / s, 0, 1),
//    without and with an onset p_on, the modulus
//    c = alpha(p) (G + |p|) and the critical pressure alpha G / (beta - alpha) against their
//    closed forms; 1e-14 relative (rounding);
//  - a linear field gets zero stabilization force (G_s - G_L vanishes for it), axisymmetric,
//    on a 30 %-perturbed cloud, with the adaptive factor on; 1e-10 of the force of a
//    non-linear field of the same size (the MLS reproduction is exact to about 1e-13);
//  - the energy of u_r = r^2 (plane strain, quadratic MLS basis, which reproduces it): at an
//    interior node of a regular cloud of spacing h the sub-cell gradients are the triangles'
//    mean gradients (2 rbar_s, 0), the node's (2 r_L, 0), and the eight triangles of area h^2/8
//    have |rbar_s - r_L| = h/3 and h/6 once per quadrant, so du^T K_s du = 5 h^4 / 18 with c = 1;
//    1e-9 relative (the quadratic MLS reproduction at dilation 2.5);
//  - the tangent is the derivative of the stabilization force: c(p_n) K_s against central
//    differences of the force over every nodal parameter, at points whose pressures lie below
//    and above s G; the force is linear in du, so 1e-10 of the largest tangent entry (rounding).
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "die_efgm/NodalStabilization.hpp"
#include "die_efgm/StabilizedNodalQuadrature.hpp"

namespace flexdie {
namespace {

MeshfreeParameters adaptive(double alpha0, double gain, double scale, double onset = 0.0) {
  MeshfreeParameters mp;
  mp.integration = DieIntegration::StabilizedNodal;
  mp.nodal_stabilization = alpha0;
  mp.nodal_stabilization_pressure_gain = gain;
  mp.nodal_stabilization_pressure_scale = scale;
  mp.nodal_stabilization_pressure_onset = onset;
  return mp;
}

// The material points of a quadrature (reference state) under the mean stress -pressure(X).
template <class Pressure>
std::vector<MaterialPoint> pointsOf(const StabilizedNodalQuadrature& quadrature,
                                    Pressure pressure) {
  std::vector<MaterialPoint> points;
  for (const NodalIntegrationPoint& q : quadrature.points()) {
    MaterialPoint& p = points.emplace_back();
    p.X = q.X;
    p.shape = q.shape;
    p.sigma = -pressure(q.X) * Eigen::Matrix3d::Identity();
  }
  return points;
}

struct Cloud {
  NodeCloud cloud;
  MlsShapeFunctions shapes;
  StabilizedNodalQuadrature quadrature;
  Cloud(const MeshfreeParameters& mp, double perturbation, bool axisymmetric)
      : cloud(RectangleDomain{0.0, 5.0, 0.0, 4.0}, 11, 9, mp.dilation,
              CloudPerturbation{perturbation, 7}),
        shapes(cloud, mp),
        quadrature(cloud, shapes, mp.gauss_order, axisymmetric) {}
};

constexpr double kShear = 2.0;

TEST(NodalStabilization, FactorModulusAndCriticalPressureHaveTheirClosedForms) {
  const MeshfreeParameters mp = adaptive(1.5, 0.5, 10.0);
  const NodalStabilization s(2, mp, kShear);
  EXPECT_DOUBLE_EQ(s.factor(0.0), 1.5);
  EXPECT_DOUBLE_EQ(s.factor(5.0 * kShear), 1.75);
  EXPECT_DOUBLE_EQ(s.factor(10.0 * kShear), 2.0);
  EXPECT_DOUBLE_EQ(s.factor(30.0 * kShear), 2.0);
  MaterialPoint p;
  p.sigma = Eigen::Vector3d(-9.0, -12.0, -9.0).asDiagonal();  // |p| = 10 = 5 G
  EXPECT_DOUBLE_EQ(s.modulus(p), 1.75 * (kShear + 10.0));
  // With an onset: alpha0 up to |p| = 2 G, alpha0 + alpha1 from 3 G.
  const NodalStabilization onset(2, adaptive(1.5, 0.5, 1.0, 2.0), kShear);
  EXPECT_DOUBLE_EQ(onset.factor(1.9 * kShear), 1.5);
  EXPECT_DOUBLE_EQ(onset.factor(2.5 * kShear), 1.75);
  EXPECT_DOUBLE_EQ(onset.factor(3.5 * kShear), 2.0);
  // Without the gain the factor is alpha0 at every pressure.
  const NodalStabilization fixed(2, adaptive(1.5, 0.0, 10.0), kShear);
  EXPECT_EQ(fixed.modulus(p), 1.5 * (kShear + 10.0));
  // k = alpha G + (alpha - beta) |p| vanishes at |p_cr| = alpha G / (beta - alpha).
  const double pcr = NodalStabilization::criticalPressure(1.5, 1.6, kShear);
  EXPECT_NEAR(pcr, 30.0, 30.0 * 1e-14);
  EXPECT_NEAR(1.5 * (kShear + pcr) - 1.6 * pcr, 0.0, 1e-12);
  EXPECT_EQ(NodalStabilization::criticalPressure(2.0, 1.6, kShear),
            std::numeric_limits<double>::infinity());
}

TEST(NodalStabilization, LinearFieldGetsZeroForce) {
  const MeshfreeParameters mp = adaptive(1.5, 0.5, 2.0);
  const Cloud c(mp, 0.3, true);
  const std::vector<MaterialPoint> points =
      pointsOf(c.quadrature, [](const Eigen::Vector2d& X) { return 3.0 * X(0) + X(1); });
  auto forceOf = [&](auto field) {
    NodalStabilization s(2 * c.cloud.size(), mp, kShear);
    for (const NodalIntegrationPoint& q : c.quadrature.points()) s.addPoint(q);
    Eigen::VectorXd du(2 * c.cloud.size());
    for (int node = 0; node < c.cloud.size(); ++node)
      du.segment<2>(2 * node) = field(c.cloud.position(node));
    s.advance(du, points);
    return s.force();
  };
  const Eigen::VectorXd linear = forceOf([](const Eigen::Vector2d& x) {
    return Eigen::Vector2d(0.3 - 0.7 * x(0) + 0.2 * x(1), 0.1 + 0.5 * x(0) - 0.4 * x(1));
  });
  const Eigen::VectorXd quadratic = forceOf([](const Eigen::Vector2d& x) {
    return Eigen::Vector2d(0.1 * x(0) * x(0), 0.1 * x(0) * x(1));
  });
  EXPECT_GT(quadratic.norm(), 0.0);
  EXPECT_LT(linear.norm(), 1e-10 * quadratic.norm());
}

TEST(NodalStabilization, QuadraticFieldEnergyAtAnInteriorNode) {
  MeshfreeParameters mp = adaptive(1.0, 0.0, 10.0);
  mp.basis = MlsBasis::Quadratic;
  mp.dilation = 2.5;
  const Cloud c(mp, 0.0, false);
  const double h = 0.5;         // 5 / 10 and 4 / 8
  const int node = 4 * 11 + 5;  // (r, z) = (2.5, 2.0)
  const NodalIntegrationPoint& q = c.quadrature.points()[size_t(node)];
  ASSERT_EQ(q.subcells.size(), 8u);
  NodalStabilization s(2 * c.cloud.size(), mp, 1.0);  // c = alpha0 G = 1
  s.addPoint(q);
  MaterialPoint p;
  p.X = q.X;
  p.shape = q.shape;
  Eigen::VectorXd du = Eigen::VectorXd::Zero(2 * c.cloud.size());
  for (int m = 0; m < c.cloud.size(); ++m) du(2 * m) = std::pow(c.cloud.position(m)(0), 2);
  s.advance(du, {p});
  const double expected = 5.0 * std::pow(h, 4) / 18.0;
  EXPECT_NEAR(du.dot(s.force()) / expected, 1.0, 1e-9);
}

TEST(NodalStabilization, TangentIsTheDerivativeOfTheForce) {
  const MeshfreeParameters mp = adaptive(1.5, 0.5, 2.0);  // full gain above |p| = 4
  const Cloud c(mp, 0.2, true);
  const std::vector<MaterialPoint> points =
      pointsOf(c.quadrature, [](const Eigen::Vector2d& X) { return 1.5 * X(0) + 0.5 * X(1); });
  const Eigen::Index dofs = 2 * c.cloud.size();
  NodalStabilization s(dofs, mp, kShear);
  for (const NodalIntegrationPoint& q : c.quadrature.points()) s.addPoint(q);
  Eigen::MatrixXd K = Eigen::MatrixXd::Zero(dofs, dofs);
  for (size_t q = 0; q < points.size(); ++q) {
    const std::vector<int>& nodes = points[q].shape.nodes;
    const Eigen::Index n = Eigen::Index(nodes.size());
    Eigen::MatrixXd both = Eigen::MatrixXd::Zero(n, n);
    s.addTangent(int(q), points[q], {}, true, both);
    for (Eigen::Index a = 0; a < n; ++a)
      for (Eigen::Index b = 0; b < n; ++b)
        for (int k = 0; k < 2; ++k) K(2 * nodes[a] + k, 2 * nodes[b] + k) += both(a, b);
  }
  const double eps = 1e-3;
  double worst = 0;
  for (Eigen::Index j = 0; j < dofs; ++j) {
    Eigen::VectorXd du = Eigen::VectorXd::Zero(dofs);
    du(j) = eps;
    s.setForce(Eigen::VectorXd::Zero(dofs));
    s.advance(du, points);
    const Eigen::VectorXd plus = s.force();
    s.setForce(Eigen::VectorXd::Zero(dofs));
    s.advance(-du, points);
    worst = std::max(worst, ((plus - s.force()) / (2 * eps) - K.col(j)).cwiseAbs().maxCoeff());
  }
  EXPECT_GT(K.cwiseAbs().maxCoeff(), 0.0);
  EXPECT_LT(worst, 1e-10 * K.cwiseAbs().maxCoeff());
}

}  // namespace
}  // namespace flexdie
