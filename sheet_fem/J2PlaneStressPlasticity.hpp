// von Mises (J2) plasticity in the plane stress of a shell, with isotropic hardening (the scene's
// HardeningLaw: sigma_y(epsp) and H'(epsp)), in the rate form of the static-explicit scheme (paper
// section 3.1).
//
// Components, in the corotational shell frame (meridian s, hoop theta, normal n):
//   stress  sigma = (sigma_s, sigma_theta, tau_sn),  strain eps = (eps_s, eps_theta, gamma_sn),
//   gamma_sn the engineering transverse shear strain; sigma_nn = 0 (plane stress).
// Elasticity: sigma = C eps with the plane-stress block E/(1-nu^2) [[1, nu], [nu, 1]] and the
// transverse shear modulus kappa G (Mindlin, kappa = 5/6).
// Yield: f = sigma_bar - sigma_y(epsp), sigma_bar^2 = sigma^T P sigma,
//   P = [[1, -1/2, 0], [-1/2, 1, 0], [0, 0, 3]]  (sigma_s^2 - sigma_s sigma_t + sigma_t^2 + 3
//   tau^2).
// Flow (associated): d eps_p = d lambda a, a = d sigma_bar / d sigma = P sigma / sigma_bar, and
// d epsp = d lambda (plastic work sigma : d eps_p = sigma_bar d epsp).
// eq. (10), plane-stress form: D_ep = C - (C a)(C a)^T / (a^T C a + H'). In 3-D with sigma_nn
// = 0 condensed out this is exactly the Prandtl-Reuss tangent of eq. (10) (up to the kappa on the
// shear modulus); the rate is the Jaumann rate, realised by keeping the components in the frame
// that rotates with the element (see MindlinShellElement).
//
// Every function here is pure: state in, state out.
#pragma once

#include <Eigen/Dense>
#include <memory>

#include "base/SheetParameters.hpp"
#include "sheet_fem/HardeningLaw.hpp"

namespace flexdie {

// The state of one integration point.
struct MaterialPointState {
  Eigen::Vector3d stress = Eigen::Vector3d::Zero();  // (sigma_s, sigma_theta, tau_sn) [MPa]
  double epsp = 0;                                   // equivalent plastic strain
  bool plastic = false;  // on the yield surface and loading in the last increment
};

// The outcome of one rate update of a point.
struct MaterialPointUpdate {
  MaterialPointState state;
  double thickness_strain_increment = 0;  // d eps_nn (elastic + plastic), for the thickness
  double yield_fraction = 1;  // fraction of the increment that was elastic (< 1: yielded)
};

class J2PlaneStressPlasticity {
 public:
  static constexpr double kShearFactor = 5.0 / 6.0;

  explicit J2PlaneStressPlasticity(const ElastoplasticMaterial& material,
                                   double shear_factor = kShearFactor);

  const Eigen::Matrix3d& elasticMatrix() const { return C_; }
  const HardeningLaw& hardening() const { return *hardening_; }
  double youngsModulus() const { return E_; }
  double poissonsRatio() const { return nu_; }

  static double equivalentStress(const Eigen::Vector3d& stress);
  // a = P sigma / sigma_bar (zero stress: zero vector).
  static Eigen::Vector3d flowDirection(const Eigen::Vector3d& stress);
  // f = sigma_bar - sigma_y(epsp) [MPa].
  double yieldFunction(const MaterialPointState& state) const;
  // True when the point lies on the yield surface within the relative tolerance.
  bool onYieldSurface(const MaterialPointState& state, double tolerance = 1e-8) const;

  // eq. (10): D_ep at a plastic point, C at an elastic one.
  Eigen::Matrix3d tangent(const MaterialPointState& state) const;
  // True when a plastic point loads under the strain increment (a^T C d eps > 0).
  bool isLoading(const MaterialPointState& state, const Eigen::Vector3d& strain_increment) const;

  // r1: the smallest r > 0 with sigma_bar(sigma + r d sigma) = sigma_y(epsp) (exact root of the
  // quadratic); +inf when the ray never reaches the surface. A point on the surface gives 0 when
  // d sigma points outward and the far crossing when it points inward (elastic unloading).
  double yieldFraction(const MaterialPointState& state,
                       const Eigen::Vector3d& stress_increment) const;

  // One static-explicit rate update by the strain increment d eps: elastic, or the eq. (10)
  // tangent from the start state (forward Euler), splitting an elastic point at r1 when it
  // yields inside the increment; then the drift correction back onto the yield surface.
  MaterialPointUpdate update(const MaterialPointState& start,
                             const Eigen::Vector3d& strain_increment) const;

  // Drift correction (Potts & Gens 1985, "consistent" correction): iterate
  //   d lambda = f / (a^T C a + H'),  sigma -= d lambda C a,  epsp += d lambda
  // until |f| / sigma_y <= 1e-12; a point left inside the surface (f < 0) is scaled radially.
  MaterialPointState correctDrift(const MaterialPointState& state) const;

  // d eps_nn = -(d eps_s + d eps_t) + (1 - 2 nu)/E (d sigma_s + d sigma_t): plastic
  // incompressibility plus the elastic plane-stress thickness strain.
  double thicknessStrainIncrement(const Eigen::Vector3d& strain_increment,
                                  const Eigen::Vector3d& stress_increment) const;

 private:
  MaterialPointState plasticRateStep(const MaterialPointState& start,
                                     const Eigen::Vector3d& strain_increment) const;

  std::shared_ptr<const HardeningLaw> hardening_;
  double E_, nu_;
  Eigen::Matrix3d C_;
};

// sqrt(2/3 e:e) of the in-plane log strain increment with d eps_nn = -(d eps_s + d eps_t) and
// the shear: (2/sqrt 3) sqrt(de_s^2 + de_s de_t + de_t^2 + dgamma^2 / 4). Used by r2.
double equivalentStrainIncrement(const Eigen::Vector3d& strain_increment);

}  // namespace flexdie
