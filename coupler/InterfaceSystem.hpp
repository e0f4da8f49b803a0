// The interface system of one increment (docs/architecture.md, paper eq. 17 condensed):
//   [ blockdiag(S_i) + G^T Kc G ] x = g + G^T fc,     G = blockdiag(G_i),
// where S_i, g_i are participant i's condensed tangent and trial right-hand side on its
// interface DOFs x_i, G_i maps x_i to the displacement increments of its interface points, and
// Kc, fc are the contact (or tie) stiffness and force increment on the stacked point
// displacements d = G x. Symmetric when every block and the contact are (no slip with friction),
// then factorised by Cholesky, otherwise by LU. Up to kDenseLimit unknowns (scenes A and B: 153
// and 211) A is assembled dense and factorised by LAPACK (DenseSolver): the S_i are dense, so
// over half of A is non-zero, and a sparse LU spends most of its time on bookkeeping at that
// size (docs/performance.md, "Design choices"). Above it, CHOLMOD or UMFPACK (SparseSolver).
#pragma once

#include <string>
#include <vector>

#include "base/CoupledParticipant.hpp"
#include "base/SparseSolver.hpp"

namespace flexdie {

struct ContactContribution {
  Eigen::SparseMatrix<double> K;  // (2M) x (2M) on stacked point displacements [N/mm]
  Eigen::VectorXd f;              // 2M force increments on the points [N]
  bool symmetric = true;
};

struct InterfaceSolution {
  std::vector<Eigen::VectorXd> dx;            // per participant, its interface DOF increments
  std::vector<Eigen::VectorXd> point_forces;  // per participant, contact force increments (2 m_i)
  Eigen::VectorXd point_displacements;        // stacked d = G x (2M)
  const char* backend = "";
  // 1-norm condition estimate of the interface matrix (dense LU, Hager/Higham), when asked.
  double condition = 0;
};

class InterfaceSystem {
 public:
  InterfaceSystem(std::vector<std::string> roles, std::vector<CondensedSystem> blocks);

  Eigen::Index dofCount() const { return dof_offset_.back(); }
  Eigen::Index pointCount() const { return point_offset_.back(); }
  // Global index of participant `block`'s local point `local`.
  Eigen::Index globalPoint(std::size_t block, int local) const {
    return point_offset_[block] + local;
  }
  // The stacked current point coordinates (2 x M).
  Eigen::Matrix2Xd points() const;
  // Finds "<role>.<surface>"; returns the block index and the surface, or throws UserError.
  std::pair<std::size_t, const Surface*> surface(const std::string& qualified_name) const;
  const std::vector<CondensedSystem>& blocks() const { return blocks_; }
  const std::string& role(std::size_t block) const { return roles_[block]; }
  Eigen::Index pointOffset(std::size_t block) const { return point_offset_[block]; }
  // diag(G_i S_i G_i^T) over all points (2M): the stiffness each point component sees [N/mm].
  Eigen::VectorXd pointStiffness() const;

  static constexpr Eigen::Index kDenseLimit = 600;

  // (sum_i S_i + G^T E_c G) dx = sum_i g_i + G^T f_c. With `estimate_condition` the 1-norm
  // condition of the matrix is estimated too (a dense LU: O(n^3), for the coupling study).
  // Dense (LAPACK) up to `dense_limit` unknowns, sparse (CHOLMOD / UMFPACK) above.
  InterfaceSolution solve(const ContactContribution& contact, const std::string& context,
                          bool estimate_condition = false,
                          Eigen::Index dense_limit = kDenseLimit) const;

 private:
  std::vector<std::string> roles_;
  std::vector<CondensedSystem> blocks_;
  std::vector<Eigen::Index> dof_offset_;
  std::vector<Eigen::Index> point_offset_;
};

}  // namespace flexdie
