// Exact patch test of the die integration the scene files use (cases/al1060_elastic_die.textproto:
// linear basis, cubic spline, dilation 2.0, stabilized conforming nodal integration, nodal
// stabilization 1.5; scene A's neo-Hookean solid C10 = 1.677852349, kappa = 166.6666667,
// Simo-Taylor volumetric energy), on a regular and a 30 %-perturbed 15 x 15 cloud over
// [0, 10]^2, axisymmetric and in plane strain.
//
// The patch fields (linear, constant strain, constant stress in equilibrium without body force):
//  - plane strain: every linear field u = A x + t (three strains, a rotation, two translations);
//  - axisymmetric: only u_r = a r, u_z = c z + d. The hoop strain u_r / r is constant only for
//    u_r = a r (u_r = b z or a constant u_r give b z / r and 1 / r); and u_z = e r has a constant
//    sigma_rz, which the z equilibrium d sigma_rz/dr + d sigma_zz/dz + sigma_rz / r = 0 rejects.
//    With sigma_rr = sigma_tt the r equilibrium's (sigma_rr - sigma_tt) / r vanishes.
//
// The linear field's nodal parameters are the field at the nodes (the linear MLS basis
// reproduces it, MlsShapeFunctionsTest). They are prescribed on every node whose support
// reaches a boundary side that carries a boundary flux (all four sides in plane strain; not the
// axis in axisymmetry, whose ring measure 2 pi r vanishes: the smoothing cells' axis sides carry
// r = 0 exactly). The remaining nodes are free, and the discrete equilibrium of their parameters,
// K_FF u_F = -K_FP u_P with K the body's tangent at the reference state (stabilization
// included), is solved. Why it is exact: the discrete internal force of a constant stress is, by
// the divergence theorem on each smoothing cell, the sum of the cells' side fluxes; the shared
// sides cancel (the same Gauss points from both cells), the axisymmetric hoop term
// w Phi_I(xbar) / rbar sigma_tt cancels the -A Phi_I(xbar) e_r part of the r-weighted smoothed
// gradient when sigma_rr = sigma_tt, and a free node's shape function vanishes on the prescribed
// sides. So the exact field leaves a residual of rounding size on the free rows.
// Checks and tolerances:
//  (a) the free parameters equal the linear field: |u_F - u_F^exact| / |u^exact| <= 1e-10. The
//      residual of the exact field is rounding (1e-16 relative), amplified by the condition
//      number of K_FF (measured and printed: below 1e5 on these clouds, so the error is about
//      1e-11 at worst);
//  (b) after committing the solved increment, every integration point's F is I + grad u
//      (|F - F_exact| <= 1e-12, the gradient of (a)'s parameters error) and its Cauchy stress is
//      the neo-Hookean closed form sigma = [2 C10 dev(J^(-2/3) F F^T) + kappa/2 (J^2 - 1) I] / J
//      of that F to 1e-10 of |sigma|: the pressure kappa/2 (J^2 - 1) / J turns the rounding of J
//      into kappa 1e-16 / |sigma| = 3e-12 of the stress (measured 8e-12);
//  (c) the stabilization force c K_s u vanishes for the linear field: |f_s| <= 1e-12 |K_s| |u|,
//      with K_s = K(alpha = 1.5) - K(alpha = 0) (|.| Frobenius and Euclidean norms); a quadratic
//      field u = (r^2, z^2) of the same size gets 1e-4 on that scale (printed; asserted above
//      1e-6), so the measure sees a stabilization that acts.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <vector>

#include "die_efgm/EfgSolidBody.hpp"
#include "die_efgm/MooneyRivlin.hpp"

