// Dense direct solver behind the same two calls as SparseSolver, factorize and solve, on LAPACK
// (Debian's OpenBLAS build, installed by ./flexdie): Cholesky (dpotrf) for a symmetric positive
// definite matrix, LU with partial pivoting (dgetrf) otherwise. For small matrices that are
// mostly non-zero, where a sparse factorisation spends its time on bookkeeping: the coupler's
// interface system (InterfaceSystem), whose blocks S_i are dense.
// A failed factorisation (not positive definite, exactly singular) throws NumericalBreakdown with
// the caller's context; a solve that produces a non-finite entry does too.
#pragma once

#include <Eigen/Dense>
#include <string>
#include <vector>

#include "base/SparseSolver.hpp"  // Symmetry

namespace flexdie {

class DenseSolver {
 public:
  // SymmetricIndefinite is factorised as General. Only the lower triangle is read for
  // SymmetricPositiveDefinite.
  void factorize(const Eigen::MatrixXd& matrix, Symmetry symmetry, const std::string& context);
  Eigen::MatrixXd solve(const Eigen::MatrixXd& rhs) const;
  Eigen::VectorXd solve(const Eigen::VectorXd& rhs) const;

  Eigen::Index size() const { return factor_.rows(); }
  const char* backendName() const { return cholesky_ ? "LAPACK Cholesky" : "LAPACK LU"; }

 private:
  Eigen::MatrixXd factor_;  // L (lower triangle) or L\U
  std::vector<int> pivots_;
  bool cholesky_ = true;
  std::string context_;
};

}  // namespace flexdie
