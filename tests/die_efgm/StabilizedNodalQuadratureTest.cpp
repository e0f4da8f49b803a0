// Stabilized conforming nodal integration (die_efgm/StabilizedNodalQuadrature.hpp). References:
//  - the smoothing cells tile the domain: sum A_L = (R1 - R0) H and sum 2 pi rbar_L A_L =
//    pi (R1^2 - R0^2) H exactly (each cell's area and centroid by the shoelace formulas), regular
//    and 30 %-perturbed clouds; tolerance 1e-12 relative (rounding);
//  - linear consistency: sum_I G_I u_I = grad u and sum_I Phi_I(xbar) u_rI / rbar = u_r / r for
//    u = (a + b r + c z, d + e r + f z), exact for the linear MLS basis; 1e-10 (the MLS
//    reproduction itself is exact to about 1e-13 relative at these sizes);
//  - the integration constraint, sum_L w_L (G_I + Phi_I(xbar_L) / rbar_L e_r) =
//    oint_{dOmega} Phi_I n 2 pi r ds (the boundary part of the smoothing cells), for every node I:
//    the discrete form of a hydrostatic stress is exactly its boundary traction (a Galerkin
//    patch test the background cells pass only to quadrature accuracy); 1e-10 of the largest term;
//  - no spurious zero-energy mode: the free body's tangent (no penalties) has exactly the rigid
//    modes (one, u_z, axisymmetric) below 1e-8 of its largest eigenvalue;
//  - the sub-cell differences G_s - G_L vanish for linear fields (so the stabilization does),
//    at edge orders 1 and 3 (order 1 is raised to 2 axisymmetric) and on the perturbed cloud,
//    and every node has at least two sub-cells (a corner node too); 1e-10;
//  - the tangent is the derivative of the internal force (material, geometric and
//    stabilization parts) at a deformed, stressed state: for a small non-uniform du,
//    |f(u + du) - f(u) - K du| <= 1e-3 |K du| (the remainder is O(|du|^2); measured ~1e-6).
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "base/GaussLegendreRule.hpp"
#include "die_efgm/EfgSolidBody.hpp"
#include "die_efgm/MooneyRivlin.hpp"
#include "die_efgm/StabilizedNodalQuadrature.hpp"

