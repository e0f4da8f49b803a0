#include "base/SparseSolver.hpp"

#include <Eigen/CholmodSupport>
#include <Eigen/UmfPackSupport>
#include <algorithm>
#include <optional>
#include <vector>

#include "base/Error.hpp"

namespace flexdie {

// CHOLMOD as LL^T, so that a matrix that is not positive definite fails instead of yielding
// an indefinite LDL^T: simplicial up to 300 unknowns, supernodal above, where its dense BLAS
// kernels (OpenBLAS, installed by ./flexdie) win: scene A's die (912 unknowns, 2.0e7 flops)
// factorises in 8.1 ms against 11.8 and solves its 56 interface columns in 1.8 ms against 6.5;
// at 240 unknowns the two are even (best of 30, tests/die_efgm/DieBenchmark.cpp NumericOnly).
// With the reference BLAS supernodal is the slower one at every size here. The symbolic
// analysis (ordering, elimination tree) is kept and reused while the sparsity pattern does not
// change: a die or sheet refactorised every increment pays only for the numeric factorisation.
struct SparseSolver::Backend {
  // The upper triangle: CHOLMOD's supernodal factorisation works on it directly (with the lower
  // one it first transposes the matrix, 1.5 ms of the die's 6.7 ms).
  std::optional<Eigen::CholmodDecomposition<Eigen::SparseMatrix<double>, Eigen::Upper>> cholmod;
  std::optional<Eigen::UmfPackLU<Eigen::SparseMatrix<double>>> umfpack;
  std::vector<Eigen::SparseMatrix<double>::StorageIndex> outer, inner;  // analysed pattern
  // The factorised matrix, kept alive: Eigen's UMFPACK wrapper solves with pointers into it.
  Eigen::SparseMatrix<double> matrix;

  bool samePattern(const Eigen::SparseMatrix<double>& m) const {
    return outer.size() == std::size_t(m.outerSize() + 1) &&
           inner.size() == std::size_t(m.nonZeros()) &&
           std::equal(outer.begin(), outer.end(), m.outerIndexPtr()) &&
           std::equal(inner.begin(), inner.end(), m.innerIndexPtr());
  }
  void remember(const Eigen::SparseMatrix<double>& m) {
    outer.assign(m.outerIndexPtr(), m.outerIndexPtr() + m.outerSize() + 1);
    inner.assign(m.innerIndexPtr(), m.innerIndexPtr() + m.nonZeros());
  }
};

SparseSolver::SparseSolver() : backend_(std::make_unique<Backend>()) {}
SparseSolver::~SparseSolver() = default;
SparseSolver::SparseSolver(SparseSolver&&) noexcept = default;
SparseSolver& SparseSolver::operator=(SparseSolver&&) noexcept = default;

void SparseSolver::factorize(const Eigen::SparseMatrix<double>& input, Symmetry symmetry,
                             const std::string& context) {
  FLEXDIE_ASSERT(input.rows() == input.cols(), "factorize needs a square matrix: " + context);
  Eigen::SparseMatrix<double>& matrix = backend_->matrix;
  matrix = input;
  matrix.makeCompressed();
  const bool reuse = size_ == matrix.rows() && symmetry_ == symmetry &&
                     backend_->samePattern(matrix) &&
                     (symmetry == Symmetry::General ? backend_->umfpack.has_value()
                                                    : backend_->cholmod.has_value());
  size_ = matrix.rows();
  symmetry_ = symmetry;
  context_ = context;
  if (!reuse) {
    backend_->cholmod.reset();
    backend_->umfpack.reset();
    backend_->outer.clear();
    backend_->inner.clear();
  }
  if (size_ == 0) return;
  if (symmetry != Symmetry::General) {
    if (!reuse) {
      auto& llt = backend_->cholmod.emplace();
      llt.cholmod().print = 0;  // failures are reported below, not printed by CHOLMOD
      llt.setMode(symmetry == Symmetry::SymmetricIndefinite ? Eigen::CholmodLDLt
                  : size_ <= 300                            ? Eigen::CholmodSimplicialLLt
                                                            : Eigen::CholmodSupernodalLLt);
      // Relaxed supernodes, 8 times CHOLMOD's default column counts (4, 16, 48) with its
      // default fractions of explicit zeros: fewer, larger dense blocks for BLAS. The die's
      // factorisation: 5.2 -> 3.5-4.3 ms (best of 40, the default ordering).
      llt.cholmod().nrelax[0] = 32;
      llt.cholmod().nrelax[1] = 128;
      llt.cholmod().nrelax[2] = 384;
      llt.analyzePattern(matrix);
      backend_->remember(matrix);
    }
    backend_->cholmod->factorize(matrix);
    if (backend_->cholmod->info() != Eigen::Success ||
        (symmetry == Symmetry::SymmetricPositiveDefinite &&
         backend_->cholmod->cholmod().status != CHOLMOD_OK))
      throw NumericalBreakdown("CHOLMOD factorisation failed (matrix not positive definite) for " +
                               context + " (" + std::to_string(size_) + " unknowns)");
  } else {
    if (!reuse) {
      backend_->umfpack.emplace();
      // No iterative refinement in the solves: they serve many right-hand sides (the die's
      // interface columns), and the factorisation is accurate enough (checked by the callers).
      backend_->umfpack->umfpackControl()(UMFPACK_IRSTEP) = 0;
      backend_->umfpack->analyzePattern(matrix);
      backend_->remember(matrix);
    }
    backend_->umfpack->factorize(matrix);
    if (backend_->umfpack->info() != Eigen::Success)
      throw NumericalBreakdown("UMFPACK factorisation failed (singular matrix) for " + context +
                               " (" + std::to_string(size_) + " unknowns)");
  }
}

Eigen::MatrixXd SparseSolver::solve(const Eigen::MatrixXd& rhs) const {
  FLEXDIE_ASSERT(rhs.rows() == size_, "right-hand side size differs from the matrix: " + context_);
  if (size_ == 0) return Eigen::MatrixXd(0, rhs.cols());
  Eigen::MatrixXd x = backend_->cholmod ? Eigen::MatrixXd(backend_->cholmod->solve(rhs))
                                        : Eigen::MatrixXd(backend_->umfpack->solve(rhs));
  if (!x.allFinite())
    throw NumericalBreakdown("sparse solve produced a non-finite value for " + context_);
  return x;
}

Eigen::VectorXd SparseSolver::solve(const Eigen::VectorXd& rhs) const {
  return solve(Eigen::MatrixXd(rhs)).col(0);
}

const char* SparseSolver::backendName() const {
  return symmetry_ == Symmetry::General ? "UMFPACK" : "CHOLMOD";
}

bool isSymmetric(const Eigen::SparseMatrix<double>& matrix, double tolerance) {
  if (matrix.rows() != matrix.cols()) return false;
  const Eigen::SparseMatrix<double> transpose = matrix.transpose();
  const double scale = matrix.nonZeros() ? matrix.coeffs().cwiseAbs().maxCoeff() : 0.0;
  const Eigen::SparseMatrix<double> difference = matrix - transpose;
  const double asym = difference.nonZeros() ? difference.coeffs().cwiseAbs().maxCoeff() : 0.0;
  return asym <= tolerance * scale;
}

}  // namespace flexdie
