// Galerkin constant-stress patch test of the axisymmetric EFG die: u = eps (r, z) (uniform
// strain eps in rr, zz and tt), axis u_r = 0 and bottom u_z = 0 by penalty, the uniform stress
// s = (3 lambda + 2 mu) eps as dead tractions on the outer side and the top; 11 x 11 nodes on
// [0, 10]^2, one linear increment.
// Reference: the exact solution is linear, and the MLS approximation reproduces it exactly
// (MlsShapeFunctionsTest, 1e-15). The *discrete* solution reproduces it only to the accuracy
// of the background-cell quadrature of the non-polynomial MLS functions (a known property of
// EFG with Gauss quadrature: the divergence identity int grad Phi_I = oint Phi_I n is violated at
// quadrature accuracy). So this test does not claim 1e-10: it asserts the regular-cloud level
// reached with the default 3 x 3 Gauss points (displacement 1e-3 of the largest displacement,
// stress 1 %) and prints the perturbed-cloud level, documented as a weakness in
// docs/validation-die.md (remedy: variationally consistent integration or SCNI).
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <vector>

#include "base/SparseSolver.hpp"
#include "die_efgm/EfgSolidBody.hpp"
#include "die_efgm/HypoelasticJaumann.hpp"

namespace flexdie {
namespace {

struct PatchResult {
  double displacement = 0, stress_max = 0, stress_median = 0;
};

PatchResult patch(double perturbation, int order) {
  MeshfreeParameters mp;
  mp.gauss_order = order;
  CloudPerturbation cp;
  cp.fraction = perturbation;
  cp.seed = 3;
  const HypoelasticMaterial m{10.0, 0.3};
  EfgSolidBody body(RectangleDomain{0, 10, 0, 10}, 11, 11, mp, cp,
                    std::make_unique<HypoelasticJaumann>(m));
  body.addPenalty(DomainSide::Inner, 0, 1e4);
  body.addPenalty(DomainSide::Bottom, 1, 1e4);
  const double eps = 1e-4;
  const double s = HypoelasticJaumann(m).elasticResponse(eps * Eigen::Matrix3d::Identity())(0, 0);
  const Eigen::VectorXd f =
      body.sideTraction(DomainSide::Outer, {s, 0.0}) + body.sideTraction(DomainSide::Top, {0.0, s});
  SparseSolver solver;
  solver.factorize(body.assembleTangent(1), Symmetry::SymmetricPositiveDefinite, "patch");
  body.commitIncrement(solver.solve(f), 1);
  PatchResult r;
  for (int k = 0; k <= 20; ++k) {
    for (int l = 0; l <= 20; ++l) {
      const Eigen::Vector2d X(0.5 * k, 0.5 * l);
      const Eigen::Vector2d u =
          body.displacementAt(body.shapeFunctions().evaluate(X, false, "patch point"));
      r.displacement = std::max(r.displacement, (u - eps * X).norm() / (eps * 10.0));
    }
  }
  std::vector<double> errors;
  for (const MaterialPoint& p : body.points())
    errors.push_back((p.sigma - s * Eigen::Matrix3d::Identity()).norm() / s);
  std::sort(errors.begin(), errors.end());
  r.stress_max = errors.back();
  r.stress_median = errors[errors.size() / 2];
  return r;
}

TEST(GalerkinPatch, ConstantStressToQuadratureAccuracy) {
  for (double perturbation : {0.0, 0.3}) {
    for (int order : {2, 3, 6}) {
      const PatchResult r = patch(perturbation, order);
      std::printf(
          "[ measured ] Galerkin patch, perturbation %.1f, Gauss %d x %d: displacement "
          "%.2e, stress max %.2e, median %.2e\n",
          perturbation, order, order, r.displacement, r.stress_max, r.stress_median);
      if (perturbation == 0.0 && order == 3) {
        EXPECT_LT(r.displacement, 1e-3);
        EXPECT_LT(r.stress_max, 0.01);
      }
    }
  }
}

}  // namespace
}  // namespace flexdie
