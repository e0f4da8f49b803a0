#include "die_efgm/NodalStabilization.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace flexdie {

NodalStabilization::NodalStabilization(Eigen::Index dofs, const MeshfreeParameters& meshfree,
                                       double shear_modulus)
    : alpha_(meshfree.nodal_stabilization),
      pressure_gain_(meshfree.nodal_stabilization_pressure_gain),
      pressure_onset_(meshfree.nodal_stabilization_pressure_onset),
      pressure_scale_(meshfree.nodal_stabilization_pressure_scale),
      shear_modulus_(shear_modulus),
      force_(Eigen::VectorXd::Zero(dofs)) {}

void NodalStabilization::addPoint(const NodalIntegrationPoint& point) {
  const Eigen::Index n = Eigen::Index(point.shape.nodes.size());
  Eigen::MatrixXd gram = Eigen::MatrixXd::Zero(n, n);
  for (const SmoothingSubcell& sub : point.subcells)
    gram.noalias() += sub.weight * (sub.difference.transpose() * sub.difference);
  gram_.push_back(std::move(gram));
}

double NodalStabilization::factor(double pressure) const {
  if (pressure_gain_ == 0.0) return alpha_;
  const double rise = (pressure / shear_modulus_ - pressure_onset_) / pressure_scale_;
  return alpha_ + pressure_gain_ * std::clamp(rise, 0.0, 1.0);
}

double NodalStabilization::modulus(const MaterialPoint& p) const {
  const double pressure = std::abs(p.sigma.trace()) / 3.0;
  return factor(pressure) * (shear_modulus_ + pressure);
}

double NodalStabilization::criticalPressure(double alpha, double beta, double shear_modulus) {
  if (alpha >= beta) return std::numeric_limits<double>::infinity();
  return alpha * shear_modulus / (beta - alpha);
}

void NodalStabilization::addTangent(int index, const MaterialPoint& point,
                                    const std::vector<int>& local, bool identity,
                                    Eigen::MatrixXd& both) const {
  if (!active()) return;
  const double c = modulus(point);
  const Eigen::MatrixXd& gram = gram_[size_t(index)];
  if (identity) {
    both.noalias() += c * gram;
    return;
  }
  for (Eigen::Index b = 0; b < gram.cols(); ++b)
    for (Eigen::Index a = 0; a < gram.rows(); ++a) both(local[a], local[b]) += c * gram(a, b);
}

// Per point, f = c K_s^T dU over its nodes (dU: n x 2, the point's du per component), as a lazy
// product: each entry a dot product with K_s's contiguous column, no packing.
void NodalStabilization::advance(const Eigen::VectorXd& du,
                                 const std::vector<MaterialPoint>& points) {
  for (size_t q = 0; q < gram_.size() && alpha_ > 0; ++q) {
    const std::vector<int>& nodes = points[q].shape.nodes;
    const Eigen::Index n = Eigen::Index(nodes.size());
    du_.resize(n, 2);
    for (Eigen::Index b = 0; b < n; ++b) du_.row(b) = du.segment<2>(2 * nodes[size_t(b)]);
    f_.noalias() = gram_[q].transpose().lazyProduct(du_);
    const double c = modulus(points[q]);
    for (Eigen::Index a = 0; a < n; ++a)
      force_.segment<2>(2 * nodes[size_t(a)]) += c * f_.row(a).transpose();
  }
}

}  // namespace flexdie
