// The die's material law as the updated Lagrangian body uses it (paper eqs. 8 and 17): the
// Cauchy stress at the end of an increment, the spatial tangent C of the rate form
// (sigma^Truesdell = C : d, axisymmetric Voigt rows rr, zz, tt, rz), and the small-strain moduli
// that scale the penalty conditions and the nodal stabilization.
// The body hands every law the same quantities of a material point and each law takes what it
// needs: a rate law (HypoelasticJaumann) advances the committed stress by the strain and spin
// increments, a hyperelastic law (MooneyRivlin) evaluates the stress of the deformation gradient
// (both volume-projected by the body, B-bar and F-bar). A law is made from the scene by
// makeDieMaterialLaw (die_efgm/DieMaterialFactory.hpp). Pure functions of their arguments.
#pragma once

#include <Eigen/Dense>

namespace flexdie {

class DieMaterialLaw {
 public:
  virtual ~DieMaterialLaw() = default;

  // sigma_{n+1} from the committed stress sigma_n, the increment's strain d_eps and spin dW
  // (of dL = dF F_{n+1/2}^{-1}) and the deformation gradient F_{n+1}, all in (r, z, theta).
  virtual Eigen::Matrix3d updatedStress(const Eigen::Matrix3d& sigma,
                                        const Eigen::Matrix3d& strain_increment,
                                        const Eigen::Matrix3d& spin_increment,
                                        const Eigen::Matrix3d& F) const = 0;
  // C at the committed state (Cauchy stress sigma, deformation gradient F).
  virtual Eigen::Matrix4d spatialTangent(const Eigen::Matrix3d& sigma,
                                         const Eigen::Matrix3d& F) const = 0;
  // Small-strain shear modulus G [MPa] (the nodal stabilization's modulus alpha (G + |p|)).
  virtual double shearModulus() const = 0;
  // Small-strain P-wave modulus K + 4G/3 [MPa]: the stiffness against confined compression, the
  // largest modulus (the penalty conditions' scale).
  virtual double pWaveModulus() const = 0;
};

}  // namespace flexdie
