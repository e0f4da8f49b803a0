// Lame thick-walled cylinder under internal pressure, plane strain (axisymmetric body with
// u_z = 0 on both ends, frictionless), linear regime (p = 1e-4 E, one increment).
// Reference (Timoshenko & Goodier, Theory of Elasticity, sec. 28):
//   u(a)        = p a (1 + nu) [(1 - 2 nu) a^2 + b^2] / (E (b^2 - a^2)),
//   sigma_tt(a) = p (a^2 + b^2) / (b^2 - a^2),
// and as nu -> 0.5 u(a) -> p a^2 b^2 / (2 G (b^2 - a^2) a): finite and independent of the bulk
// modulus, so volumetric locking would show at once as a too-small bore displacement.
// Tolerances (from the issue): bore displacement and bore hoop stress within 1 % for
// nu = 0.3, 0.49, 0.499 and 2 % for nu = 0.4999, at the resolution stated below (a = 5, b = 10,
// length 2.5; 41 x 21 nodes, h = 0.125), on a regular and a 30 %-perturbed cloud.
// The hoop stress at the bore is sigma = D : eps at the bore point (a, L/2) from the MLS
// gradients there, its volumetric part the mean of the adjacent background cell (B-bar).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "base/SparseSolver.hpp"
#include "die_efgm/EfgSolidBody.hpp"
#include "die_efgm/HypoelasticJaumann.hpp"

