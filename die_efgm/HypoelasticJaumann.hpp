// Isotropic hypoelasticity in the updated Lagrangian rate form with the Jaumann rate (paper
// eqs. 8, 10 without the plastic term):
//   sigma^nabla = sigma_dot - W sigma + sigma W = D : d,   D = lambda 1 (x) 1 + 2 mu I.
// Incremental update (objective, Hughes & Winget 1980): with the increment of the velocity
// gradient dL = dF F_{n+1/2}^{-1}, d_eps = sym dL, dW = skew dL,
//   sigma_{n+1} = Q (sigma_n + D : d_eps) Q^T,   Q = (I - dW/2)^{-1} (I + dW/2).
// For a rigid rotation dL is exactly skew (a Cayley transform), so no strain arises and Q is
// exactly the rotation increment. The tangent of the rate form is the paper's D~ - F (eq. 17):
// C = D - F(sigma), F = the Jaumann-to-Truesdell stress correction.
// As a DieMaterialLaw: updatedStress is update() (F unused), spatialTangent is tangent(sigma).
// Pure functions of their arguments.
#pragma once

#include <Eigen/Dense>

#include "base/DieParameters.hpp"
#include "die_efgm/DieMaterialLaw.hpp"

namespace flexdie {

class HypoelasticJaumann final : public DieMaterialLaw {
 public:
  explicit HypoelasticJaumann(const HypoelasticMaterial& material);

  double lameLambda() const { return lambda_; }
  double shearModulus() const override { return mu_; }
  double pWaveModulus() const override { return lambda_ + 2.0 * mu_; }
  // D : eps = lambda tr(eps) I + 2 mu eps.
  Eigen::Matrix3d elasticResponse(const Eigen::Matrix3d& strain) const;
  Eigen::Matrix3d update(const Eigen::Matrix3d& sigma, const Eigen::Matrix3d& strain_increment,
                         const Eigen::Matrix3d& spin_increment) const;
  // C = D - F(sigma) in axisymmetric Voigt notation.
  Eigen::Matrix4d tangent(const Eigen::Matrix3d& sigma) const;
  // D alone.
  Eigen::Matrix4d elasticTangent() const;

  Eigen::Matrix3d updatedStress(const Eigen::Matrix3d& sigma,
                                const Eigen::Matrix3d& strain_increment,
                                const Eigen::Matrix3d& spin_increment,
                                const Eigen::Matrix3d& F) const override;
  Eigen::Matrix4d spatialTangent(const Eigen::Matrix3d& sigma,
                                 const Eigen::Matrix3d& F) const override;

 private:
  double lambda_ = 0;
  double mu_ = 0;
};

}  // namespace flexdie
