#include "die_efgm/AxisymmetricEfgBody.hpp"

#include <algorithm>
#include <cmath>
#include <functional>
#include <future>
#include <numbers>
#include <sstream>

#include "base/Error.hpp"
#include "die_efgm/AxisymmetricVoigt.hpp"
#include "die_efgm/RingMeasure.hpp"
#include "die_efgm/StabilizedNodalQuadrature.hpp"

namespace flexdie {

// A background cell: the union of its points' neighbour nodes (ascending) and, per point, where
// each of the point's nodes sits in that union.
struct AxisymmetricEfgBody::Cell {
  std::vector<int> nodes;
  std::vector<int> dofs;
  std::vector<int> points;
  std::vector<std::vector<int>> local;
  std::vector<char> local_is_identity;  // per point: its nodes are the cell's, in order
  // Where the cell's entries go in K's value array (buildPattern): entry (2a, 2b) of node pair
  // (a, b) at positions[b * nodes + a], (2a + 1, 2b) right after it, and column 2b + 1's two
  // entries column_length[b] further on (the two columns of a node share their row pattern).
  std::vector<int> positions;
  std::vector<int> column_length;
};

// A material point at the committed state: current gradients d Phi/dx (2 x n), current radius
// r and current volume weight dv.
struct AxisymmetricEfgBody::PointKinematics {
  Eigen::Matrix2Xd grad;
  double radius = 0;
  double volume = 0;
};

namespace {

constexpr double kTwoPi = 2.0 * std::numbers::pi;

// work(half, begin, end) on the two fixed halves [0, n/2) and [n/2, n) of the cells, the second
// on its own thread; results are combined by the caller in a fixed order, so they do not depend
// on the machine. An exception of either half reaches the caller (the future joins first).
void onTwoHalves(size_t n, const std::function<void(int, size_t, size_t)>& work) {
  const size_t half = n / 2;
  std::future<void> second = std::async(std::launch::async, [&] { work(1, half, n); });
  work(0, 0, half);
  second.get();
}

std::string pointName(int q, const MaterialPoint& p) {
  std::ostringstream s;
  s << "die material point " << q << " (cell " << p.cell << ", reference (r, z) = (" << p.X(0)
    << ", " << p.X(1) << "))";
  return s.str();
}

}  // namespace

AxisymmetricEfgBody::AxisymmetricEfgBody(const RectangleDomain& domain, int nodes_radial,
                                         int nodes_axial, const MeshfreeParameters& meshfree,
                                         const CloudPerturbation& perturbation,
                                         std::unique_ptr<const DieMaterialLaw> material,
                                         Kinematics kinematics)
    : kinematics_(kinematics), meshfree_(meshfree), material_(std::move(material)) {
  FLEXDIE_ASSERT(material_, "die body without a material law");
  cloud_ = std::make_unique<NodeCloud>(domain, nodes_radial, nodes_axial, meshfree.dilation,
                                       perturbation);
  shapes_ = std::make_unique<MlsShapeFunctions>(*cloud_, meshfree);
  if (meshfree.cell_intervals < 1 || meshfree.cell_intervals > 4)
    throw UserError("die cell_intervals must lie in [1, 4]");
  auto addPoint = [this](const Eigen::Vector2d& X, int cell, double area) -> MaterialPoint& {
    MaterialPoint& p = points_.emplace_back();
    p.X = X;
    p.cell = cell;
    p.weight = ringVolume(area, X(0), axisymmetric());
    return p;
  };
  if (nodalIntegration()) {
    // One point per node, each its own projection domain (the F-bar projection is the identity).
    cells_radial_ = nodes_radial;
    cells_axial_ = nodes_axial;
    const StabilizedNodalQuadrature quadrature(*cloud_, *shapes_, meshfree.gauss_order,
                                               axisymmetric());
    for (const NodalIntegrationPoint& q : quadrature.points()) {
      addPoint(q.X, int(points_.size()), q.area).shape = q.shape;
      // sum_s w_s (G_s - G_L)^T (G_s - G_L): reference quantities, the same every increment.
      const Eigen::Index n = Eigen::Index(q.shape.nodes.size());
      Eigen::MatrixXd gram = Eigen::MatrixXd::Zero(n, n);
      for (const SmoothingSubcell& sub : q.subcells)
        gram.noalias() += sub.weight * (sub.difference.transpose() * sub.difference);
      stabilization_gram_.push_back(std::move(gram));
    }
  } else {
    cells_radial_ = std::max(1, (nodes_radial - 1) / meshfree.cell_intervals);
    cells_axial_ = std::max(1, (nodes_axial - 1) / meshfree.cell_intervals);
    const BackgroundCellQuadrature quadrature(domain, cells_radial_, cells_axial_,
                                              meshfree.gauss_order);
    points_.reserve(quadrature.points().size());
    for (const QuadraturePoint& q : quadrature.points()) {
      MaterialPoint& p = addPoint(q.X, q.cell, q.area);
      p.shape = shapes_->evaluate(q.X, true, pointName(int(points_.size()) - 1, p));
    }
  }
  cells_.resize(size_t(cells_radial_) * cells_axial_);
  buildCells();
  u_ = Eigen::VectorXd::Zero(dofCount());
  stabilization_force_ = Eigen::VectorXd::Zero(dofCount());
}

AxisymmetricEfgBody::~AxisymmetricEfgBody() = default;

// The P-wave modulus M = K + 4 G / 3: the stiffness of the die against confined compression,
// the largest of its moduli (for nu -> 0.5 it is the bulk modulus, not E).
double AxisymmetricEfgBody::stiffnessScale() const {
  return material_->pWaveModulus();
}

void AxisymmetricEfgBody::buildCells() {
  for (size_t q = 0; q < points_.size(); ++q) cells_[points_[q].cell].points.push_back(int(q));
  for (Cell& cell : cells_) {
    for (int q : cell.points)
      cell.nodes.insert(cell.nodes.end(), points_[q].shape.nodes.begin(),
                        points_[q].shape.nodes.end());
    std::sort(cell.nodes.begin(), cell.nodes.end());
    cell.nodes.erase(std::unique(cell.nodes.begin(), cell.nodes.end()), cell.nodes.end());
    for (int node : cell.nodes) {
      cell.dofs.push_back(2 * node);
      cell.dofs.push_back(2 * node + 1);
    }
    for (int q : cell.points) {
      std::vector<int> local;
      for (int node : points_[q].shape.nodes)
        local.push_back(
            int(std::lower_bound(cell.nodes.begin(), cell.nodes.end(), node) - cell.nodes.begin()));
      bool identity = local.size() == cell.nodes.size();
      for (size_t a = 0; identity && a < local.size(); ++a) identity = local[a] == int(a);
      cell.local_is_identity.push_back(identity);
      cell.local.push_back(std::move(local));
    }
  }
}

// Node adjacency from the cell unions and the penalty points, expanded to 2 DOFs per node.
void AxisymmetricEfgBody::buildPattern() {
  const int n = cloud_->size();
  std::vector<std::vector<int>> adjacency(n);
  auto couple = [&adjacency](const std::vector<int>& nodes) {
    for (int a : nodes) adjacency[a].insert(adjacency[a].end(), nodes.begin(), nodes.end());
  };
  for (const Cell& cell : cells_) couple(cell.nodes);
  for (const PenaltyConstraint& c : penalties_)
    for (const ShapeValues& s : c.shapes) couple(s.nodes);
  K_ = Eigen::SparseMatrix<double>(dofCount(), dofCount());
  size_t nonzeros = 0;
  for (auto& list : adjacency) {
    std::sort(list.begin(), list.end());
    list.erase(std::unique(list.begin(), list.end()), list.end());
    nonzeros += 4 * list.size();
  }
  K_.reserve(Eigen::Index(nonzeros));
  for (int node = 0; node < n; ++node) {
    for (int c = 0; c < 2; ++c) {
      K_.startVec(2 * node + c);
      for (int other : adjacency[node]) {
        K_.insertBack(2 * other, 2 * node + c) = 0.0;
        K_.insertBack(2 * other + 1, 2 * node + c) = 0.0;
      }
    }
  }
  K_.finalize();
  K_.makeCompressed();
  const int* outer = K_.outerIndexPtr();
  const int* rows = K_.innerIndexPtr();
  for (Cell& cell : cells_) {
    const size_t nc = cell.nodes.size();
    cell.positions.resize(nc * nc);
    cell.column_length.resize(nc);
    for (size_t b = 0; b < nc; ++b) {
      const int column = 2 * cell.nodes[b];
      cell.column_length[b] = outer[column + 1] - outer[column];
      for (size_t a = 0; a < nc; ++a) {
        const int* row =
            std::lower_bound(rows + outer[column], rows + outer[column + 1], 2 * cell.nodes[a]);
        FLEXDIE_ASSERT(*row == 2 * cell.nodes[a] && row[1] == 2 * cell.nodes[a] + 1,
                       "die: a cell's node pair is missing from the stiffness pattern");
        cell.positions[b * nc + a] = int(row - rows);
      }
    }
  }
  // The penalty part of K (constant: reference shape values, fixed alpha and weights).
  penalty_values_.assign(size_t(K_.nonZeros()), 0.0);
  for (const PenaltyConstraint& c : penalties_) {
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
      scatterAdd(dofs, block, penalty_values_.data());
    }
  }
  pattern_built_ = true;
}

