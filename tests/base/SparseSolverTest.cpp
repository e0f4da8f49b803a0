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

TEST(SparseSolver, IndefiniteMatrixIsABreakdownNotAWrongAnswer) {
  auto k = laplacian(10);
  k.coeffRef(4, 4) = -5.0;
  SparseSolver solver;
  EXPECT_THROW(solver.factorize(k, Symmetry::SymmetricPositiveDefinite, "indefinite"),
               NumericalBreakdown);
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
      const Eigen::SparseMatrix<double> k = scale * laplacian(30, symmetry == Symmetry::General ? 0.2 : 0.0);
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
