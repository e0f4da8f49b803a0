// Two-term compressible Mooney-Rivlin solid (scene B, docs/architecture.md):
//   W = C10 (I1bar - 3) + C01 (I2bar - 3) + U(J),   bbar = J^{-2/3} F F^T,
// Kirchhoff stress  tau = dev( 2 [(C10 + C01 I1bar) bbar - C01 bbar^2] ) + J U'(J) I, with
//   Quadratic:   U = kappa/2 (J - 1)^2,            J U' = kappa J (J - 1),
//   SimoTaylor:  U = kappa/4 (J^2 - 1 - 2 ln J),   J U' = kappa/2 (J^2 - 1)
// (Simo & Taylor 1991; both kappa at small strain). The quadratic form's Kirchhoff pressure
// -kappa J (J - 1) peaks at J = 1/2 and its volumetric tangent kappa (2J - 1) vanishes there: a
// die point crushed towards J = 1/2 (as scene A's corner under the clamp is, towards J = 0.6)
// loses its volumetric stiffness. The Simo-Taylor form is convex in J, its tangent kappa J^2
// stays positive, and U -> infinity as J -> 0.
// Cauchy stress sigma = tau / J. The stress follows from the accumulated deformation gradient F
// (3x3 in (r, z, theta) order; F_tt = r / R in axisymmetry).
// The spatial tangent (the Truesdell-rate modulus c/J used in the updated Lagrangian stiffness)
// is computed by perturbing F (Miehe 1996): dF = eps/2 (e_k e_l^T + e_l e_k^T) F gives the
// Jaumann-rate modulus of tau, from which the stress correction F(tau) is removed.
// As a DieMaterialLaw: updatedStress is cauchyStress(F), spatialTangent is tangent(F) (the
// committed stress and the increments unused).
// Pure functions of their arguments.
#pragma once

#include <Eigen/Dense>

#include "base/DieParameters.hpp"
#include "die_efgm/DieMaterialLaw.hpp"

namespace flexdie {

class MooneyRivlin final : public DieMaterialLaw {
 public:
  explicit MooneyRivlin(const MooneyRivlinMaterial& material);

  Eigen::Matrix3d kirchhoffStress(const Eigen::Matrix3d& F) const;
  Eigen::Matrix3d cauchyStress(const Eigen::Matrix3d& F) const;
  // c / J in axisymmetric Voigt notation (rates: sigma^Truesdell = C : d).
  Eigen::Matrix4d tangent(const Eigen::Matrix3d& F) const;
  // Small-strain moduli: G = 2 (C10 + C01), E = 9 kappa G / (3 kappa + G).
  double shearModulus() const override { return 2.0 * (c10_ + c01_); }
  double youngsModulus() const;
  double bulkModulus() const { return kappa_; }
  // J U'(J): the volumetric Kirchhoff stress is this times I.
  double volumetricKirchhoff(double J) const;
  // K + 4G/3.
  double pWaveModulus() const override { return kappa_ + 4.0 / 3.0 * shearModulus(); }

  Eigen::Matrix3d updatedStress(const Eigen::Matrix3d& sigma,
                                const Eigen::Matrix3d& strain_increment,
                                const Eigen::Matrix3d& spin_increment,
                                const Eigen::Matrix3d& F) const override;
  Eigen::Matrix4d spatialTangent(const Eigen::Matrix3d& sigma,
                                 const Eigen::Matrix3d& F) const override;

 private:
  double c10_ = 0, c01_ = 0, kappa_ = 0;
  MooneyRivlinMaterial::Volumetric volumetric_ = MooneyRivlinMaterial::Volumetric::Quadratic;
};

}  // namespace flexdie
