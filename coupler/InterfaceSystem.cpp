#include "coupler/InterfaceSystem.hpp"

#include "base/DenseSolver.hpp"
#include "base/Error.hpp"

namespace flexdie {

InterfaceSystem::InterfaceSystem(std::vector<std::string> roles,
                                 std::vector<CondensedSystem> blocks)
    : roles_(std::move(roles)), blocks_(std::move(blocks)) {
  FLEXDIE_ASSERT(roles_.size() == blocks_.size(), "one role per block");
  dof_offset_ = {0};
  point_offset_ = {0};
  for (const auto& b : blocks_) {
    FLEXDIE_ASSERT(b.S.rows() == b.S.cols() && b.S.rows() == b.g.size() &&
                       b.geometry.G.cols() == b.g.size() &&
                       b.geometry.G.rows() == 2 * b.geometry.points.cols(),
                   "condensed block sizes are inconsistent (the message check should catch this)");
    dof_offset_.push_back(dof_offset_.back() + b.g.size());
    point_offset_.push_back(point_offset_.back() + b.geometry.points.cols());
  }
}

Eigen::Matrix2Xd InterfaceSystem::points() const {
  Eigen::Matrix2Xd all(2, pointCount());
  for (std::size_t i = 0; i < blocks_.size(); ++i)
    all.middleCols(point_offset_[i], blocks_[i].geometry.points.cols()) =
        blocks_[i].geometry.points;
  return all;
}

std::pair<std::size_t, const Surface*> InterfaceSystem::surface(const std::string& name) const {
  const auto dot = name.find('.');
  const std::string role = name.substr(0, dot);
  const std::string surface = dot == std::string::npos ? "" : name.substr(dot + 1);
  for (std::size_t i = 0; i < roles_.size(); ++i) {
    if (roles_[i] != role) continue;
    for (const auto& s : blocks_[i].geometry.surfaces)
      if (s.name == surface) return {i, &s};
    std::string known;
    for (const auto& s : blocks_[i].geometry.surfaces) known += " " + role + "." + s.name;
    throw UserError("scene names surface '" + name + "', but participant '" + role +
                    "' declares only:" + (known.empty() ? " (none)" : known));
  }
  throw UserError("scene names surface '" + name + "' of role '" + role +
                  "', which is not a participant of this run");
}

Eigen::VectorXd InterfaceSystem::pointStiffness() const {
  Eigen::VectorXd k = Eigen::VectorXd::Zero(2 * pointCount());
  for (std::size_t i = 0; i < blocks_.size(); ++i) {
    const Eigen::MatrixXd G(blocks_[i].geometry.G);
    const Eigen::MatrixXd GS = G * blocks_[i].S;  // (2m) x n
    k.segment(2 * point_offset_[i], G.rows()) = GS.cwiseProduct(G).rowwise().sum();
  }
  return k;
}

InterfaceSolution InterfaceSystem::solve(const ContactContribution& contact,
                                         const std::string& context, bool estimate_condition,
                                         Eigen::Index dense_limit) const {
  const Eigen::Index n = dofCount(), m2 = 2 * pointCount();
  FLEXDIE_ASSERT(contact.K.rows() == m2 && contact.K.cols() == m2 && contact.f.size() == m2,
                 "contact contribution sized for another point set");
  std::vector<Eigen::Triplet<double>> g_triplets;
  Eigen::VectorXd rhs(n);
  bool symmetric = contact.symmetric;
  for (std::size_t i = 0; i < blocks_.size(); ++i) {
    const auto& b = blocks_[i];
    symmetric = symmetric && b.symmetric;
    rhs.segment(dof_offset_[i], b.g.size()) = b.g;
    for (int k = 0; k < b.geometry.G.outerSize(); ++k)
      for (Eigen::SparseMatrix<double>::InnerIterator it(b.geometry.G, k); it; ++it)
        g_triplets.emplace_back(2 * point_offset_[i] + it.row(), dof_offset_[i] + it.col(),
                                it.value());
  }
  Eigen::SparseMatrix<double> G(m2, n);
  G.setFromTriplets(g_triplets.begin(), g_triplets.end());
  rhs += G.transpose() * contact.f;
  const Eigen::SparseMatrix<double> GtKG = G.transpose() * contact.K * G;
  const Symmetry symmetry = symmetric ? Symmetry::SymmetricPositiveDefinite : Symmetry::General;

  InterfaceSolution out;
  Eigen::VectorXd x;
  Eigen::MatrixXd dense;  // A, when assembled dense
  if (n <= dense_limit) {
    dense = Eigen::MatrixXd(GtKG);
    for (std::size_t i = 0; i < blocks_.size(); ++i) {
      const Eigen::Index o = dof_offset_[i], ni = blocks_[i].S.rows();
      dense.block(o, o, ni, ni) += blocks_[i].S;
    }
    DenseSolver solver;
    solver.factorize(dense, symmetry, "interface system, " + context);
    x = solver.solve(rhs);
    out.backend = solver.backendName();
  } else {
    std::vector<Eigen::Triplet<double>> s_triplets;
    for (std::size_t i = 0; i < blocks_.size(); ++i) {
      const auto& S = blocks_[i].S;
      for (Eigen::Index c = 0; c < S.cols(); ++c)
        for (Eigen::Index r = 0; r < S.rows(); ++r)
          if (S(r, c) != 0.0)
            s_triplets.emplace_back(dof_offset_[i] + r, dof_offset_[i] + c, S(r, c));
    }
    Eigen::SparseMatrix<double> A(n, n);
    A.setFromTriplets(s_triplets.begin(), s_triplets.end());
    A += GtKG;
    SparseSolver solver;
    solver.factorize(A, symmetry, "interface system, " + context);
    x = solver.solve(rhs);
    out.backend = solver.backendName();
    if (estimate_condition) dense = Eigen::MatrixXd(A);
  }
  const Eigen::VectorXd forces = contact.f - contact.K * (G * x);
  if (estimate_condition) {
    const Eigen::PartialPivLU<Eigen::MatrixXd> lu{dense};
    out.condition = 1.0 / lu.rcond();
  }
  out.point_displacements = G * x;
  for (std::size_t i = 0; i < blocks_.size(); ++i) {
    out.dx.push_back(x.segment(dof_offset_[i], dof_offset_[i + 1] - dof_offset_[i]));
    out.point_forces.push_back(
        forces.segment(2 * point_offset_[i], 2 * (point_offset_[i + 1] - point_offset_[i])));
  }
  return out;
}

}  // namespace flexdie