namespace flexdie {
namespace {

constexpr double kLength = 10.0;
constexpr int kNodes = 15;
const MooneyRivlinMaterial kSceneA{1.677852349, 0.0, 166.6666667,
                                   MooneyRivlinMaterial::Volumetric::SimoTaylor};

MeshfreeParameters sceneIntegration(double alpha) {
  MeshfreeParameters mp;
  mp.basis = MlsBasis::Linear;
  mp.weight = MlsWeight::CubicSpline;
  mp.dilation = 2.0;
  mp.integration = DieIntegration::StabilizedNodal;
  mp.nodal_stabilization = alpha;
  return mp;
}

EfgSolidBody patchBody(Kinematics kinematics, double perturbation, double alpha) {
  return EfgSolidBody(RectangleDomain{0, kLength, 0, kLength}, kNodes, kNodes,
                      sceneIntegration(alpha), CloudPerturbation{perturbation, 5},
                      std::make_unique<MooneyRivlin>(kSceneA), kinematics);
}

// The patch field's gradient [[du_r/dr, du_r/dz], [du_z/dr, du_z/dz]] and translation.
struct LinearField {
  Eigen::Matrix2d A;
  Eigen::Vector2d t;
  Eigen::Vector2d at(const Eigen::Vector2d& x) const { return A * x + t; }
};

LinearField patchField(Kinematics kinematics) {
  LinearField f;
  if (kinematics == Kinematics::Axisymmetric) {
    f.A << 1e-3, 0.0, 0.0, -2e-3;  // u_r = a r, u_z = c z + d
    f.t << 0.0, 5e-3;
  } else {
    f.A << 1e-3, 0.6e-3, -0.4e-3, -2e-3;
    f.t << 3e-3, 5e-3;
  }
  return f;
}

// Free: the node's support stays off every side with a boundary flux.
std::vector<bool> freeNodes(const EfgSolidBody& body) {
  const NodeCloud& cloud = body.cloud();
  std::vector<bool> free(size_t(cloud.size()));
  for (int node = 0; node < cloud.size(); ++node) {
    const Eigen::Vector2d x = cloud.position(node);
    const double rho = cloud.supportRadius(node);
    const bool axis_free = body.axisymmetric() || x(0) >= rho;
    free[size_t(node)] = axis_free && kLength - x(0) >= rho && x(1) >= rho && kLength - x(1) >= rho;
  }
  return free;
}

struct Solved {
  Eigen::VectorXd u, exact;
  double error = 0, condition = 0;
  int free_nodes = 0;
};

Solved solvePatch(EfgSolidBody& body, const LinearField& field) {
  const std::vector<bool> free = freeNodes(body);
  Solved s;
  s.exact.resize(body.dofCount());
  std::vector<int> free_dofs, prescribed_dofs;
  for (int node = 0; node < body.cloud().size(); ++node) {
    s.exact.segment<2>(2 * node) = field.at(body.cloud().position(node));
    for (int c = 0; c < 2; ++c)
      (free[size_t(node)] ? free_dofs : prescribed_dofs).push_back(2 * node + c);
    s.free_nodes += free[size_t(node)] ? 1 : 0;
  }
  const Eigen::VectorXi F =
      Eigen::Map<const Eigen::VectorXi>(free_dofs.data(), Eigen::Index(free_dofs.size()));
  const Eigen::VectorXi P = Eigen::Map<const Eigen::VectorXi>(prescribed_dofs.data(),
                                                              Eigen::Index(prescribed_dofs.size()));
  const Eigen::MatrixXd K(body.assembleTangent(0));
  const Eigen::MatrixXd KFF = K(F, F), KFP = K(F, P);
  const Eigen::VectorXd uF = KFF.partialPivLu().solve(-KFP * s.exact(P));
  // The 2-norm condition from the eigenvalues of KFF^T KFF (the squared singular values).
  const Eigen::VectorXd squared =
      Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(KFF.transpose() * KFF, Eigen::EigenvaluesOnly)
          .eigenvalues();
  s.condition = std::sqrt(squared(squared.size() - 1) / squared(0));
  s.u = s.exact;
  s.u(F) = uF;
  s.error = (uF - s.exact(F)).norm() / s.exact.norm();
  return s;
}

// Scene A's neo-Hookean Cauchy stress (C01 = 0, Simo-Taylor), closed form.
Eigen::Matrix3d neoHookeanStress(const Eigen::Matrix3d& F) {
  const double J = F.determinant();
  const Eigen::Matrix3d I = Eigen::Matrix3d::Identity();
  const Eigen::Matrix3d bbar = std::pow(J, -2.0 / 3.0) * F * F.transpose();
  return (2.0 * kSceneA.C10 * (bbar - bbar.trace() / 3.0 * I) +
          0.5 * kSceneA.bulk_modulus * (J * J - 1.0) * I) /
         J;
}

struct PointErrors {
  double F = 0, stress = 0;
};

PointErrors pointErrors(const EfgSolidBody& body, const LinearField& field) {
  Eigen::Matrix3d F = Eigen::Matrix3d::Identity();
  F.topLeftCorner<2, 2>() += field.A;
  if (body.axisymmetric()) F(2, 2) += field.A(0, 0);  // u_r / r = a
  const Eigen::Matrix3d sigma = neoHookeanStress(F);
  PointErrors e;
  for (const MaterialPoint& p : body.points()) {
    e.F = std::max(e.F, (p.F - F).norm());
    e.stress = std::max(e.stress, (p.sigma - sigma).norm() / sigma.norm());
  }
  return e;
}

const char* name(Kinematics k) {
  return k == Kinematics::Axisymmetric ? "axisymmetric" : "plane strain";
}

TEST(StabilizedNodalPatch, LinearFieldIsReproducedExactly) {
  for (const Kinematics kinematics : {Kinematics::Axisymmetric, Kinematics::PlaneStrain}) {
    for (const double perturbation : {0.0, 0.3}) {
      EfgSolidBody body = patchBody(kinematics, perturbation, 1.5);
      const LinearField field = patchField(kinematics);
      const Solved s = solvePatch(body, field);
      body.commitIncrement(s.u - body.nodalParameters(), 1);
      const PointErrors e = pointErrors(body, field);
      std::printf(
          "[ measured ] nodal patch, %s, perturbation %.1f: %d free nodes, cond(K_FF) %.2e, "
          "parameters %.2e, F %.2e, stress %.2e\n",
          name(kinematics), perturbation, s.free_nodes, s.condition, s.error, e.F, e.stress);
      ASSERT_GT(s.free_nodes, 9);
      EXPECT_LT(s.error, 1e-10) << name(kinematics) << ", perturbation " << perturbation;
      EXPECT_LT(e.F, 1e-12) << name(kinematics) << ", perturbation " << perturbation;
      EXPECT_LT(e.stress, 1e-10) << name(kinematics) << ", perturbation " << perturbation;
    }
  }
}

// |f_s| / (|K_s| |u|) after committing u: the stabilization force against its own scale.
double relativeStabilizationForce(Kinematics kinematics, double perturbation,
                                  const Eigen::VectorXd& u) {
  EfgSolidBody stabilized = patchBody(kinematics, perturbation, 1.5);
  EfgSolidBody plain = patchBody(kinematics, perturbation, 0.0);
  const Eigen::MatrixXd Ks =
      Eigen::MatrixXd(stabilized.assembleTangent(0)) - Eigen::MatrixXd(plain.assembleTangent(0));
  stabilized.commitIncrement(u, 1);
  return stabilized.state().stabilization_force.norm() / (Ks.norm() * u.norm());
}

TEST(StabilizedNodalPatch, StabilizationVanishesForTheLinearField) {
  for (const Kinematics kinematics : {Kinematics::Axisymmetric, Kinematics::PlaneStrain}) {
    for (const double perturbation : {0.0, 0.3}) {
      EfgSolidBody body = patchBody(kinematics, perturbation, 1.5);
      const LinearField field = patchField(kinematics);
      Eigen::VectorXd linear(body.dofCount()), quadratic(body.dofCount());
      for (int node = 0; node < body.cloud().size(); ++node) {
        const Eigen::Vector2d x = body.cloud().position(node);
        linear.segment<2>(2 * node) = field.at(x);
        quadratic.segment<2>(2 * node) = x.cwiseProduct(x);
      }
      const double f_linear = relativeStabilizationForce(kinematics, perturbation, linear);
      const double f_quadratic = relativeStabilizationForce(
          kinematics, perturbation, quadratic * (linear.norm() / quadratic.norm()));
      std::printf(
          "[ measured ] nodal patch, %s, perturbation %.1f: |f_s| / (|K_s| |u|) linear %.2e, "
          "quadratic %.2e\n",
          name(kinematics), perturbation, f_linear, f_quadratic);
      EXPECT_LT(f_linear, 1e-12) << name(kinematics) << ", perturbation " << perturbation;
      EXPECT_GT(f_quadratic, 1e-6) << name(kinematics) << ", perturbation " << perturbation;
    }
  }
}

}  // namespace
}  // namespace flexdie
