#include "base/SupernodalCholesky.hpp"

#include <algorithm>

#include "base/Error.hpp"

namespace flexdie {
namespace {

cholmod_sparse sparseView(const Eigen::SparseMatrix<double>& m, int stype) {
  cholmod_sparse s{};
  s.nrow = std::size_t(m.rows());
  s.ncol = std::size_t(m.cols());
  s.nzmax = std::size_t(m.nonZeros());
  s.p = const_cast<int*>(m.outerIndexPtr());
  s.i = const_cast<int*>(m.innerIndexPtr());
  s.x = const_cast<double*>(m.valuePtr());
  s.stype = stype;
  s.itype = CHOLMOD_INT;
  s.xtype = CHOLMOD_REAL;
  s.dtype = CHOLMOD_DOUBLE;
  s.sorted = 1;
  s.packed = 1;
  return s;
}

cholmod_dense denseView(const Eigen::MatrixXd& m) {
  cholmod_dense d{};
  d.nrow = std::size_t(m.rows());
  d.ncol = std::size_t(m.cols());
  d.nzmax = d.nrow * d.ncol;
  d.d = d.nrow;
  d.x = const_cast<double*>(m.data());
  d.xtype = CHOLMOD_REAL;
  d.dtype = CHOLMOD_DOUBLE;
  return d;
}

}  // namespace

SupernodalCholesky::SupernodalCholesky() {
  cholmod_start(&common_);
  common_.print = 0;  // failures are reported by the callers
  common_.supernodal = CHOLMOD_SUPERNODAL;
  common_.final_asis = 1;  // keep the supernodal LL^T
  // Relaxed supernodes, 8 times CHOLMOD's default column counts (4, 16, 48) with its default
  // fractions of explicit zeros: fewer, larger dense blocks for BLAS, a faster factorisation of
  // the die's tangent.
  common_.nrelax[0] = 32;
  common_.nrelax[1] = 128;
  common_.nrelax[2] = 384;
}

SupernodalCholesky::~SupernodalCholesky() {
  cholmod_free_factor(&factor_, &common_);
  cholmod_free_dense(&x_, &common_);
  cholmod_free_dense(&y_, &common_);
  cholmod_free_dense(&e_, &common_);
  cholmod_finish(&common_);
}

bool SupernodalCholesky::analyze(const Eigen::SparseMatrix<double>& A) {
  FLEXDIE_ASSERT(A.rows() == A.cols() && A.isCompressed(),
                 "analyze needs a compressed square matrix");
  cholmod_free_factor(&factor_, &common_);
  const int n = int(A.rows());
  // The fill-reducing ordering of A's upper triangle, CHOLMOD's default strategy, postordered.
  common_.nmethods = 0;
  common_.postorder = 1;
  cholmod_sparse upper = sparseView(A, 1);
  cholmod_factor* ordering = cholmod_analyze(&upper, &common_);
  if (!ordering) return false;
  const int* perm = static_cast<const int*>(ordering->Perm);
  perm_.assign(perm, perm + n);
  cholmod_free_factor(&ordering, &common_);
  inverse_perm_.assign(std::size_t(n), 0);
  for (int k = 0; k < n; ++k) inverse_perm_[std::size_t(perm_[std::size_t(k)])] = k;

  // tril(P A P^T): A(r, c), r <= c, goes to (max, min) of (inverse_perm r, inverse_perm c); each
  // entry's value is first its source position in A (exact in a double), then read back.
  std::vector<Eigen::Triplet<double>> entries;
  entries.reserve(std::size_t(A.nonZeros() / 2 + n));
  for (int c = 0; c < n; ++c)
    for (int k = A.outerIndexPtr()[c]; k < A.outerIndexPtr()[c + 1]; ++k) {
      const int r = A.innerIndexPtr()[k];
      if (r > c) continue;
      const int i = inverse_perm_[std::size_t(r)], j = inverse_perm_[std::size_t(c)];
      entries.emplace_back(std::max(i, j), std::min(i, j), double(k));
    }
  lower_.resize(n, n);
  lower_.setFromTriplets(entries.begin(), entries.end());
  lower_.makeCompressed();
  source_.assign(lower_.valuePtr(), lower_.valuePtr() + lower_.nonZeros());

  // Its symbolic factorisation in its natural order: already permuted and postordered.
  common_.nmethods = 1;
  common_.method[0].ordering = CHOLMOD_NATURAL;
  common_.postorder = 0;
  cholmod_sparse lower = sparseView(lower_, -1);
  factor_ = cholmod_analyze(&lower, &common_);
  if (!factor_) return false;
  FLEXDIE_ASSERT(factor_->ordering == CHOLMOD_NATURAL && factor_->is_super,
                 "the pre-permuted matrix must be analysed as supernodal in its natural order");
  return true;
}

bool SupernodalCholesky::factorize(const Eigen::SparseMatrix<double>& A) {
  FLEXDIE_ASSERT(factor_ && A.rows() == lower_.rows(), "factorize before analyze");
  double* values = lower_.valuePtr();
  const double* a = A.valuePtr();
  for (std::size_t j = 0; j < source_.size(); ++j) values[j] = a[source_[j]];
  cholmod_sparse lower = sparseView(lower_, -1);
  cholmod_factorize(&lower, factor_, &common_);
  return common_.status == CHOLMOD_OK && factor_->minor == factor_->n;
}

Eigen::MatrixXd SupernodalCholesky::solveSystem(int system,
                                                const Eigen::MatrixXd& permuted_rhs) const {
  cholmod_dense b = denseView(permuted_rhs);
  if (!cholmod_solve2(system, factor_, &b, nullptr, &x_, nullptr, &y_, &e_, &common_))
    throw NumericalBreakdown("CHOLMOD solve failed (status " + std::to_string(common_.status) +
                             ")");
  return Eigen::Map<const Eigen::MatrixXd>(static_cast<const double*>(x_->x), permuted_rhs.rows(),
                                           permuted_rhs.cols());
}

// P^T y: row k of y is row perm_[k] of the result.
Eigen::MatrixXd SupernodalCholesky::unpermuted(const Eigen::MatrixXd& y) const {
  Eigen::MatrixXd x(y.rows(), y.cols());
  for (Eigen::Index c = 0; c < y.cols(); ++c)
    for (Eigen::Index k = 0; k < y.rows(); ++k) x(perm_[std::size_t(k)], c) = y(k, c);
  return x;
}

Eigen::MatrixXd SupernodalCholesky::solve(const Eigen::MatrixXd& B) const {
  Eigen::MatrixXd permuted(B.rows(), B.cols());
  for (Eigen::Index c = 0; c < B.cols(); ++c)
    for (Eigen::Index k = 0; k < B.rows(); ++k) permuted(k, c) = B(perm_[std::size_t(k)], c);
  return unpermuted(solveSystem(CHOLMOD_A, permuted));
}

Eigen::MatrixXd SupernodalCholesky::backwardSolve(const Eigen::MatrixXd& W) const {
  return unpermuted(solveSystem(CHOLMOD_Lt, W));
}

Eigen::MatrixXd SupernodalCholesky::forwardSolve(const Eigen::SparseMatrix<double>& B) const {
  Eigen::MatrixXd permuted = Eigen::MatrixXd::Zero(B.rows(), B.cols());
  for (int c = 0; c < B.outerSize(); ++c)
    for (Eigen::SparseMatrix<double>::InnerIterator it(B, c); it; ++it)
      permuted(inverse_perm_[std::size_t(it.row())], c) = it.value();
  return solveSystem(CHOLMOD_L, permuted);
}

}  // namespace flexdie