namespace flexdie {
namespace {

constexpr double kPi = std::numbers::pi;

struct Fixture {
  RectangleDomain domain{0.0, 5.0, 0.0, 4.0};
  MeshfreeParameters parameters;
  NodeCloud cloud;
  MlsShapeFunctions shapes;
  StabilizedNodalQuadrature quadrature;
  explicit Fixture(double perturbation, RectangleDomain d = {0.0, 5.0, 0.0, 4.0},
                   int edge_order = 3)
      : domain(d),
        cloud(d, 11, 9, 2.0, CloudPerturbation{perturbation, 7}),
        shapes(cloud, parameters),
        quadrature(cloud, shapes, edge_order, true) {}
};

// The linear field u = (a + b r + c z, d + e r + f z) of the consistency checks, and its gradient.
constexpr double kA = 0.3, kB = -0.7, kC = 0.2, kD = 0.1, kE = 0.5, kF = -0.4;
Eigen::Vector2d linearField(const Eigen::Vector2d& x) {
  return {kA + kB * x(0) + kC * x(1), kD + kE * x(0) + kF * x(1)};
}

TEST(StabilizedNodalQuadrature, CellsTileTheDomain) {
  for (double perturbation : {0.0, 0.3}) {
    const Fixture f(perturbation, RectangleDomain{1.0, 5.0, 0.0, 4.0});
    double area = 0, volume = 0;
    for (const NodalIntegrationPoint& p : f.quadrature.points()) {
      area += p.area;
      volume += 2 * kPi * p.X(0) * p.area;
    }
    EXPECT_NEAR(area / (4.0 * 4.0), 1.0, 1e-12) << "perturbation " << perturbation;
    EXPECT_NEAR(volume / (kPi * (25.0 - 1.0) * 4.0), 1.0, 1e-12) << "perturbation " << perturbation;
  }
}

TEST(StabilizedNodalQuadrature, SmoothedGradientIsExactForLinearFields) {
  for (double perturbation : {0.0, 0.3}) {
    const Fixture f(perturbation);
    for (size_t L = 0; L < f.quadrature.points().size(); ++L) {
      const NodalIntegrationPoint& p = f.quadrature.points()[L];
      Eigen::Matrix2d grad = Eigen::Matrix2d::Zero();
      double ur = 0;
      for (size_t m = 0; m < p.shape.nodes.size(); ++m) {
        const Eigen::Vector2d u = linearField(f.cloud.position(p.shape.nodes[m]));
        grad += u * Eigen::RowVector2d(p.shape.dphi_dr(Eigen::Index(m)),
                                       p.shape.dphi_dz(Eigen::Index(m)));
        ur += p.shape.phi(Eigen::Index(m)) * u(0);
      }
      Eigen::Matrix2d exact;
      exact << kB, kC, kE, kF;
      EXPECT_LT((grad - exact).norm(), 1e-10) << "node " << L << " perturbation " << perturbation;
      EXPECT_NEAR(ur, linearField(p.X)(0), 1e-10) << "node " << L;
    }
  }
}

// The boundary part: the sides of the smoothing cells that lie on the domain's boundary,
// integrated with the rule the quadrature uses (the same points, so the identity is exact).
Eigen::MatrixXd boundaryIntegral(const Fixture& f) {
  const GaussLegendreRule rule(3);
  const RectangleDomain& d = f.domain;
  auto onBoundary = [&d](const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
    return (a(0) == d.r_min && b(0) == d.r_min) || (a(0) == d.r_max && b(0) == d.r_max) ||
           (a(1) == d.z_min && b(1) == d.z_min) || (a(1) == d.z_max && b(1) == d.z_max);
  };
  Eigen::MatrixXd integral = Eigen::MatrixXd::Zero(2, f.cloud.size());
  for (int node = 0; node < f.cloud.size(); ++node) {
    const std::vector<Eigen::Vector2d> cell =
        StabilizedNodalQuadrature::smoothingCell(f.cloud, node);
    for (size_t k = 0; k < cell.size(); ++k) {
      const Eigen::Vector2d a = cell[k], b = cell[(k + 1) % cell.size()];
      if (!onBoundary(a, b)) continue;
      const Eigen::Vector2d t = b - a, n_ds(t(1), -t(0));
      for (size_t q = 0; q < rule.points.size(); ++q) {
        const Eigen::Vector2d X = a + 0.5 * (1.0 + rule.points[q]) * t;
        const ShapeValues s = f.shapes.evaluate(X, false, "test");
        for (size_t m = 0; m < s.nodes.size(); ++m)
          integral.col(s.nodes[m]) +=
              2 * kPi * X(0) * 0.5 * rule.weights[q] * s.phi(Eigen::Index(m)) * n_ds;
      }
    }
  }
  return integral;
}

TEST(StabilizedNodalQuadrature, HydrostaticStressIsInEquilibriumWithItsTraction) {
  for (double perturbation : {0.0, 0.3}) {
    const Fixture f(perturbation);
    Eigen::MatrixXd discrete = Eigen::MatrixXd::Zero(2, f.cloud.size());
    double largest = 0;
    for (const NodalIntegrationPoint& p : f.quadrature.points()) {
      const double w = 2 * kPi * p.X(0) * p.area;
      for (size_t m = 0; m < p.shape.nodes.size(); ++m) {
        const Eigen::Index i = Eigen::Index(m);
        const Eigen::Vector2d term(w * (p.shape.dphi_dr(i) + p.shape.phi(i) / p.X(0)),
                                   w * p.shape.dphi_dz(i));
        discrete.col(p.shape.nodes[m]) += term;
        largest = std::max(largest, term.norm());
      }
    }
    const Eigen::MatrixXd boundary = boundaryIntegral(f);
    EXPECT_LT((discrete - boundary).cwiseAbs().maxCoeff(), 1e-10 * largest)
        << "perturbation " << perturbation;
  }
}

// Eigenvalues of the free body's tangent (6 x 5 nodes, Mooney-Rivlin, unloaded).
int zeroEnergyModes(DieIntegration integration, int order) {
  MeshfreeParameters mp;
  mp.integration = integration;
  mp.gauss_order = order;
  EfgSolidBody body(RectangleDomain{0.0, 5.0, 0.0, 4.0}, 6, 5, mp, CloudPerturbation{},
                    std::make_unique<MooneyRivlin>(MooneyRivlinMaterial{1.0, 0.0, 50.0}));
  const Eigen::MatrixXd K(body.assembleTangent(0));
  const Eigen::VectorXd lambda = Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(K).eigenvalues();
  int zero = 0;
  for (Eigen::Index i = 0; i < lambda.size(); ++i)
    if (std::abs(lambda(i)) < 1e-8 * lambda.maxCoeff()) ++zero;
  return zero;
}

TEST(StabilizedNodalQuadrature, NoSpuriousZeroEnergyModes) {
  EXPECT_EQ(zeroEnergyModes(DieIntegration::StabilizedNodal, 3), 1);
  EXPECT_EQ(zeroEnergyModes(DieIntegration::BackgroundCells, 3), 1);
}

TEST(StabilizedNodalQuadrature, SubcellDifferencesVanishForLinearFields) {
  for (double perturbation : {0.0, 0.3}) {
    for (int order : {1, 3}) {
      const Fixture f(perturbation, RectangleDomain{0.0, 5.0, 0.0, 4.0}, order);
      double worst = 0;
      size_t fewest = 100;
      for (const NodalIntegrationPoint& p : f.quadrature.points()) {
        Eigen::Matrix2Xd U(2, p.shape.nodes.size());
        for (size_t m = 0; m < p.shape.nodes.size(); ++m)
          U.col(Eigen::Index(m)) = linearField(f.cloud.position(p.shape.nodes[m]));
        for (const SmoothingSubcell& sub : p.subcells)
          worst = std::max(worst, (U * sub.difference.transpose()).norm());
        fewest = std::min(fewest, p.subcells.size());
      }
      EXPECT_LT(worst, 1e-10) << "perturbation " << perturbation << " order " << order;
      EXPECT_GE(fewest, 2u);
    }
  }
}

// At the stabilization's fixed factor and with the pressure-adaptive one (its full gain above
// |p| = 0.5 G, which the compressed state reaches at some points and not at others).
void tangentIsTheDerivativeOfTheInternalForce(double gain) {
  MeshfreeParameters mp;
  mp.integration = DieIntegration::StabilizedNodal;
  mp.nodal_stabilization_pressure_gain = gain;
  mp.nodal_stabilization_pressure_scale = 0.5;
  EfgSolidBody body(RectangleDomain{0.0, 5.0, 0.0, 4.0}, 7, 6, mp, CloudPerturbation{0.2, 3},
                    std::make_unique<MooneyRivlin>(MooneyRivlinMaterial{1.0, 0.2, 60.0}));
  // A deformed, stressed state: a non-uniform compression, in ten increments.
  Eigen::VectorXd u(body.dofCount());
  for (int node = 0; node < body.cloud().size(); ++node) {
    const Eigen::Vector2d x = body.cloud().position(node);
    u.segment<2>(2 * node) << 0.01 * x(0) * std::sin(x(1)), -0.03 * x(1) * (1 + 0.1 * x(0));
  }
  for (int k = 1; k <= 10; ++k) body.commitIncrement(0.1 * u, k);
  const Eigen::SparseMatrix<double> K = body.assembleTangent(11);
  const Eigen::VectorXd f0 = body.internalForce();
  Eigen::VectorXd du(body.dofCount());
  for (Eigen::Index i = 0; i < du.size(); ++i) du(i) = 1e-6 * std::cos(1.7 * double(i) + 0.3);
  body.commitIncrement(du, 12);
  const Eigen::VectorXd Kdu = K * du;
  const double remainder = (body.internalForce() - f0 - Kdu).norm() / Kdu.norm();
  std::printf("[ measured ] gain %g: |f(u + du) - f(u) - K du| / |K du| = %.2e\n", gain, remainder);
  EXPECT_LT(remainder, 1e-3) << "gain " << gain;
}

TEST(StabilizedNodalQuadrature, TangentIsTheDerivativeOfTheInternalForce) {
  for (double gain : {0.0, 1.0}) tangentIsTheDerivativeOfTheInternalForce(gain);
}

}  // namespace
}  // namespace flexdie
