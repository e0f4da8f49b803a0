#include "base/SparseSolver.hpp"

#include <gtest/gtest.h>

#include "base/Error.hpp"

using namespace flexdie;

namespace {
// 1D Laplacian with Dirichlet ends: SPD, the exact solution of K x = K x_ref is x_ref.
Eigen::SparseMatrix<double> laplacian(int n, double skew = 0) {
  std::vector<Eigen::Triplet<double>> t;
  for (int i = 0; i < n; ++i) {
    t.emplace_back(i, i, 2.0);
    if (i + 1 < n) {
      t.emplace_back(i, i + 1, -1.0 + skew);
      t.emplace_back(i + 1, i, -1.0 - skew);
    }
  }
  Eigen::SparseMatrix<double> k(n, n);
  k.setFromTriplets(t.begin(), t.end());
  return k;
}

// 5-point Laplacian on an m x m grid plus `shift` on the diagonal: m = 24 gives 576 unknowns,
// above SparseSolver's 300, so the supernodal CHOLMOD path (SupernodalCholesky, pre-permuted,
// natural order) is the one used; its condition number is ~ 4 m^2 / pi^2 ~ 240.
Eigen::SparseMatrix<double> gridLaplacian(int m, double shift = 0) {
  std::vector<Eigen::Triplet<double>> t;
  const auto id = [m](int i, int j) { return i * m + j; };
  for (int i = 0; i < m; ++i)
    for (int j = 0; j < m; ++j) {
      t.emplace_back(id(i, j), id(i, j), 4.0 + shift);
      if (i + 1 < m)
        t.emplace_back(id(i, j), id(i + 1, j), -1.0), t.emplace_back(id(i + 1, j), id(i, j), -1.0);
      if (j + 1 < m)
        t.emplace_back(id(i, j), id(i, j + 1), -1.0), t.emplace_back(id(i, j + 1), id(i, j), -1.0);
    }
  Eigen::SparseMatrix<double> k(m * m, m * m);
  k.setFromTriplets(t.begin(), t.end());
  return k;
}
}  // namespace

// Reference: a manufactured solution; tolerance 1e-12 relative is round-off for n = 50
// (condition number of the Laplacian ~ 1e3).
TEST(SparseSolver, CholmodSolvesSpdSystem) {
  const auto k = laplacian(50);
  const Eigen::VectorXd x_ref = Eigen::VectorXd::LinSpaced(50, -1.0, 2.0);
  SparseSolver solver;
  solver.factorize(k, Symmetry::SymmetricPositiveDefinite, "test laplacian");
  EXPECT_STREQ(solver.backendName(), "CHOLMOD");
  const Eigen::VectorXd x = solver.solve(Eigen::VectorXd(k * x_ref));
  EXPECT_LT((x - x_ref).norm() / x_ref.norm(), 1e-12);
}

TEST(SparseSolver, UmfpackSolvesNonSymmetricSystem) {
  const auto k = laplacian(50, 0.3);
  EXPECT_FALSE(isSymmetric(k));
  const Eigen::VectorXd x_ref = Eigen::VectorXd::LinSpaced(50, 1.0, 3.0);
  SparseSolver solver;
  solver.factorize(k, Symmetry::General, "test skew");
  const Eigen::MatrixXd rhs = k * x_ref;
  const Eigen::VectorXd x = solver.solve(rhs).col(0);
  EXPECT_LT((x - x_ref).norm() / x_ref.norm(), 1e-12);
}

// Both Cholesky paths: simplicial (10 unknowns) and supernodal (576).
TEST(SparseSolver, IndefiniteMatrixIsABreakdownNotAWrongAnswer) {
  auto small = laplacian(10);
  small.coeffRef(4, 4) = -5.0;
  auto grid = gridLaplacian(24);
  grid.coeffRef(300, 300) = -10.0;
  for (const Eigen::SparseMatrix<double>* k : {&small, &grid}) {
    SparseSolver solver;
    EXPECT_THROW(solver.factorize(*k, Symmetry::SymmetricPositiveDefinite, "indefinite"),
                 NumericalBreakdown)
        << k->rows() << " unknowns";
  }
}

// The same indefinite matrix through LDL^T (no pivoting; its pivots here are far from zero):
// the manufactured solution to round-off, and several right-hand sides at once.
TEST(SparseSolver, SymmetricIndefiniteLdltSolvesAnIndefiniteSystem) {
  auto k = laplacian(10);
  k.coeffRef(4, 4) = -5.0;
  const Eigen::MatrixXd x_ref = Eigen::MatrixXd::Random(10, 3);
  SparseSolver solver;
  solver.factorize(k, Symmetry::SymmetricIndefinite, "indefinite");
  EXPECT_STREQ(solver.backendName(), "CHOLMOD");
  const Eigen::MatrixXd x = solver.solve(Eigen::MatrixXd(k * x_ref));
  EXPECT_LT((x - x_ref).norm() / x_ref.norm(), 1e-12);
}