int AxisymmetricEfgBody::cellOfNode(int node) const {
  if (nodalIntegration()) return node;
  const RectangleDomain& d = cloud_->domain();
  const Eigen::Vector2d X = cloud_->position(node);
  const int cr =
      std::clamp(int((X(0) - d.r_min) / (d.r_max - d.r_min) * cells_radial_), 0, cells_radial_ - 1);
  const int cz =
      std::clamp(int((X(1) - d.z_min) / (d.z_max - d.z_min) * cells_axial_), 0, cells_axial_ - 1);
  return cz * cells_radial_ + cr;
}

AxisymmetricEfgBody::RecoveredStress AxisymmetricEfgBody::recoveredStress(int node) const {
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

double AxisymmetricEfgBody::weightOf(const Eigen::Vector2d& X, DomainSide side) const {
  if (!axisymmetric()) return 1.0;
  // On the symmetry axis the ring measure 2 pi r vanishes; the axis condition is weighted by
  // the ring of a quarter nodal spacing instead (a penalty scale, not a physical force).
  const double r =
      side == DomainSide::Inner ? std::max(X(0), 0.25 * cloud_->nominalSpacing()) : X(0);
  return kTwoPi * r;
}

int AxisymmetricEfgBody::addPenalty(DomainSide side, int component, double factor) {
  FLEXDIE_ASSERT(component == 0 || component == 1, "penalty component must be 0 or 1");
  PenaltyConstraint c;
  c.side = side;
  c.component = component;
  c.alpha = factor * stiffnessScale() / cloud_->nominalSpacing();
  for (const QuadraturePoint& q :
       BackgroundCellQuadrature::sidePoints(*cloud_, side, meshfree_.gauss_order)) {
    c.X.push_back(q.X);
    c.weights.push_back(q.area * weightOf(q.X, side));
    c.shapes.push_back(shapes_->evaluate(q.X, false, "die boundary point"));
  }
  penalties_.push_back(std::move(c));
  pattern_built_ = false;
  return int(penalties_.size()) - 1;
}

double AxisymmetricEfgBody::penaltyReaction(int id) const {
  const PenaltyConstraint& c = penalties_.at(id);
  double force = 0;
  for (size_t p = 0; p < c.shapes.size(); ++p)
    force += c.alpha * c.weights[p] * (c.target - displacementAt(c.shapes[p])(c.component));
  return force;
}

void AxisymmetricEfgBody::kinematics(const MaterialPoint& p, PointKinematics& k) const {
  const Eigen::Matrix2d Finv_t = p.F.topLeftCorner<2, 2>().inverse().transpose();
  const int n = int(p.shape.nodes.size());
  k.grad.resize(2, n);
  for (int a = 0; a < n; ++a)
    k.grad.col(a) = Finv_t * Eigen::Vector2d(p.shape.dphi_dr(a), p.shape.dphi_dz(a));
  k.radius = axisymmetric() ? p.X(0) * p.F(2, 2) : 1.0;
  k.volume = p.weight * p.F.determinant();
}

void AxisymmetricEfgBody::strainOperator(const Cell& cell, int q, const PointKinematics& k,
                                         Eigen::MatrixXd& B) const {
  const MaterialPoint& p = points_[cell.points[q]];
  B.setZero(4, 2 * cell.nodes.size());
  for (size_t a = 0; a < p.shape.nodes.size(); ++a) {
    const int c = 2 * cell.local[q][a];
    B(0, c) = k.grad(0, a);
    B(1, c + 1) = k.grad(1, a);
    B(3, c) = k.grad(1, a);
    B(3, c + 1) = k.grad(0, a);
    if (axisymmetric()) B(2, c) = p.shape.phi(a) / k.radius;
  }
}

double AxisymmetricEfgBody::cellJacobian(const Cell& cell) const {
  double volume = 0, reference = 0;
  for (int q : cell.points) {
    volume += points_[q].weight * points_[q].F.determinant();
    reference += points_[q].weight;
  }
  return volume / reference;
}

Eigen::Matrix4d AxisymmetricEfgBody::materialTangent(const MaterialPoint& p,
                                                     double cell_jacobian) const {
  Eigen::Matrix3d F = p.F;
  if (meshfree_.volumetric_projection) F *= std::cbrt(cell_jacobian / F.determinant());
  return material_->spatialTangent(p.sigma, F);
}

void AxisymmetricEfgBody::scatterAdd(const std::vector<int>& dofs, const Eigen::MatrixXd& block,
                                     double* values) const {
  const int* outer = K_.outerIndexPtr();
  const int* rows = K_.innerIndexPtr();
  for (size_t b = 0; b < dofs.size(); ++b) {
    int position = outer[dofs[b]];
    for (size_t a = 0; a < dofs.size(); ++a) {
      while (rows[position] < dofs[a]) ++position;
      values[position] += block(a, b);
    }
  }
}

void AxisymmetricEfgBody::scatterCell(const Cell& cell, const Eigen::MatrixXd& Kcell,
                                      double* values) const {
  const Eigen::Index nc = Eigen::Index(cell.nodes.size());
  for (Eigen::Index b = 0; b < nc; ++b) {
    const int* position = cell.positions.data() + b * nc;
    const int next = cell.column_length[size_t(b)];
    for (Eigen::Index a = 0; a < nc; ++a) {
      double* v = values + position[a];
      v[0] += Kcell(2 * a, 2 * b);
      v[1] += Kcell(2 * a + 1, 2 * b);
      v[next] += Kcell(2 * a, 2 * b + 1);
      v[next + 1] += Kcell(2 * a + 1, 2 * b + 1);
    }
  }
}

// Geometric stiffness of point q: grad(du)^T sigma grad(du) in plane (both components, into
// `both` per node pair) and sigma_tt u_r^2 / r^2 in hoop (into `hoop`, u_r only).
void AxisymmetricEfgBody::addGeometricStiffness(const Cell& cell, int q, const PointKinematics& k,
                                                Eigen::MatrixXd& both,
                                                Eigen::MatrixXd& hoop) const {
  const MaterialPoint& p = points_[cell.points[q]];
  const Eigen::Matrix2d s = k.volume * p.sigma.topLeftCorner<2, 2>();
  const Eigen::Matrix2Xd sg = s * k.grad;
  const double h = axisymmetric() ? k.volume * p.sigma(2, 2) / (k.radius * k.radius) : 0.0;
  const std::vector<int>& local = cell.local[q];
  const Eigen::Index n = Eigen::Index(local.size());
  if (cell.local_is_identity[size_t(q)]) {  // the point's nodes are the cell's (nodal integration)
    both.noalias() += k.grad.transpose() * sg;
    if (h != 0.0) hoop.noalias() += h * (p.shape.phi * p.shape.phi.transpose());
    return;
  }
  const Eigen::MatrixXd gs = k.grad.transpose() * sg;
  for (Eigen::Index b = 0; b < n; ++b)
    for (Eigen::Index a = 0; a < n; ++a) {
      both(local[a], local[b]) += gs(a, b);
      hoop(local[a], local[b]) += h * p.shape.phi(a) * p.shape.phi(b);
    }
}

// Modulus of the nodal-integration stabilization: alpha (G + |p|), p the point's mean stress. The
// shear modulus alone would let a compressive pressure well above G (the geometric stiffness
// -|p| grad du : grad du^T of a nodal-spacing rotation mode) turn the tangent indefinite.
double AxisymmetricEfgBody::stabilizationModulus(const MaterialPoint& p) const {
  return meshfree_.nodal_stabilization *
         (material_->shearModulus() + std::abs(p.sigma.trace()) / 3.0);
}

// Sub-cell stabilization of nodal integration (after Puso, Chen, Zywicz & Elmer 2008):
//   Pi_s = 1/2 sum_L sum_s c_L w_s |(G_s - G_L) u|^2  (the full in-plane gradient, both
// components), zero for linear fields, so the patch tests and the volume constraint (one per
// node) are untouched. Taken incrementally: K_s here, the force c K_s du summed at commit.
void AxisymmetricEfgBody::addStabilization(const Cell& cell, int q, Eigen::MatrixXd& both) const {
  const int index = cell.points[q];
  if (!nodalIntegration() || !(meshfree_.nodal_stabilization > 0)) return;
  const double c = stabilizationModulus(points_[index]);
  const Eigen::MatrixXd& gram = stabilization_gram_[size_t(index)];
  const std::vector<int>& local = cell.local[q];
  if (cell.local_is_identity[size_t(q)]) {
    both.noalias() += c * gram;
    return;
  }
  for (Eigen::Index b = 0; b < gram.cols(); ++b)
    for (Eigen::Index a = 0; a < gram.rows(); ++a) both(local[a], local[b]) += c * gram(a, b);
}

// The cells in two fixed halves on two threads, each into its own value array, summed in a fixed
// order: the same K on any machine (docs/performance.md, "Design choices").
// The penalty part, constant (reference shape values), is added from penalty_values_.
const Eigen::SparseMatrix<double>& AxisymmetricEfgBody::assembleTangent(long increment) {
  if (!pattern_built_) buildPattern();
  second_half_values_.assign(size_t(K_.nonZeros()), 0.0);
  double* values = K_.valuePtr();
  std::copy(penalty_values_.begin(), penalty_values_.end(), values);
  onTwoHalves(cells_.size(), [&](int half, size_t begin, size_t end) {
    assembleCells(begin, end, half == 0 ? values : second_half_values_.data(), increment);
  });
  for (size_t i = 0; i < second_half_values_.size(); ++i) values[i] += second_half_values_[i];
  return K_;
}

// Cells [begin, end) into `values` (K's value array).
void AxisymmetricEfgBody::assembleCells(size_t begin, size_t end, double* values,
                                        long increment) const {
  std::vector<PointKinematics> k;
  Eigen::MatrixXd B, Bstack, CB, Kcell, both, hoop;
  for (size_t c = begin; c < end; ++c) {
    const Cell& cell = cells_[c];
    const int nq = int(cell.points.size()), nd = int(cell.dofs.size());
    k.resize(nq);
    Bstack.setZero(4 * nq, nd);
    Eigen::VectorXd bbar = Eigen::VectorXd::Zero(nd);
    double volume = 0;
    for (int q = 0; q < nq; ++q) {
      const MaterialPoint& p = points_[cell.points[q]];
      kinematics(p, k[q]);
      if (!(k[q].volume > 0))
        throw NumericalBreakdown("die: non-positive Jacobian at " + pointName(cell.points[q], p) +
                                 ", increment " + std::to_string(increment));
      strainOperator(cell, q, k[q], B);
      Bstack.middleRows(4 * q, 4) = B;
      bbar += k[q].volume * (B.row(0) + B.row(1) + B.row(2)).transpose();
      volume += k[q].volume;
    }
    bbar /= volume;
    const double jacobian = cellJacobian(cell);
    CB.resize(4 * nq, nd);
    for (int q = 0; q < nq; ++q) {
      auto Bq = Bstack.middleRows(4 * q, 4);
      if (meshfree_.volumetric_projection) {
        const Eigen::RowVectorXd correction =
            (bbar.transpose() - (Bq.row(0) + Bq.row(1) + Bq.row(2))) / 3.0;
        for (int row = 0; row < 3; ++row) Bq.row(row) += correction;
      }
      CB.middleRows(4 * q, 4) =
          k[q].volume * materialTangent(points_[cell.points[q]], jacobian) * Bq;
    }
    Kcell.noalias() = Bstack.transpose() * CB;
    // The parts that act alike on u_r and u_z (geometric in plane, stabilization) per node pair,
    // and the hoop part on u_r alone.
    const Eigen::Index nc = Eigen::Index(cell.nodes.size());
    both.setZero(nc, nc);
    hoop.setZero(nc, nc);
    for (int q = 0; q < nq; ++q) {
      addGeometricStiffness(cell, q, k[q], both, hoop);
      addStabilization(cell, q, both);
    }
    for (Eigen::Index b = 0; b < nc; ++b)
      for (Eigen::Index a = 0; a < nc; ++a) {
        Kcell(2 * a, 2 * b) += both(a, b) + hoop(a, b);
        Kcell(2 * a + 1, 2 * b + 1) += both(a, b);
      }
    scatterCell(cell, Kcell, values);
  }
}

// f = sum_q Bbar^T s dv = sum_q [B^T s + (bbar - b) tr(s)/3] dv, bbar the cell mean of b.
Eigen::VectorXd AxisymmetricEfgBody::internalForce() const {
  Eigen::VectorXd f = Eigen::VectorXd::Zero(dofCount());
  PointKinematics k;
  Eigen::MatrixXd B;
  for (const Cell& cell : cells_) {
    const int nd = int(cell.dofs.size());
    Eigen::VectorXd fcell = Eigen::VectorXd::Zero(nd), bbar = Eigen::VectorXd::Zero(nd);
    double volume = 0, pressure_volume = 0;
    for (int q = 0; q < int(cell.points.size()); ++q) {
      const MaterialPoint& p = points_[cell.points[q]];
      kinematics(p, k);
      strainOperator(cell, q, k, B);
      const Eigen::VectorXd b = (B.row(0) + B.row(1) + B.row(2)).transpose();
      fcell += k.volume * (B.transpose() * voigt::fromTensor(p.sigma));
      if (meshfree_.volumetric_projection) fcell -= k.volume * p.sigma.trace() / 3.0 * b;
      bbar += k.volume * b;
      volume += k.volume;
      pressure_volume += k.volume * p.sigma.trace() / 3.0;
    }
    if (meshfree_.volumetric_projection) fcell += bbar * (pressure_volume / volume);
    for (int a = 0; a < nd; ++a) f(cell.dofs[a]) += fcell(a);
  }
  return f + stabilization_force_;
}

Eigen::VectorXd AxisymmetricEfgBody::penaltyForce(
    const std::vector<double>& target_increments) const {
  Eigen::VectorXd f = Eigen::VectorXd::Zero(dofCount());
  for (size_t id = 0; id < penalties_.size(); ++id) {
    const PenaltyConstraint& c = penalties_[id];
    const double target = c.target + (id < target_increments.size() ? target_increments[id] : 0);
    for (size_t p = 0; p < c.shapes.size(); ++p) {
      const double gap = target - displacementAt(c.shapes[p])(c.component);
      for (size_t a = 0; a < c.shapes[p].nodes.size(); ++a)
        f(2 * c.shapes[p].nodes[a] + c.component) +=
            c.alpha * c.weights[p] * c.shapes[p].phi(a) * gap;
    }
  }
  return f;
}

Eigen::VectorXd AxisymmetricEfgBody::sideTraction(DomainSide side,
                                                  const Eigen::Vector2d& traction) const {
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

Eigen::Vector2d AxisymmetricEfgBody::displacementAt(const ShapeValues& s) const {
  Eigen::Vector2d u = Eigen::Vector2d::Zero();
  for (size_t a = 0; a < s.nodes.size(); ++a) u += s.phi(a) * u_.segment<2>(2 * s.nodes[a]);
  return u;
}

Eigen::SparseMatrix<double> AxisymmetricEfgBody::displacementMap(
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

// Per point of the cell: dF = sum du_I (x) grad_X Phi_I (+ du_r / R in hoop), the midpoint
// velocity-gradient increment dL = dF F_mid^{-1}; the cell mean of tr(d eps) replaces each
// point's own (B-bar), then the material law advances the stress.
void AxisymmetricEfgBody::advanceCell(const Cell& cell, const Eigen::VectorXd& du,
                                      std::vector<PointState>* out, bool cell_mean,
                                      StrainIncrementMeasure& measure) const {
  const int nq = int(cell.points.size());
  std::vector<Eigen::Matrix3d> Fnew(nq), deps(nq), dspin(nq);
  std::vector<double> vq(nq);
  double theta_volume = 0, mid_volume = 0, new_volume = 0, reference = 0;
  for (int q = 0; q < nq; ++q) {
    const MaterialPoint& p = points_[cell.points[q]];
    Eigen::Matrix3d dF = Eigen::Matrix3d::Zero();
    double dur = 0;
    for (size_t a = 0; a < p.shape.nodes.size(); ++a) {
      const Eigen::Vector2d dua = du.segment<2>(2 * p.shape.nodes[a]);
      dF.topLeftCorner<2, 2>() += dua * Eigen::RowVector2d(p.shape.dphi_dr(a), p.shape.dphi_dz(a));
      dur += p.shape.phi(a) * dua(0);
    }
    if (axisymmetric()) dF(2, 2) = dur / p.X(0);
    Fnew[q] = p.F + dF;
    const Eigen::Matrix3d Fmid = p.F + 0.5 * dF;
    const Eigen::Matrix3d dL = dF * Fmid.inverse();
    deps[q] = 0.5 * (dL + dL.transpose());
    dspin[q] = 0.5 * (dL - dL.transpose());
    const double vmid = p.weight * Fmid.determinant();
    vq[q] = vmid;
    const double jnew = Fnew[q].determinant();
    measure.min_jacobian = std::min(measure.min_jacobian, jnew);
    theta_volume += vmid * deps[q].trace();
    mid_volume += vmid;
    new_volume += p.weight * jnew;
    reference += p.weight;
  }
  const double theta = theta_volume / mid_volume, cell_jacobian = new_volume / reference;
  Eigen::Matrix3d mean = Eigen::Matrix3d::Zero();
  for (int q = 0; q < nq; ++q) {
    const int index = cell.points[q];
    Eigen::Matrix3d e = deps[q];
    if (meshfree_.volumetric_projection)
      e += (theta - e.trace()) / 3.0 * Eigen::Matrix3d::Identity();
    if (cell_mean) {
      mean += vq[q] / mid_volume * e;
    } else if (const double largest = voigt::largestPrincipal(e); largest > measure.largest) {
      measure.largest = largest;
      measure.point = index;
    }
    if (!out) continue;
    PointState& p = (*out)[index];
    const Eigen::Matrix3d dev = e - e.trace() / 3.0 * Eigen::Matrix3d::Identity();
    p.equivalent_strain =
        points_[index].equivalent_strain + std::sqrt(2.0 / 3.0 * dev.squaredNorm());
    p.F = Fnew[q];
    Eigen::Matrix3d F = Fnew[q];
    if (meshfree_.volumetric_projection) F *= std::cbrt(cell_jacobian / F.determinant());
    p.sigma = material_->updatedStress(points_[index].sigma, e, dspin[q], F);
  }
  if (cell_mean && voigt::largestPrincipal(mean) > measure.largest) {
    measure.largest = voigt::largestPrincipal(mean);
    measure.point = cell.points[nq / 2];  // the cell's central point names it
  }
}

StrainIncrementMeasure AxisymmetricEfgBody::measureIncrement(const Eigen::VectorXd& du,
                                                             bool cell_mean) const {
  StrainIncrementMeasure measure;
  for (const Cell& cell : cells_) advanceCell(cell, du, nullptr, cell_mean, measure);
  return measure;
}

void AxisymmetricEfgBody::commitIncrement(const Eigen::VectorXd& du, long increment) {
  FLEXDIE_ASSERT(du.size() == dofCount(), "nodal increment of the wrong size");
  StrainIncrementMeasure measure;
  std::vector<PointState> updated(points_.size());
  for (const Cell& cell : cells_) advanceCell(cell, du, &updated, false, measure);
  for (size_t q = 0; q < updated.size(); ++q) {
    if (!(updated[q].F.determinant() > 0) || !updated[q].sigma.allFinite())
      throw NumericalBreakdown("die: " + pointName(int(q), points_[q]) +
                               (updated[q].F.determinant() > 0 ? " got a non-finite stress"
                                                               : " turned inside out (J <= 0)") +
                               " in increment " + std::to_string(increment));
  }
  for (size_t q = 0; q < stabilization_gram_.size() && meshfree_.nodal_stabilization > 0; ++q) {
    const ShapeValues& shape = points_[q].shape;
    const Eigen::Index n = Eigen::Index(shape.nodes.size());
    Eigen::MatrixX2d dU(n, 2);  // columns u_r, u_z over the point's nodes
    for (Eigen::Index a = 0; a < n; ++a) dU.row(a) = du.segment<2>(2 * shape.nodes[a]).transpose();
    // c sum_s w_s (G_s - G_L)^T (G_s - G_L) du, per node and component: a matrix-vector product
    // per component (Eigen's general product with 2 rows spent most of its time packing).
    const Eigen::MatrixXd& gram = stabilization_gram_[q];
    Eigen::MatrixX2d f(n, 2);
    f.col(0).noalias() = gram.transpose() * dU.col(0);
    f.col(1).noalias() = gram.transpose() * dU.col(1);
    const double c = stabilizationModulus(points_[q]);
    for (Eigen::Index a = 0; a < n; ++a)
      stabilization_force_.segment<2>(2 * shape.nodes[a]) += c * f.row(a).transpose();
  }
  for (size_t q = 0; q < updated.size(); ++q) {
    points_[q].F = updated[q].F;
    points_[q].sigma = updated[q].sigma;
    points_[q].equivalent_strain = updated[q].equivalent_strain;
  }
  u_ += du;
}

AxisymmetricEfgBody::State AxisymmetricEfgBody::state() const {
  State s{u_, stabilization_force_, {}, {}, {}};
  for (const MaterialPoint& p : points_) {
    s.F.push_back(p.F);
    s.sigma.push_back(p.sigma);
    s.equivalent_strain.push_back(p.equivalent_strain);
  }
  return s;
}

void AxisymmetricEfgBody::restore(const State& s) {
  FLEXDIE_ASSERT(s.F.size() == points_.size() && s.u.size() == u_.size(), "state of another body");
  u_ = s.u;
  stabilization_force_ = s.stabilization_force;
  for (size_t q = 0; q < points_.size(); ++q) {
    points_[q].F = s.F[q];
    points_[q].sigma = s.sigma[q];
    points_[q].equivalent_strain = s.equivalent_strain[q];
  }
}

Eigen::Matrix3d AxisymmetricEfgBody::smallStrainAt(const Eigen::Vector2d& X, int cell) const {
  FLEXDIE_ASSERT(!nodalIntegration(),
                 "smallStrainAt projects onto background cells; with nodal integration use the "
                 "points' own strains");
  auto strain = [this](const ShapeValues& s, const Eigen::Vector2d& at) {
    Eigen::Matrix3d e = Eigen::Matrix3d::Zero();
    Eigen::Matrix2d grad = Eigen::Matrix2d::Zero();
    double ur = 0;
    for (size_t a = 0; a < s.nodes.size(); ++a) {
      const Eigen::Vector2d ua = u_.segment<2>(2 * s.nodes[a]);
      grad += ua * Eigen::RowVector2d(s.dphi_dr(a), s.dphi_dz(a));
      ur += s.phi(a) * ua(0);
    }
    e.topLeftCorner<2, 2>() = 0.5 * (grad + grad.transpose());
    if (axisymmetric()) e(2, 2) = ur / at(0);
    return e;
  };
  Eigen::Matrix3d e = strain(shapes_->evaluate(X, true, "die strain point"), X);
  if (!meshfree_.volumetric_projection) return e;
  double theta = 0, volume = 0;
  for (int q : cells_.at(cell).points) {
    theta += points_[q].weight * strain(points_[q].shape, points_[q].X).trace();
    volume += points_[q].weight;
  }
  return e + (theta / volume - e.trace()) / 3.0 * Eigen::Matrix3d::Identity();
}

}  // namespace flexdie
