#include "base/SparseSolver.hpp"

#include <Eigen/CholmodSupport>
#include <Eigen/UmfPackSupport>
#include <algorithm>
#include <optional>
#include <vector>

#include "base/Error.hpp"
#include "base/SupernodalCholesky.hpp"

namespace flexdie {

// CHOLMOD as LL^T, so that a matrix that is not positive definite fails instead of yielding
// an indefinite LDL^T: simplicial up to 300 unknowns (Eigen's wrapper), supernodal above
// (SupernodalCholesky, on the pre-permuted lower triangle), where its dense BLAS kernels
// (OpenBLAS, installed by ./flexdie) win; at about 240 unknowns the two are even
// (tests/die_efgm/DieBenchmark.cpp NumericOnly; docs/performance.md, "Design choices"). With
// the reference BLAS supernodal is the slower one at every size here. The symbolic analysis
// (ordering, elimination tree) is kept and reused while the sparsity pattern does not change:
// a die or sheet refactorised every increment pays only for the numeric factorisation.
struct SparseSolver::Backend {
  std::unique_ptr<SupernodalCholesky> supernodal;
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
  bool ready(Symmetry symmetry) const {
    if (symmetry == Symmetry::General) return umfpack.has_value();
    return supernodal || cholmod.has_value();
  }
  void reset() {
    supernodal.reset();
    cholmod.reset();
    umfpack.reset();
    outer.clear();
    inner.clear();
  }
};

SparseSolver::SparseSolver() : backend_(std::make_unique<Backend>()) {}
SparseSolver::~SparseSolver() = default;
SparseSolver::SparseSolver(SparseSolver&&) noexcept = default;
SparseSolver& SparseSolver::operator=(SparseSolver&&) noexcept = default;

void SparseSolver::factorize(const Eigen::SparseMatrix<double>& input, Symmetry symmetry,
                             const std::string& context) {
  FLEXDIE_ASSERT(input.rows() == input.cols(), "factorize needs a square matrix: " + context);
  const bool supernodal = symmetry == Symmetry::SymmetricPositiveDefinite && input.rows() > 300;
  Eigen::SparseMatrix<double>& matrix = backend_->matrix;
  if (!supernodal || !input.isCompressed()) {
    matrix = input;
    matrix.makeCompressed();
  }
  const Eigen::SparseMatrix<double>& A = supernodal && input.isCompressed() ? input : matrix;
  const bool reuse = size_ == A.rows() && symmetry_ == symmetry && backend_->samePattern(A) &&
                     backend_->ready(symmetry);
  size_ = A.rows();
  symmetry_ = symmetry;
  context_ = context;
  if (!reuse) backend_->reset();
  if (size_ == 0) return;
  const auto failed = [&] {
    return NumericalBreakdown("CHOLMOD factorisation failed (matrix not positive definite) for " +
                              context + " (" + std::to_string(size_) + " unknowns)");
  };
  if (supernodal) {
    if (!reuse) {
      backend_->supernodal = std::make_unique<SupernodalCholesky>();
      if (!backend_->supernodal->analyze(A))
        throw NumericalBreakdown("CHOLMOD analysis failed for " + context);
      backend_->remember(A);
    }
    if (!backend_->supernodal->factorize(A)) throw failed();
  } else if (symmetry != Symmetry::General) {
    if (!reuse) {
      auto& llt = backend_->cholmod.emplace();
      llt.cholmod().print = 0;  // failures are reported below, not printed by CHOLMOD
      llt.setMode(symmetry == Symmetry::SymmetricIndefinite ? Eigen::CholmodLDLt
                                                            : Eigen::CholmodSimplicialLLt);
      llt.analyzePattern(A);
      backend_->remember(A);
    }
    backend_->cholmod->factorize(A);
    if (backend_->cholmod->info() != Eigen::Success ||
        (symmetry == Symmetry::SymmetricPositiveDefinite &&
         backend_->cholmod->cholmod().status != CHOLMOD_OK))
      throw failed();
  } else {
    if (!reuse) {
      backend_->umfpack.emplace();
      // No iterative refinement in the solves: they serve many right-hand sides (the die's
      // interface columns), and the factorisation is accurate enough (checked by the callers).
      backend_->umfpack->umfpackControl()(UMFPACK_IRSTEP) = 0;
      backend_->umfpack->analyzePattern(A);
      backend_->remember(A);
    }
    backend_->umfpack->factorize(A);
    if (backend_->umfpack->info() != Eigen::Success)
      throw NumericalBreakdown("UMFPACK factorisation failed (singular matrix) for " + context +
                               " (" + std::to_string(size_) + " unknowns)");
  }
}

Eigen::MatrixXd SparseSolver::solve(const Eigen::MatrixXd& rhs) const {
  FLEXDIE_ASSERT(rhs.rows() == size_, "right-hand side size differs from the matrix: " + context_);
  if (size_ == 0) return Eigen::MatrixXd(0, rhs.cols());
  Eigen::MatrixXd x = backend_->supernodal ? backend_->supernodal->solve(rhs)
                      : backend_->cholmod  ? Eigen::MatrixXd(backend_->cholmod->solve(rhs))
                                           : Eigen::MatrixXd(backend_->umfpack->solve(rhs));
  if (!x.allFinite())
    throw NumericalBreakdown("sparse solve produced a non-finite value for " + context_);
  return x;
}

Eigen::VectorXd SparseSolver::solve(const Eigen::VectorXd& rhs) const {
  return solve(Eigen::MatrixXd(rhs)).col(0);
}

// Supernodal: W = L^-1 P B, B^T A^-1 B = W^T W (its lower triangle by a rank update, then
// mirrored): one triangular solve per column instead of two, and symmetric by construction.
Eigen::MatrixXd SparseSolver::compliance(const Eigen::SparseMatrix<double>& B,
                                         Eigen::MatrixXd* solution) const {
  FLEXDIE_ASSERT(B.rows() == size_, "compliance: B's rows differ from the matrix: " + context_);
  if (!backend_->supernodal) {
    Eigen::MatrixXd X = solve(Eigen::MatrixXd(B));
    Eigen::MatrixXd C = B.transpose() * X;
    if (solution) *solution = std::move(X);
    return C;
  }
  const Eigen::MatrixXd W = backend_->supernodal->forwardSolve(B);
  if (!W.allFinite())
    throw NumericalBreakdown("sparse solve produced a non-finite value for " + context_);
  if (solution) {
    *solution = backend_->supernodal->backwardSolve(W);
    if (!solution->allFinite())
      throw NumericalBreakdown("sparse solve produced a non-finite value for " + context_);
  }
  Eigen::MatrixXd C = Eigen::MatrixXd::Zero(B.cols(), B.cols());
  C.selfadjointView<Eigen::Lower>().rankUpdate(W.transpose());
  C.triangularView<Eigen::StrictlyUpper>() = C.transpose();
  return C;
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