TEST(SparseSolver, SingularMatrixIsABreakdown) {
  Eigen::SparseMatrix<double> k(3, 3);
  k.insert(0, 0) = 1.0;
  k.insert(1, 1) = 1.0;  // row 2 empty
  SparseSolver solver;
  EXPECT_THROW(solver.factorize(k, Symmetry::General, "singular"), NumericalBreakdown);
}

// Refactorising with the same pattern reuses the symbolic analysis; the answer must still be
// that of the new values (reference: manufactured solution, 1e-12), for both backends, and a
// changed pattern must be analysed afresh.
TEST(SparseSolver, RefactorisationWithTheSamePatternUsesTheNewValues) {
  for (const Symmetry symmetry : {Symmetry::SymmetricPositiveDefinite, Symmetry::General}) {
    SparseSolver solver;
    const Eigen::VectorXd x_ref = Eigen::VectorXd::LinSpaced(30, 1.0, 2.0);
    for (double scale : {1.0, 3.0, 0.5}) {
      const Eigen::SparseMatrix<double> k =
          scale * laplacian(30, symmetry == Symmetry::General ? 0.2 : 0.0);
      solver.factorize(k, symmetry, "refactorisation");
      const Eigen::VectorXd x = solver.solve(Eigen::VectorXd(k * x_ref));
      EXPECT_LT((x - x_ref).norm() / x_ref.norm(), 1e-12) << "scale " << scale;
    }
    const Eigen::SparseMatrix<double> other = laplacian(31);
    const Eigen::VectorXd y_ref = Eigen::VectorXd::Ones(31);
    solver.factorize(other, symmetry, "new pattern");
    EXPECT_LT((solver.solve(Eigen::VectorXd(other * y_ref)) - y_ref).norm(), 1e-12);
  }
}

// Reference: manufactured solutions, 1e-12 relative (round-off at condition ~ 240); refactorised
// with new values on the same pattern (the gathered pre-permuted values must be the new ones),
// and a new pattern analysed afresh.
TEST(SparseSolver, SupernodalCholeskySolvesAndRefactorises) {
  SparseSolver solver;
  const Eigen::MatrixXd x_ref = Eigen::MatrixXd::Random(24 * 24, 5);
  for (double shift : {0.0, 2.0, 0.01}) {
    const Eigen::SparseMatrix<double> k = gridLaplacian(24, shift);
    solver.factorize(k, Symmetry::SymmetricPositiveDefinite, "grid laplacian");
    const Eigen::MatrixXd x = solver.solve(Eigen::MatrixXd(k * x_ref));
    EXPECT_LT((x - x_ref).norm() / x_ref.norm(), 1e-12) << "shift " << shift;
  }
  const Eigen::SparseMatrix<double> other = gridLaplacian(25);
  const Eigen::VectorXd y_ref = Eigen::VectorXd::LinSpaced(625, -1.0, 1.0);
  solver.factorize(other, Symmetry::SymmetricPositiveDefinite, "new pattern");
  EXPECT_LT((solver.solve(Eigen::VectorXd(other * y_ref)) - y_ref).norm() / y_ref.norm(), 1e-12);
}

// B^T A^-1 B by the forward half (W^T W, W = L^-1 P B), and A^-1 B from W by the backward half,
// against B^T (A^-1 B) and A^-1 B by UMFPACK's LU of the same A: 1e-12 relative (both backward
// stable at condition ~ 240), and exactly symmetric (W^T W's lower triangle mirrored). Below 300
// unknowns (simplicial) compliance() is B^T (A^-1 B) itself: the same check, symmetric to round-off
// only (1e-14 relative).
TEST(SparseSolver, ComplianceIsBTransposeAInverseB) {
  for (int m : {24, 12}) {
    const Eigen::SparseMatrix<double> k = gridLaplacian(m, 0.5);
    const int n = m * m;
    std::vector<Eigen::Triplet<double>> t;  // 7 columns, a few entries each, as an interface map
    for (int c = 0; c < 7; ++c)
      for (int e = 0; e < 4; ++e)
        t.emplace_back((37 * c + 11 * e * e + 5) % n, c, 1.0 + 0.1 * c - 0.3 * e);
    Eigen::SparseMatrix<double> B(n, 7);
    B.setFromTriplets(t.begin(), t.end());
    SparseSolver cholesky, lu;
    cholesky.factorize(k, Symmetry::SymmetricPositiveDefinite, "grid laplacian");
    lu.factorize(k, Symmetry::General, "grid laplacian, LU");
    Eigen::MatrixXd X;
    const Eigen::MatrixXd C = cholesky.compliance(B, &X);
    const Eigen::MatrixXd X_reference = lu.solve(Eigen::MatrixXd(B));
    const Eigen::MatrixXd reference = B.transpose() * X_reference;
    EXPECT_LT((C - reference).norm() / reference.norm(), 1e-12) << m;
    EXPECT_LT((X - X_reference).norm() / X_reference.norm(), 1e-12) << m;  // A^-1 B too
    EXPECT_EQ((cholesky.compliance(B) - C).norm(), 0.0) << m;              // the same C without
    if (m == 24)
      EXPECT_EQ((C - C.transpose()).norm(), 0.0);
    else
      EXPECT_LT((C - C.transpose()).norm() / C.norm(), 1e-14);
  }
}
