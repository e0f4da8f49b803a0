// Static condensation of a linear system K y = f onto a set of interface unknowns B
// (docs/architecture.md, "The interface currency"), the interior set I being the rest:
//   S = K_BB - K_BI K_II^-1 K_IB,   g = f_B - K_BI K_II^-1 f_I,
// and after the coupler's answer y_B = x:  y_I = K_II^-1 (f_I - K_IB x).
// K_II is factorised once per increment (SparseSolver, UMFPACK LU: the sheet's K is not
// symmetric with a follower pressure or the bordered pressure row) and serves every
// right-hand side.
#pragma once

#include <Eigen/Dense>
#include <Eigen/Sparse>
#include <string>
#include <vector>

#include "base/SparseSolver.hpp"

namespace flexdie {

class SchurCondensation {
 public:
  void condense(const Eigen::SparseMatrix<double>& K, const Eigen::VectorXd& f,
                const std::vector<int>& interface, const std::string& context);

  const Eigen::MatrixXd& S() const { return S_; }
  const Eigen::VectorXd& g() const { return g_; }
  // The full solution y (size of K) for the interface values x.
  Eigen::VectorXd recover(const Eigen::VectorXd& x) const;

 private:
  std::vector<int> interface_, interior_;
  SparseSolver solver_;
  Eigen::MatrixXd Y_;   // K_II^-1 K_IB
  Eigen::VectorXd y0_;  // K_II^-1 f_I
  Eigen::MatrixXd S_;
  Eigen::VectorXd g_;
  Eigen::Index size_ = 0;
};

}  // namespace flexdie
