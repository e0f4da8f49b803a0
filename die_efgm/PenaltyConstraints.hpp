// The essential conditions of the die body in penalty form (paper eq. 17, the alpha term):
//   Pi_alpha = 1/2 sum_c alpha_c oint_{side_c} (u^h_c - target_c)^2 dA,
// integrated at the side's Gauss points in the reference configuration (frictionless: only the
// component c is constrained), which adds alpha w Phi^T Phi to K and alpha w Phi^T (target - u_c)
// to the force. Reference shape values and fixed weights: their part of K is constant.
#pragma once

#include <Eigen/Dense>
#include <vector>

#include "die_efgm/MlsShapeFunctions.hpp"
#include "die_efgm/NodeCloud.hpp"

namespace flexdie {

class FixedPatternAssembler;

// u_c = target on one side.
struct PenaltyConstraint {
  DomainSide side = DomainSide::Bottom;
  int component = 0;  // 0 = u_r, 1 = u_z
  double alpha = 0;   // per unit reference area [N/mm^3]
  double target = 0;  // [mm]
  std::vector<ShapeValues> shapes;
  std::vector<Eigen::Vector2d> X;
  std::vector<double> weights;  // reference area weights [mm^2]
};

class PenaltyConstraints {
 public:
  // `gauss_order` points per cell side; the ring measure when `axisymmetric`.
  PenaltyConstraints(const NodeCloud& cloud, const MlsShapeFunctions& shapes, int gauss_order,
                     bool axisymmetric);

  // u_component = 0 on `side` with penalty alpha; returns its id.
  int add(DomainSide side, int component, double alpha);
  PenaltyConstraint& operator[](int id) { return constraints_.at(id); }
  const PenaltyConstraint& operator[](int id) const { return constraints_.at(id); }
  size_t size() const { return constraints_.size(); }

  // The force constraint `id` exerts on the body along its component [N] (full 360 degrees) at
  // the nodal parameters u.
  double reaction(int id, const Eigen::VectorXd& u) const;
  // sum_p alpha w Phi^T (target + target_increment - u_c) over all constraints.
  Eigen::VectorXd force(const std::vector<double>& target_increments,
                        const Eigen::VectorXd& u) const;
  // The supports of every constraint point (for the tangent's pattern).
  std::vector<std::vector<int>> supports() const;
  // Their part of K, alpha w Phi^T Phi, into `values` (the assembler's value array).
  void addTangent(const FixedPatternAssembler& assembler, double* values) const;

 private:
  double weightOf(const Eigen::Vector2d& X, DomainSide side) const;

  const NodeCloud& cloud_;
  const MlsShapeFunctions& shapes_;
  int gauss_order_;
  bool axisymmetric_;
  std::vector<PenaltyConstraint> constraints_;
};

}  // namespace flexdie
