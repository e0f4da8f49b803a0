// Supernodal Cholesky P A P^T = L L^T of a sparse symmetric positive definite matrix, on
// CHOLMOD's own API (SparseSolver's backend for large symmetric positive definite matrices;
// not used directly elsewhere).
//
// The fill-reducing permutation P (CHOLMOD's default: AMD, METIS where AMD fills much;
// postordered) is found once per sparsity pattern, and the pattern of tril(P A P^T) is built
// then with, for each of its entries, the position of the same entry in A's value array. Each
// factorisation gathers A's values into it and factorises it in its natural order: CHOLMOD then
// does not permute and transpose A itself (cholmod_factorize on a permuted upper triangle costs
// one cholmod_ptranspose per factorisation). The factor is the same
// (same permutation, same elimination tree, same supernodes).
//
// solve() solves A X = B; forwardSolve() returns W = L^-1 P B, so that B^T A^-1 B = W^T W with
// half the triangular solves of B^T (A^-1 B), and backwardSolve(W) then A^-1 B.
#pragma once

#include <cholmod.h>

#include <Eigen/Dense>
#include <Eigen/Sparse>
#include <vector>

namespace flexdie {

class SupernodalCholesky {
 public:
  // CHOLMOD started: supernodal, relaxed supernodes (SupernodalCholesky.cpp), nothing printed.
  SupernodalCholesky();
  ~SupernodalCholesky();
  SupernodalCholesky(const SupernodalCholesky&) = delete;
  SupernodalCholesky& operator=(const SupernodalCholesky&) = delete;

  // Ordering and symbolic factorisation of A's pattern (A square, its pattern symmetric; only
  // the upper triangle, row <= column, is read, here and in factorize()). False if CHOLMOD fails.
  bool analyze(const Eigen::SparseMatrix<double>& A);
  // Numeric factorisation of A (the pattern analysed). False if A is not positive definite.
  bool factorize(const Eigen::SparseMatrix<double>& A);

  Eigen::MatrixXd solve(const Eigen::MatrixXd& B) const;
  Eigen::MatrixXd forwardSolve(const Eigen::SparseMatrix<double>& B) const;
  // X = P^T L^-T W: with W = forwardSolve(B), X = A^-1 B.
  Eigen::MatrixXd backwardSolve(const Eigen::MatrixXd& W) const;

 private:
  Eigen::MatrixXd solveSystem(int system, const Eigen::MatrixXd& permuted_rhs) const;
  Eigen::MatrixXd unpermuted(const Eigen::MatrixXd& y) const;

  mutable cholmod_common common_;
  cholmod_factor* factor_ = nullptr;
  std::vector<int> perm_, inverse_perm_;  // row k of P A P^T is row perm_[k] of A
  Eigen::SparseMatrix<double> lower_;     // tril(P A P^T)
  std::vector<int> source_;               // lower_.valuePtr()[j] = A.valuePtr()[source_[j]]
  mutable cholmod_dense *x_ = nullptr, *y_ = nullptr, *e_ = nullptr;  // solve workspace
};

}  // namespace flexdie