namespace flexdie {
namespace {

struct LameResult {
  double displacement_error = 0;  // relative
  double hoop_error = 0;          // relative
  double profile_error = 0;       // max |u_r - u_exact| / u_exact(a) over r in [a, b], z = L/2
};

LameResult solveLame(double nu, int nodes_radial, double perturbation, bool projection = true,
                     int order = 3, int intervals = 1,
                     DieIntegration integration = DieIntegration::BackgroundCells) {
  const double a = 5.0, b = 10.0, length = 2.5, E = 10.0, p = 1e-3;
  const int nodes_axial = (nodes_radial - 1) / 2 + 1;
  MeshfreeParameters mp;
  mp.volumetric_projection = projection;
  mp.gauss_order = order;
  mp.cell_intervals = intervals;
  mp.integration = integration;
  CloudPerturbation cp;
  cp.fraction = perturbation;
  cp.seed = 11;
  EfgSolidBody body(RectangleDomain{a, b, 0.0, length}, nodes_radial, nodes_axial, mp, cp,
                    std::make_unique<HypoelasticJaumann>(HypoelasticMaterial{E, nu}));
  body.addPenalty(DomainSide::Bottom, 1, 1e4);
  body.addPenalty(DomainSide::Top, 1, 1e4);
  const Eigen::SparseMatrix<double>& K = body.assembleTangent(1);
  SparseSolver solver;
  solver.factorize(K, Symmetry::SymmetricPositiveDefinite, "Lame cylinder");
  const Eigen::VectorXd f = body.sideTraction(DomainSide::Inner, Eigen::Vector2d(p, 0.0));
  body.commitIncrement(solver.solve(f), 1);

  const Eigen::Vector2d bore(a, 0.5 * length);
  const double u = body.displacementAt(body.shapeFunctions().evaluate(bore, false, "bore"))(0);
  const HypoelasticJaumann law(HypoelasticMaterial{E, nu});
  auto exactHoop = [&](double r) { return p * a * a * (1 + b * b / (r * r)) / (b * b - a * a); };
  double hoop = 0, hoop_radius = a;
  if (integration == DieIntegration::StabilizedNodal) {
    // The recovered stress of the node halfway through the wall, at the radius the recovery
    // applies to (the node itself on the regular cloud).
    const auto recovered =
        body.recoveredStress(body.cloud().index((nodes_radial - 1) / 2, (nodes_axial - 1) / 2));
    hoop = recovered.sigma(2, 2);
    hoop_radius = recovered.at(0);
    // The bore node: its own point and its recovered stress (printed, not asserted).
    const int bore_node = body.cloud().index(0, (nodes_axial - 1) / 2);
    const MaterialPoint& own = body.points()[size_t(bore_node)];
    const auto at_bore = body.recoveredStress(bore_node);
    std::printf("[ measured ] bore node hoop stress error: own point %.2e, recovered %.2e\n",
                std::abs(own.sigma(2, 2) / exactHoop(own.X(0)) - 1),
                std::abs(at_bore.sigma(2, 2) / exactHoop(at_bore.at(0)) - 1));
  } else {
    const int cells_r = (nodes_radial - 1) / intervals, cells_z = (nodes_axial - 1) / intervals;
    const int cz = std::min(cells_z - 1, int(0.5 * cells_z));
    hoop = law.elasticResponse(body.smallStrainAt(bore, cz * cells_r))(2, 2);
  }

  const double u_exact = p * a * (1 + nu) * ((1 - 2 * nu) * a * a + b * b) / (E * (b * b - a * a));
  const double hoop_exact = exactHoop(hoop_radius);
  double profile = 0;
  for (int k = 0; k <= 50; ++k) {
    const double r = a + (b - a) * k / 50.0;
    const double ur =
        body.displacementAt(body.shapeFunctions().evaluate({r, 0.5 * length}, false, "line"))(0);
    const double exact =
        p * a * a * (1 + nu) * ((1 - 2 * nu) * r + b * b / r) / (E * (b * b - a * a));
    profile = std::max(profile, std::abs(ur - exact) / u_exact);
  }
  return {std::abs(u / u_exact - 1.0), std::abs(hoop / hoop_exact - 1.0), profile};
}

// Bore displacement and hoop stress within 1 % (2 % at nu = 0.4999), 41 x 21 nodes, Gauss 3 x 3
// per cell (the default), regular and 30 %-perturbed clouds.
TEST(LameCylinder, BoreDisplacementAndHoopStressWithoutLocking) {
  for (double perturbation : {0.0, 0.3}) {
    for (double nu : {0.3, 0.49, 0.499, 0.4999}) {
      const double tolerance = nu > 0.4995 ? 0.02 : 0.01;
      const LameResult r = solveLame(nu, 41, perturbation);
      std::printf(
          "[ measured ] Lame 41x21, perturbation %.1f, nu %.4f: u(a) error %.2e, "
          "sigma_tt(a) error %.2e\n",
          perturbation, nu, r.displacement_error, r.hoop_error);
      EXPECT_LT(r.displacement_error, tolerance) << "nu " << nu << " perturbation " << perturbation;
      EXPECT_LT(r.hoop_error, tolerance) << "nu " << nu << " perturbation " << perturbation;
    }
  }
}

// Stabilized conforming nodal integration (one point per node, no projection needed: each
// node's smoothing cell is its own volume). Asserted: the bore displacement within the same
// bounds (1 %, 2 % at nu = 0.4999) for every nu, so it does not lock; and the hoop stress,
// recovered (EfgSolidBody::recoveredStress) at the node halfway through the wall against
// the closed form at the radius the recovery applies to, within 1 % for nu <= 0.49. Printed, not
// asserted: the stress for nu >= 0.499, where the pressure of nodal integration drifts with the
// bulk modulus (halfway 1.4 % at 0.499 and 14 % at 0.4999; at the bore node up to 41 %), a known
// weakness of one volume per node (docs/validation-die.md). Background cells keep those stresses
// within 1 % (the test above).
TEST(LameCylinder, NodalIntegrationWithoutLocking) {
  for (double perturbation : {0.0, 0.3}) {
    for (double nu : {0.3, 0.49, 0.499, 0.4999}) {
      const double tolerance = nu > 0.4995 ? 0.02 : 0.01;
      const LameResult r =
          solveLame(nu, 41, perturbation, true, 3, 1, DieIntegration::StabilizedNodal);
      std::printf(
          "[ measured ] Lame 41x21 nodal integration, perturbation %.1f, nu %.4f: u(a) error "
          "%.2e, sigma_tt error %.2e (halfway)\n",
          perturbation, nu, r.displacement_error, r.hoop_error);
      EXPECT_LT(r.displacement_error, tolerance) << "nu " << nu << " perturbation " << perturbation;
      if (nu <= 0.49) {
        EXPECT_LT(r.hoop_error, 0.01) << "nu " << nu << " perturbation " << perturbation;
      }
    }
  }
}

// Convergence over 11 x 6, 21 x 11, 41 x 21 nodes (h = 0.5, 0.25, 0.125), regular cloud,
// nu = 0.4999: both errors must fall with h; the observed rates are printed (documented in
// docs/validation-die.md).
TEST(LameCylinder, ConvergesUnderRefinement) {
  for (double nu : {0.3, 0.4999}) {
    double previous_u = 1, previous_hoop = 1;
    for (int n : {11, 21, 41}) {
      const LameResult r = solveLame(nu, n, 0.0);
      std::printf(
          "[ measured ] Lame nu %.4f, %d nodes radially: u_r profile max error %.2e "
          "(rate %.2f), sigma_tt(a) error %.2e (rate %.2f)\n",
          nu, n, r.profile_error, std::log2(previous_u / r.profile_error), r.hoop_error,
          std::log2(previous_hoop / r.hoop_error));
      if (n > 11) {
        EXPECT_LT(r.hoop_error, previous_hoop);
        EXPECT_LT(r.profile_error, previous_u);
      }
      previous_u = r.profile_error;
      previous_hoop = r.hoop_error;
    }
  }
}

// Without the volumetric projection the same discretisation locks at nu = 0.4999: the bore
// hoop stress is off by more than 100 % (pressure oscillation) and the bore displacement of
// the coarse cloud by more than 10 %. This shows that the remedy is what passes the test above.
TEST(LameCylinder, WithoutProjectionItLocks) {
  const LameResult coarse = solveLame(0.4999, 11, 0.0, false);
  const LameResult fine = solveLame(0.4999, 41, 0.0, false);
  std::printf(
      "[ measured ] Lame nu 0.4999 without projection: 11 nodes u(a) error %.2e, "
      "41 nodes sigma_tt(a) error %.2e\n",
      coarse.displacement_error, fine.hoop_error);
  EXPECT_GT(coarse.displacement_error, 0.1);
  EXPECT_GT(fine.hoop_error, 1.0);
}

}  // namespace
}  // namespace flexdie
