// Moving-least-squares shape functions (paper section 2.2, eqs. 2-7):
//   u^h(x) = p^T(x) A^{-1}(x) C(x) u = Phi(x) u,   A = P^T W P,   C = P^T W,
// with a linear basis p = [1, r, z] (eq. 3) or a quadratic one (eq. 4), and a weight
// w_I(x) = w(|x - x_I| / rho_I) that is a cubic or quartic spline of compact support rho_I.
//
// The basis is shifted to the evaluation point and scaled by the largest support radius of its
// neighbours, p_I = p((x_I - x) / L), so A is O(1) and its condition number is meaningful: it is
// checked at every evaluation, and a moment matrix that is singular or has cond(A) above
// MeshfreeParameters::moment_condition_limit stops the run (NumericalBreakdown) naming the point,
// its neighbour count and the increment. Derivatives follow Belytschko, Lu & Gu (1994):
//   gamma = A^{-1} p(x),  gamma_k = A^{-1} (p_k - A_k gamma),
//   Phi_I = gamma^T p_I w_I,  Phi_I,k = gamma_k^T p_I w_I + gamma^T p_I w_I,k.
#pragma once

#include <Eigen/Dense>
#include <string>
#include <vector>

#include "base/DieParameters.hpp"
#include "die_efgm/CellGridNeighbourSearch.hpp"
#include "die_efgm/NodeCloud.hpp"

namespace flexdie {

// Shape function values (and derivatives d/dr, d/dz) of the nodes covering one point.
struct ShapeValues {
  std::vector<int> nodes;  // ascending
  Eigen::VectorXd phi;
  Eigen::VectorXd dphi_dr;
  Eigen::VectorXd dphi_dz;
};

// u^h = sum_I Phi_I u_I at the point of `s`, from the nodal parameters u (2 per node: u_r, u_z).
inline Eigen::Vector2d approximate(const ShapeValues& s, const Eigen::VectorXd& u) {
  Eigen::Vector2d value = Eigen::Vector2d::Zero();
  for (size_t a = 0; a < s.nodes.size(); ++a) value += s.phi(a) * u.segment<2>(2 * s.nodes[a]);
  return value;
}

// The spline weight w(s) of normalised distance s = |x - x_I| / rho_I in [0, 1], and dw/ds.
double mlsWeight(MlsWeight weight, double s, double* derivative);

class MlsShapeFunctions {
 public:
  MlsShapeFunctions(const NodeCloud& cloud, const MeshfreeParameters& parameters);

  // `where` names the point in diagnostics (e.g. "quadrature point 17 (cell 4)"); `increment`
  // is the increment being computed (0 while the model is built).
  ShapeValues evaluate(const Eigen::Vector2d& x, bool with_derivatives, const std::string& where,
                       long increment = 0) const;

  int basisSize() const { return basis_ == MlsBasis::Linear ? 3 : 6; }
  const NodeCloud& cloud() const { return cloud_; }

 private:
  void basis(const Eigen::Vector2d& xi, Eigen::VectorXd& p) const;

  const NodeCloud& cloud_;
  MlsBasis basis_;
  MlsWeight weight_;
  double condition_limit_;
  CellGridNeighbourSearch search_;
};

}  // namespace flexdie
