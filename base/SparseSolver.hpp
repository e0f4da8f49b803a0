// Sparse direct solver behind two calls, factorize and solve (and compliance, B^T A^-1 B).
//  - Symmetry::SymmetricPositiveDefinite: CHOLMOD Cholesky, simplicial up to 300 unknowns (via
//    Eigen's CholmodSupport), supernodal above (SupernodalCholesky).
//  - Symmetry::SymmetricIndefinite: CHOLMOD simplicial LDL^T without pivoting (a symmetric
//    matrix with a few negative eigenvalues, e.g. a stressed die's tangent); the caller checks
//    the solve's residual and falls back to General if a tiny pivot spoiled it.
//  - Symmetry::General: UMFPACK LU (via Eigen's UmfPackSupport).
// A factorisation that fails (matrix not positive definite, or singular) throws NumericalBreakdown
// with the caller's context; a solve that produces a non-finite entry does too.
#pragma once

#include <Eigen/Dense>
#include <Eigen/Sparse>
#include <memory>
#include <string>

namespace flexdie {

enum class Symmetry { SymmetricPositiveDefinite, SymmetricIndefinite, General };

class SparseSolver {
 public:
  SparseSolver();
  ~SparseSolver();
  SparseSolver(SparseSolver&&) noexcept;
  SparseSolver& operator=(SparseSolver&&) noexcept;

  // `context` names the matrix in diagnostics, e.g. "die stiffness, increment 12".
  void factorize(const Eigen::SparseMatrix<double>& matrix, Symmetry symmetry,
                 const std::string& context);
  Eigen::MatrixXd solve(const Eigen::MatrixXd& rhs) const;
  Eigen::VectorXd solve(const Eigen::VectorXd& rhs) const;
  // B^T A^-1 B, symmetric for a symmetric A: with a supernodal Cholesky A = P^T L L^T P as
  // (L^-1 P B)^T (L^-1 P B), half the triangular solves of B^T (A^-1 B). With `solution`, also
  // A^-1 B (the other half).
  Eigen::MatrixXd compliance(const Eigen::SparseMatrix<double>& B,
                             Eigen::MatrixXd* solution = nullptr) const;

  Eigen::Index size() const { return size_; }
  Symmetry symmetry() const { return symmetry_; }
  const char* backendName() const;

 private:
  struct Backend;
  std::unique_ptr<Backend> backend_;
  Eigen::Index size_ = 0;
  Symmetry symmetry_ = Symmetry::SymmetricPositiveDefinite;
  std::string context_;
};

// True when |A - A^T|_max <= tolerance * |A|_max.
bool isSymmetric(const Eigen::SparseMatrix<double>& matrix, double tolerance = 1e-13);

}  // namespace flexdie
