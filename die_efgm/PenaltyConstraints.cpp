#include "die_efgm/PenaltyConstraints.hpp"

#include <algorithm>
#include <numbers>

#include "base/Error.hpp"
#include "die_efgm/BackgroundCellQuadrature.hpp"
#include "die_efgm/FixedPatternAssembler.hpp"

namespace flexdie {

PenaltyConstraints::PenaltyConstraints(const NodeCloud& cloud, const MlsShapeFunctions& shapes,
                                       int gauss_order, bool axisymmetric)
    : cloud_(cloud), shapes_(shapes), gauss_order_(gauss_order), axisymmetric_(axisymmetric) {}

double PenaltyConstraints::weightOf(const Eigen::Vector2d& X, DomainSide side) const {
  if (!axisymmetric_) return 1.0;
  // On the symmetry axis the ring measure 2 pi r vanishes; the axis condition is weighted by
  // the ring of a quarter nodal spacing instead (a penalty scale, not a physical force).
  const double r =
      side == DomainSide::Inner ? std::max(X(0), 0.25 * cloud_.nominalSpacing()) : X(0);
  return 2.0 * std::numbers::pi * r;
}

int PenaltyConstraints::add(DomainSide side, int component, double alpha) {
  FLEXDIE_ASSERT(component == 0 || component == 1, "penalty component must be 0 or 1");
  PenaltyConstraint c;
  c.side = side;
  c.component = component;
  c.alpha = alpha;
  for (const QuadraturePoint& q :
       BackgroundCellQuadrature::sidePoints(cloud_, side, gauss_order_)) {
    c.X.push_back(q.X);
    c.weights.push_back(q.area * weightOf(q.X, side));
    c.shapes.push_back(shapes_.evaluate(q.X, false, "die boundary point"));
  }
  constraints_.push_back(std::move(c));
  return int(constraints_.size()) - 1;
}

double PenaltyConstraints::reaction(int id, const Eigen::VectorXd& u) const {
  const PenaltyConstraint& c = constraints_.at(id);
  double force = 0;
  for (size_t p = 0; p < c.shapes.size(); ++p)
    force += c.alpha * c.weights[p] * (c.target - approximate(c.shapes[p], u)(c.component));
  return force;
}

Eigen::VectorXd PenaltyConstraints::force(const std::vector<double>& target_increments,
                                          const Eigen::VectorXd& u) const {
  Eigen::VectorXd f = Eigen::VectorXd::Zero(u.size());
  for (size_t id = 0; id < constraints_.size(); ++id) {
    const PenaltyConstraint& c = constraints_[id];
    const double target = c.target + (id < target_increments.size() ? target_increments[id] : 0);
    for (size_t p = 0; p < c.shapes.size(); ++p) {
      const double gap = target - approximate(c.shapes[p], u)(c.component);
      for (size_t a = 0; a < c.shapes[p].nodes.size(); ++a)
        f(2 * c.shapes[p].nodes[a] + c.component) +=
            c.alpha * c.weights[p] * c.shapes[p].phi(a) * gap;
    }
  }
  return f;
}

std::vector<std::vector<int>> PenaltyConstraints::supports() const {
  std::vector<std::vector<int>> supports;
  for (const PenaltyConstraint& c : constraints_)
    for (const ShapeValues& s : c.shapes) supports.push_back(s.nodes);
  return supports;
}

void PenaltyConstraints::addTangent(const FixedPatternAssembler& assembler, double* values) const {
  for (const PenaltyConstraint& c : constraints_) {
    for (size_t p = 0; p < c.shapes.size(); ++p) {
      const ShapeValues& s = c.shapes[p];
      const int n = int(s.nodes.size());
      std::vector<int> dofs(2 * n);
      Eigen::MatrixXd block = Eigen::MatrixXd::Zero(2 * n, 2 * n);
      for (int a = 0; a < n; ++a) {
        dofs[2 * a] = 2 * s.nodes[a];
        dofs[2 * a + 1] = 2 * s.nodes[a] + 1;
        for (int b = 0; b < n; ++b)
          block(2 * a + c.component, 2 * b + c.component) =
              c.alpha * c.weights[p] * s.phi(a) * s.phi(b);
      }
      assembler.scatterAdd(dofs, block, values);
    }
  }
}

}  // namespace flexdie
