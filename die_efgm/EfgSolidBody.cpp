#include "die_efgm/EfgSolidBody.hpp"

#include <algorithm>

#include "base/Error.hpp"
#include "die_efgm/BackgroundCellQuadrature.hpp"
#include "die_efgm/RingMeasure.hpp"
#include "die_efgm/StabilizedNodalQuadrature.hpp"

namespace flexdie {

namespace {

std::unique_ptr<const DieMaterialLaw> present(std::unique_ptr<const DieMaterialLaw> law) {
  FLEXDIE_ASSERT(law != nullptr, "die body without a material law");
  return law;
}

}  // namespace

EfgSolidBody::EfgSolidBody(const RectangleDomain& domain, int nodes_radial, int nodes_axial,
                           const MeshfreeParameters& meshfree,
                           const CloudPerturbation& perturbation,
                           std::unique_ptr<const DieMaterialLaw> material, Kinematics kinematics)
    : kinematics_(kinematics),
      meshfree_(meshfree),
      material_(present(std::move(material))),
      cloud_(std::make_unique<NodeCloud>(domain, nodes_radial, nodes_axial, meshfree.dilation,
                                         perturbation)),
      shapes_(std::make_unique<MlsShapeFunctions>(*cloud_, meshfree)),
      weak_form_(*material_, kinematics, meshfree.volumetric_projection),
      penalties_(*cloud_, *shapes_, meshfree.gauss_order, axisymmetric()),
      stabilization_(2 * cloud_->size(), meshfree, material_->shearModulus()) {
  if (meshfree.cell_intervals < 1 || meshfree.cell_intervals > 4)
    throw UserError("die cell_intervals must lie in [1, 4]");
  addPoints(domain, nodes_radial, nodes_axial);
  cells_ = projectionCells(points_, size_t(cells_radial_) * cells_axial_);
  u_ = Eigen::VectorXd::Zero(dofCount());
}

EfgSolidBody::~EfgSolidBody() = default;

// The material points with their reference shape values: one per node, each its own projection
// domain (nodal integration: the F-bar projection is the identity), or the Gauss points of the
// background cells.
void EfgSolidBody::addPoints(const RectangleDomain& domain, int nodes_radial, int nodes_axial) {
  auto addPoint = [this](const Eigen::Vector2d& X, int cell, double area) -> MaterialPoint& {
    MaterialPoint& p = points_.emplace_back();
    p.X = X;
    p.cell = cell;
    p.weight = ringVolume(area, X(0), axisymmetric());
    return p;
  };
  if (nodalIntegration()) {
    cells_radial_ = nodes_radial;
    cells_axial_ = nodes_axial;
    const StabilizedNodalQuadrature quadrature(*cloud_, *shapes_, meshfree_.gauss_order,
                                               axisymmetric());
    for (const NodalIntegrationPoint& q : quadrature.points()) {
      addPoint(q.X, int(points_.size()), q.area).shape = q.shape;
      stabilization_.addPoint(q);
    }
    return;
  }
  cells_radial_ = std::max(1, (nodes_radial - 1) / meshfree_.cell_intervals);
  cells_axial_ = std::max(1, (nodes_axial - 1) / meshfree_.cell_intervals);
  const BackgroundCellQuadrature quadrature(domain, cells_radial_, cells_axial_,
                                            meshfree_.gauss_order);
  points_.reserve(quadrature.points().size());
  for (const QuadraturePoint& q : quadrature.points()) {
    MaterialPoint& p = addPoint(q.X, q.cell, q.area);
    p.shape = shapes_->evaluate(q.X, true, materialPointName(int(points_.size()) - 1, p));
  }
}

// The pattern from the cells' node unions and the penalty points' supports; the penalty part of
// K once (constant: reference shape values, fixed alpha and weights).
void EfgSolidBody::buildPattern() {
  std::vector<std::vector<int>> blocks;
  blocks.reserve(cells_.size());
  for (const ProjectionCell& cell : cells_) blocks.push_back(cell.nodes);
  assembler_.build(cloud_->size(), blocks, penalties_.supports());
  penalty_values_.assign(size_t(assembler_.nonZeros()), 0.0);
  penalties_.addTangent(assembler_, penalty_values_.data());
  pattern_built_ = true;
}

int EfgSolidBody::cellOfNode(int node) const {
  if (nodalIntegration()) return node;
  const RectangleDomain& d = cloud_->domain();
  const Eigen::Vector2d X = cloud_->position(node);
  const int cr =
      std::clamp(int((X(0) - d.r_min) / (d.r_max - d.r_min) * cells_radial_), 0, cells_radial_ - 1);
  const int cz =
      std::clamp(int((X(1) - d.z_min) / (d.z_max - d.z_min) * cells_axial_), 0, cells_axial_ - 1);
  return cz * cells_radial_ + cr;
}

EfgSolidBody::RecoveredStress EfgSolidBody::recoveredStress(int node) const {
  FLEXDIE_ASSERT(nodalIntegration(), "recoveredStress needs nodal integration");
  const int nr = cloud_->nodesRadial(), nz = cloud_->nodesAxial();
  const int i = node % nr, j = node / nr;
  RecoveredStress out{Eigen::Matrix3d::Zero(), Eigen::Vector2d::Zero()};
  double weight = 0;
  for (int dj = -1; dj <= 1; ++dj)
    for (int di = -1; di <= 1; ++di) {
      if (i + di < 0 || i + di >= nr || j + dj < 0 || j + dj >= nz) continue;
      const MaterialPoint& p = points_[size_t(cloud_->index(i + di, j + dj))];
      const double w = (di == 0 ? 2.0 : 1.0) * (dj == 0 ? 2.0 : 1.0);
      out.sigma += w * p.sigma;
      out.at += w * p.X;
      weight += w;
    }
  out.sigma /= weight;
  out.at /= weight;
  return out;
}

int EfgSolidBody::addPenalty(DomainSide side, int component, double factor) {
  pattern_built_ = false;
  return penalties_.add(side, component, factor * stiffnessScale() / cloud_->nominalSpacing());
}

// The cells in two fixed halves on two threads (FixedPatternAssembler), the penalty part added
// from penalty_values_.
const Eigen::SparseMatrix<double>& EfgSolidBody::assembleTangent(long increment) {
  if (!pattern_built_) buildPattern();
  return assembler_.assemble(penalty_values_, cells_.size(),
                             [&](size_t begin, size_t end, double* values) {
                               assembleCells(begin, end, values, increment);
                             });
}

// Cells [begin, end) into `values` (K's value array): the weak form's parts, the stabilization
// joining the in-plane part per node pair.
void EfgSolidBody::assembleCells(size_t begin, size_t end, double* values, long increment) const {
  UpdatedLagrangianWeakForm::Workspace work;
  Eigen::MatrixXd Kcell, both, hoop;
  for (size_t c = begin; c < end; ++c) {
    const ProjectionCell& cell = cells_[c];
    weak_form_.cellTangent(cell, points_, increment, work, Kcell, both, hoop);
    for (size_t q = 0; q < cell.points.size(); ++q)
      stabilization_.addTangent(cell.points[q], points_[cell.points[q]], cell.local[q],
                                cell.local_is_identity[q], both);
    UpdatedLagrangianWeakForm::addNodePairParts(both, hoop, Kcell);
    assembler_.scatterBlock(c, Kcell, values);
  }
}

Eigen::VectorXd EfgSolidBody::internalForce() const {
  Eigen::VectorXd f = stabilization_.force();
  UpdatedLagrangianWeakForm::Workspace work;
  for (const ProjectionCell& cell : cells_) weak_form_.addCellForce(cell, points_, work, f);
  return f;
}

Eigen::VectorXd EfgSolidBody::sideTraction(DomainSide side, const Eigen::Vector2d& traction) const {
  Eigen::VectorXd f = Eigen::VectorXd::Zero(dofCount());
  for (const QuadraturePoint& q :
       BackgroundCellQuadrature::sidePoints(*cloud_, side, std::max(2, meshfree_.gauss_order))) {
    const ShapeValues s = shapes_->evaluate(q.X, false, "die traction point");
    const double w = ringVolume(q.area, q.X(0), axisymmetric());
    for (size_t a = 0; a < s.nodes.size(); ++a)
      f.segment<2>(2 * s.nodes[a]) += w * s.phi(a) * traction;
  }
  return f;
}

Eigen::SparseMatrix<double> EfgSolidBody::displacementMap(
    const std::vector<ShapeValues>& shapes) const {
  std::vector<Eigen::Triplet<double>> triplets;
  for (size_t p = 0; p < shapes.size(); ++p)
    for (size_t a = 0; a < shapes[p].nodes.size(); ++a)
      for (int c = 0; c < 2; ++c)
        triplets.emplace_back(int(2 * p + c), 2 * shapes[p].nodes[a] + c, shapes[p].phi(a));
  Eigen::SparseMatrix<double> G(2 * Eigen::Index(shapes.size()), dofCount());
  G.setFromTriplets(triplets.begin(), triplets.end());
  return G;
}

StrainIncrementMeasure EfgSolidBody::measureIncrement(const Eigen::VectorXd& du,
                                                      bool cell_mean) const {
  StrainIncrementMeasure measure;
  UpdatedLagrangianWeakForm::Workspace work;
  for (const ProjectionCell& cell : cells_)
    weak_form_.advanceCell(cell, points_, du, nullptr, cell_mean, work, measure);
  return measure;
}

// The stabilization force advances at the committed stress, before the points take the new one.
void EfgSolidBody::commitIncrement(const Eigen::VectorXd& du, long increment) {
  FLEXDIE_ASSERT(du.size() == dofCount(), "nodal increment of the wrong size");
  StrainIncrementMeasure measure;
  std::vector<UpdatedLagrangianWeakForm::AdvancedPoint> updated(points_.size());
  UpdatedLagrangianWeakForm::Workspace work;
  for (const ProjectionCell& cell : cells_)
    weak_form_.advanceCell(cell, points_, du, &updated, false, work, measure);
  for (size_t q = 0; q < updated.size(); ++q) {
    if (!(updated[q].F.determinant() > 0) || !updated[q].sigma.allFinite())
      throw NumericalBreakdown("die: " + materialPointName(int(q), points_[q]) +
                               (updated[q].F.determinant() > 0 ? " got a non-finite stress"
                                                               : " turned inside out (J <= 0)") +
                               " in increment " + std::to_string(increment));
  }
  stabilization_.advance(du, points_);
  for (size_t q = 0; q < updated.size(); ++q) {
    points_[q].F = updated[q].F;
    points_[q].sigma = updated[q].sigma;
    points_[q].equivalent_strain = updated[q].equivalent_strain;
  }
  u_ += du;
}

EfgSolidBody::State EfgSolidBody::state() const {
  State s{u_, stabilization_.force(), {}, {}, {}};
  for (const MaterialPoint& p : points_) {
    s.F.push_back(p.F);
    s.sigma.push_back(p.sigma);
    s.equivalent_strain.push_back(p.equivalent_strain);
  }
  return s;
}

void EfgSolidBody::restore(const State& s) {
  FLEXDIE_ASSERT(s.F.size() == points_.size() && s.u.size() == u_.size(), "state of another body");
  u_ = s.u;
  stabilization_.setForce(s.stabilization_force);
  for (size_t q = 0; q < points_.size(); ++q) {
    points_[q].F = s.F[q];
    points_[q].sigma = s.sigma[q];
    points_[q].equivalent_strain = s.equivalent_strain[q];
  }
}

// The small strain of the total nodal parameters at X (shape values there).
Eigen::Matrix3d EfgSolidBody::smallStrain(const ShapeValues& s, const Eigen::Vector2d& X) const {
  Eigen::Matrix3d e = Eigen::Matrix3d::Zero();
  Eigen::Matrix2d grad = Eigen::Matrix2d::Zero();
  double ur = 0;
  for (size_t a = 0; a < s.nodes.size(); ++a) {
    const Eigen::Vector2d ua = u_.segment<2>(2 * s.nodes[a]);
    grad += ua * Eigen::RowVector2d(s.dphi_dr(a), s.dphi_dz(a));
    ur += s.phi(a) * ua(0);
  }
  e.topLeftCorner<2, 2>() = 0.5 * (grad + grad.transpose());
  if (axisymmetric()) e(2, 2) = ur / X(0);
  return e;
}

Eigen::Matrix3d EfgSolidBody::smallStrainAt(const Eigen::Vector2d& X, int cell) const {
  FLEXDIE_ASSERT(!nodalIntegration(),
                 "smallStrainAt projects onto background cells; with nodal integration use the "
                 "points' own strains");
  Eigen::Matrix3d e = smallStrain(shapes_->evaluate(X, true, "die strain point"), X);
  if (!meshfree_.volumetric_projection) return e;
  double theta = 0, volume = 0;
  for (int q : cells_.at(cell).points) {
    theta += points_[q].weight * smallStrain(points_[q].shape, points_[q].X).trace();
    volume += points_[q].weight;
  }
  return e + (theta / volume - e.trace()) / 3.0 * Eigen::Matrix3d::Identity();
}

}  // namespace flexdie
