// Sub-cell stabilization of stabilized conforming nodal integration (after Puso, Chen, Zywicz &
// Elmer 2008):
//   Pi_s = 1/2 sum_L sum_s c_L w_s |(G_s - G_L) u|^2
// over each node's smoothing sub-cells s (StabilizedNodalQuadrature: G_s the sub-cell's smoothed
// gradient, G_L the node's), the full in-plane gradient on both components. It vanishes for
// linear fields, so the patch tests and the volume constraint (one per node) are untouched, and
// it stiffens the nodal-spacing modes the smoothed gradients do not see. Taken incrementally:
// K_s = c sum_s w_s (G_s - G_L)^T (G_s - G_L) per node pair into the tangent, the force c K_s du
// summed at each commit.
// The modulus c = alpha (G + |p|), p the point's mean stress. The bound it must meet: under a
// mean stress -|p| a nodal-spacing mode with sub-cell gradients D u has the geometric stiffness
// -beta |p| |D u|^2 (beta = 1 for the in-plane term -|p| grad du : grad du of the continuum form
// on the sub-cell gradients, which the smoothed G^T Sigma G of UpdatedLagrangianWeakForm only
// partly sees; more where the hoop term -|p| u_r^2 / r^2 and a constrained side
// add to it, as at the die's corner under the clamp), so the mode's net stiffness per w |D u|^2 is
//   k = alpha (G + |p|) - beta |p| = alpha G + (alpha - beta) |p|,
// positive at every pressure only if alpha >= beta; with alpha < beta it vanishes at the critical
// pressure |p_cr| = alpha G / (beta - alpha) (criticalPressure). The shear modulus alone (c =
// alpha G) would lose the mode at |p| = alpha G / beta. Far below p_cr any alpha holds the mode,
// and alpha sets how much the stabilization stiffens the answer; near it the mode needs
// alpha -> beta. Hence the pressure-adaptive factor
//   alpha(p) = alpha0 + alpha1 clamp((|p| / G - p_on) / s, 0, 1)
// (MeshfreeParameters::nodal_stabilization, _pressure_gain, _pressure_onset, _pressure_scale):
// alpha0 where the die is lightly loaded, where it sets the stiffening of the answer, and
// alpha0 + alpha1 >= beta from |p| = (p_on + s) G, chosen at or below alpha0's critical pressure
// alpha0 G / (beta - alpha0) (beta ~ 2 at the die's corner, inferred from the runs of
// docs/validation-die.md, not computed). alpha0 = 0 (or background cells) switches the
// stabilization off.
//
// The force advances at the committed stress (force += c(p_n) K_s du), so within an increment
// it is linear in du and c(p_n) K_s is its exact derivative (no dc/dp term).
#pragma once

#include <Eigen/Dense>
#include <vector>

#include "base/DieParameters.hpp"
#include "die_efgm/MaterialPoint.hpp"
#include "die_efgm/StabilizedNodalQuadrature.hpp"

namespace flexdie {

class NodalStabilization {
 public:
  // None yet on a body of `dofs` nodal parameters; alpha0, alpha1, p_on and s of the meshfree
  // parameters and the law's shear modulus G.
  NodalStabilization(Eigen::Index dofs, const MeshfreeParameters& meshfree, double shear_modulus);

  // The next point's sub-cells (points in order): its Gram matrix sum_s w_s D_s^T D_s,
  // D_s = G_s - G_L over the point's nodes, a reference quantity, the same every increment.
  void addPoint(const NodalIntegrationPoint& point);
  bool active() const { return !gram_.empty() && alpha_ > 0; }
  // alpha(p) at the mean stress magnitude |p| [MPa].
  double factor(double pressure) const;
  // c = alpha(p) (G + |p|) at the point's stress [MPa].
  double modulus(const MaterialPoint& point) const;
  // |p_cr| = alpha G / (beta - alpha) of a mode with geometric coefficient beta at the factor
  // alpha, infinite for alpha >= beta (the bound above) [MPa].
  static double criticalPressure(double alpha, double beta, double shear_modulus);

  // c K_s of point `index` into `both` (per node pair of its projection cell, both components):
  // `local` places the point's nodes in the cell's, `identity` when they are the cell's.
  void addTangent(int index, const MaterialPoint& point, const std::vector<int>& local,
                  bool identity, Eigen::MatrixXd& both) const;
  // force += c K_s du over the points (at their committed stress).
  void advance(const Eigen::VectorXd& du, const std::vector<MaterialPoint>& points);
  // The accumulated force c K_s du [N], the body's state.
  const Eigen::VectorXd& force() const { return force_; }
  void setForce(const Eigen::VectorXd& force) { force_ = force; }

 private:
  double alpha_, pressure_gain_, pressure_onset_, pressure_scale_, shear_modulus_;
  std::vector<Eigen::MatrixXd> gram_;  // per point
  Eigen::VectorXd force_;
  Eigen::MatrixX2d du_, f_;  // advance(): a point's du and force over its nodes
};

}  // namespace flexdie
