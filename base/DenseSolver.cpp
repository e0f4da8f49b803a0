#include "base/DenseSolver.hpp"

#include <cstddef>

#include "base/Error.hpp"

// LAPACK's Fortran interface (the trailing lengths of the character arguments, as gfortran
// passes them).
extern "C" {
void dpotrf_(const char* uplo, const int* n, double* a, const int* lda, int* info, std::size_t);
void dpotrs_(const char* uplo, const int* n, const int* nrhs, const double* a, const int* lda,
             double* b, const int* ldb, int* info, std::size_t);
void dgetrf_(const int* m, const int* n, double* a, const int* lda, int* ipiv, int* info);
void dgetrs_(const char* trans, const int* n, const int* nrhs, const double* a, const int* lda,
             const int* ipiv, double* b, const int* ldb, int* info, std::size_t);
}

namespace flexdie {

void DenseSolver::factorize(const Eigen::MatrixXd& matrix, Symmetry symmetry,
                            const std::string& context) {
  FLEXDIE_ASSERT(matrix.rows() == matrix.cols(), "factorize needs a square matrix: " + context);
  if (!matrix.allFinite()) throw NumericalBreakdown("non-finite (NaN) entry in " + context);
  factor_ = matrix;
  context_ = context;
  cholesky_ = symmetry == Symmetry::SymmetricPositiveDefinite;
  const int n = int(matrix.rows());
  if (n == 0) return;
  int info = 0;
  if (cholesky_) {
    dpotrf_("L", &n, factor_.data(), &n, &info, 1);
    if (info != 0)
      throw NumericalBreakdown("LAPACK Cholesky failed (matrix not positive definite, pivot " +
                               std::to_string(info) + ") for " + context + " (" +
                               std::to_string(n) + " unknowns)");
  } else {
    pivots_.resize(std::size_t(n));
    dgetrf_(&n, &n, factor_.data(), &n, pivots_.data(), &info);
    if (info != 0)
      throw NumericalBreakdown("LAPACK LU failed (singular matrix, pivot " + std::to_string(info) +
                               ") for " + context + " (" + std::to_string(n) + " unknowns)");
  }
}

Eigen::MatrixXd DenseSolver::solve(const Eigen::MatrixXd& rhs) const {
  FLEXDIE_ASSERT(rhs.rows() == factor_.rows(),
                 "right-hand side size differs from the matrix: " + context_);
  Eigen::MatrixXd x = rhs;
  const int n = int(factor_.rows()), nrhs = int(rhs.cols());
  if (n == 0 || nrhs == 0) return x;
  int info = 0;
  if (cholesky_)
    dpotrs_("L", &n, &nrhs, factor_.data(), &n, x.data(), &n, &info, 1);
  else
    dgetrs_("N", &n, &nrhs, factor_.data(), &n, pivots_.data(), x.data(), &n, &info, 1);
  FLEXDIE_ASSERT(info == 0, "LAPACK solve rejected its arguments: " + context_);
  if (!x.allFinite())
    throw NumericalBreakdown("dense solve produced a non-finite value for " + context_);
  return x;
}

Eigen::VectorXd DenseSolver::solve(const Eigen::VectorXd& rhs) const {
  return solve(Eigen::MatrixXd(rhs)).col(0);
}

}  // namespace flexdie
