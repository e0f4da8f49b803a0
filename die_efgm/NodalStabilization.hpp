// Sub-cell stabilization of stabilized conforming nodal integration (after Puso, Chen, Zywicz &
// Elmer 2008):
//   Pi_s = 1/2 sum_L sum_s c_L w_s |(G_s - G_L) u|^2
// over each node's smoothing sub-cells s (StabilizedNodalQuadrature: G_s the sub-cell's smoothed
// gradient, G_L the node's), the full in-plane gradient on both components. It vanishes for
// linear fields, so the patch tests and the volume constraint (one per node) are untouched, and
// it stiffens the nodal-spacing modes the smoothed gradients do not see. Taken incrementally:
// K_s = c sum_s w_s (G_s - G_L)^T (G_s - G_L) per node pair into the tangent, the force c K_s du
// summed at each commit.
// The modulus c = alpha (G + |p|), p the point's mean stress: the shear modulus alone would let a
// compressive pressure well above G (the geometric stiffness -|p| grad du : grad du^T of a
// nodal-spacing rotation mode) turn the tangent indefinite. alpha is
// MeshfreeParameters::nodal_stabilization; 0 (or background cells) switches it off.
#pragma once

#include <Eigen/Dense>
#include <vector>

#include "die_efgm/MaterialPoint.hpp"
#include "die_efgm/StabilizedNodalQuadrature.hpp"

namespace flexdie {

class NodalStabilization {
 public:
  // None yet on a body of `dofs` nodal parameters; alpha and the law's shear modulus G.
  NodalStabilization(Eigen::Index dofs, double alpha, double shear_modulus);

  // The next point's sub-cells (points in order): its Gram matrix sum_s w_s D_s^T D_s,
  // D_s = G_s - G_L over the point's nodes, a reference quantity, the same every increment.
  void addPoint(const NodalIntegrationPoint& point);
  bool active() const { return !gram_.empty() && alpha_ > 0; }
  double modulus(const MaterialPoint& point) const;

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
  double alpha_, shear_modulus_;
  std::vector<Eigen::MatrixXd> gram_;  // per point
  Eigen::VectorXd force_;
};

}  // namespace flexdie
