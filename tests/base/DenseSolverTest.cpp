#include "base/DenseSolver.hpp"

#include <gtest/gtest.h>

#include <limits>

#include "base/Error.hpp"

using namespace flexdie;

namespace {
// B B^T + n I: symmetric positive definite with a condition number below ~10 for n = 40.
Eigen::MatrixXd spd(int n) {
  const Eigen::MatrixXd B = Eigen::MatrixXd::Random(n, n);
  return B * B.transpose() / n + Eigen::MatrixXd::Identity(n, n);
}
}  // namespace

// Reference: manufactured solutions, 1e-12 relative (round-off at condition ~ 10-100), several
// right-hand sides at once; Cholesky reads the lower triangle only (the upper one is garbage).
TEST(DenseSolver, CholeskySolvesSpdSystemFromItsLowerTriangle) {
  const Eigen::MatrixXd A = spd(40);
  Eigen::MatrixXd lower_only = A;
  lower_only.triangularView<Eigen::StrictlyUpper>().setConstant(1e30);
  const Eigen::MatrixXd x_ref = Eigen::MatrixXd::Random(40, 3);
  DenseSolver solver;
  solver.factorize(lower_only, Symmetry::SymmetricPositiveDefinite, "spd");
  EXPECT_STREQ(solver.backendName(), "LAPACK Cholesky");
  EXPECT_LT((solver.solve(Eigen::MatrixXd(A * x_ref)) - x_ref).norm() / x_ref.norm(), 1e-12);
}

TEST(DenseSolver, LuSolvesNonSymmetricSystem) {
  const Eigen::MatrixXd A = spd(40) + 0.5 * Eigen::MatrixXd::Random(40, 40);
  const Eigen::VectorXd x_ref = Eigen::VectorXd::LinSpaced(40, -1.0, 2.0);
  DenseSolver solver;
  solver.factorize(A, Symmetry::General, "general");
  EXPECT_STREQ(solver.backendName(), "LAPACK LU");
  EXPECT_LT((solver.solve(Eigen::VectorXd(A * x_ref)) - x_ref).norm() / x_ref.norm(), 1e-12);
}

TEST(DenseSolver, BreakdownsAreReportedNotWrongAnswers) {
  Eigen::MatrixXd indefinite = spd(10);
  indefinite(4, 4) = -5.0;
  DenseSolver solver;
  EXPECT_THROW(solver.factorize(indefinite, Symmetry::SymmetricPositiveDefinite, "indefinite"),
               NumericalBreakdown);
  Eigen::MatrixXd singular = spd(10);
  singular.row(3).setZero();
  singular.col(3).setZero();
  EXPECT_THROW(solver.factorize(singular, Symmetry::General, "singular"), NumericalBreakdown);
  Eigen::MatrixXd nan = spd(10);
  nan(2, 7) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(solver.factorize(nan, Symmetry::General, "nan"), NumericalBreakdown);
}
