// Exact identity: condensing each participant onto its interface DOFs and solving the interface
// system gives the same interface increments as one monolithic solve of the uncondensed system.
#include "coupler/InterfaceSystem.hpp"

#include <gtest/gtest.h>

#include "base/Error.hpp"

using namespace flexdie;

namespace {

struct FullSystem {
  Eigen::MatrixXd K;  // (ni + nb) x (ni + nb), interface DOFs last
  Eigen::VectorXd f;
  int nb;
  Eigen::SparseMatrix<double> G;  // 2m x nb
};

FullSystem randomParticipant(int ni, int nb, int m, unsigned seed) {
  std::srand(seed);
  const int n = ni + nb;
  const Eigen::MatrixXd A = Eigen::MatrixXd::Random(n, n);
  FullSystem s{
      A * A.transpose() + n * Eigen::MatrixXd::Identity(n, n), Eigen::VectorXd::Random(n), nb, {}};
  Eigen::MatrixXd G = Eigen::MatrixXd::Random(2 * m, nb);
  s.G = G.sparseView();
  return s;
}

CondensedSystem condense(const FullSystem& s) {
  const int ni = static_cast<int>(s.K.rows()) - s.nb;
  const Eigen::MatrixXd Kii = s.K.topLeftCorner(ni, ni), Kib = s.K.topRightCorner(ni, s.nb);
  const Eigen::MatrixXd Kbi = s.K.bottomLeftCorner(s.nb, ni),
                        Kbb = s.K.bottomRightCorner(s.nb, s.nb);
  CondensedSystem c;
  const Eigen::LLT<Eigen::MatrixXd> llt(Kii);
  c.S = Kbb - Kbi * llt.solve(Kib);
  c.g = s.f.tail(s.nb) - Kbi * llt.solve(s.f.head(ni));
  c.geometry.G = s.G;
  c.geometry.points = Eigen::Matrix2Xd::Zero(2, s.G.rows() / 2);
  return c;
}

// Monolithic: blockdiag(K1, K2) + P^T Kc P, P = the point map over all DOFs (zero on internal).
Eigen::VectorXd monolithic(const std::vector<FullSystem>& parts, const ContactContribution& c) {
  int n = 0, m2 = 0;
  for (const auto& p : parts) n += static_cast<int>(p.K.rows()), m2 += static_cast<int>(p.G.rows());
  Eigen::MatrixXd K = Eigen::MatrixXd::Zero(n, n), P = Eigen::MatrixXd::Zero(m2, n);
  Eigen::VectorXd f(n);
  int o = 0, q = 0;
  for (const auto& p : parts) {
    const int np = static_cast<int>(p.K.rows());
    K.block(o, o, np, np) = p.K;
    f.segment(o, np) = p.f;
    P.block(q, o + np - p.nb, p.G.rows(), p.nb) = Eigen::MatrixXd(p.G);
    o += np;
    q += static_cast<int>(p.G.rows());
  }
  const Eigen::MatrixXd Kc(c.K);
  return (K + P.transpose() * Kc * P).fullPivLu().solve(f + P.transpose() * c.f);
}

ContactContribution randomContact(int m2, bool symmetric) {
  const Eigen::MatrixXd B = Eigen::MatrixXd::Random(m2, m2);
  Eigen::MatrixXd K = B * B.transpose();
  if (!symmetric) K += 0.3 * (B - B.transpose());
  ContactContribution c;
  c.K = K.sparseView();
  c.f = Eigen::VectorXd::Random(m2);
  c.symmetric = symmetric;
  return c;
}

void expectPartitionedEqualsMonolithic(bool symmetric, const char* backend,
                                       Eigen::Index dense_limit) {
  const std::vector<FullSystem> parts{randomParticipant(7, 3, 2, 11),
                                      randomParticipant(5, 4, 3, 12)};
  const InterfaceSystem system({"sheet", "die"}, {condense(parts[0]), condense(parts[1])});
  const ContactContribution contact = randomContact(2 * 5, symmetric);
  const InterfaceSolution solution = system.solve(contact, "test", false, dense_limit);
  EXPECT_STREQ(solution.backend, backend);
  const Eigen::VectorXd x = monolithic(parts, contact);
  // Interface DOFs of the monolithic solution: the last nb of each participant's block.
  const Eigen::VectorXd x1 = x.segment(7, 3), x2 = x.segment(10 + 5, 4);
  // Tolerance 1e-12 relative: round-off of two different factorisations of ~20 unknowns with a
  // condition number below 1e3.
  EXPECT_LT((solution.dx[0] - x1).norm() / x1.norm(), 1e-12);
  EXPECT_LT((solution.dx[1] - x2).norm() / x2.norm(), 1e-12);
}

}  // namespace

// Small systems are assembled dense (LAPACK); a dense limit of 0 forces the sparse path.
TEST(InterfaceSystem, CondensedEqualsMonolithicWithCholesky) {
  expectPartitionedEqualsMonolithic(true, "LAPACK Cholesky", InterfaceSystem::kDenseLimit);
  expectPartitionedEqualsMonolithic(true, "CHOLMOD", 0);
}

TEST(InterfaceSystem, CondensedEqualsMonolithicWithLuWhenNonSymmetric) {
  expectPartitionedEqualsMonolithic(false, "LAPACK LU", InterfaceSystem::kDenseLimit);
  expectPartitionedEqualsMonolithic(false, "UMFPACK", 0);
}

TEST(InterfaceSystem, UnknownSurfaceIsAUserErrorListingTheDeclaredOnes) {
  CondensedSystem c;
  c.S = Eigen::MatrixXd::Identity(1, 1);
  c.g = Eigen::VectorXd::Zero(1);
  c.geometry.points = Eigen::Matrix2Xd::Zero(2, 1);
  c.geometry.G.resize(2, 1);
  c.geometry.surfaces.push_back({"bottom", {0}, -1});
  const InterfaceSystem system({"sheet"}, {c});
  try {
    system.surface("sheet.top");
    FAIL();
  } catch (const UserError& e) {
    EXPECT_NE(std::string(e.what()).find("sheet.bottom"), std::string::npos) << e.what();
  }
  EXPECT_THROW(system.surface("die.top"), UserError);
}

// The coupling study's condition estimate against the exact 1-norm condition: for
// S = diag(2, 1000) without contact, ||A||_1 ||A^-1||_1 = 1000 * 0.5 = 500 (Hager's estimate is
// exact on a diagonal matrix: 1e-12); for a dense random system against the condition computed
// from the explicit inverse (Hager/Higham is a lower bound, usually within a factor 3: asserted
// between 1/3 and 1 of it).
TEST(InterfaceSystem, ConditionEstimateMatchesTheExactOneNormCondition) {
  CondensedSystem c;
  c.S = Eigen::Vector2d(2.0, 1000.0).asDiagonal();
  c.g = Eigen::Vector2d(1.0, 1.0);
  c.geometry.points = Eigen::Matrix2Xd::Zero(2, 1);
  c.geometry.G.resize(2, 2);
  const InterfaceSystem diagonal({"sheet"}, {c});
  ContactContribution none;
  none.K.resize(2, 2);
  none.f = Eigen::VectorXd::Zero(2);
  EXPECT_EQ(diagonal.solve(none, "test").condition, 0.0);  // not asked for
  EXPECT_NEAR(diagonal.solve(none, "test", true).condition, 500.0, 500.0 * 1e-12);

  const std::vector<FullSystem> parts{randomParticipant(7, 3, 2, 11),
                                      randomParticipant(5, 4, 3, 12)};
  const InterfaceSystem system({"sheet", "die"}, {condense(parts[0]), condense(parts[1])});
  const ContactContribution contact = randomContact(2 * 5, false);
  Eigen::MatrixXd A = Eigen::MatrixXd::Zero(7, 7);
  A.topLeftCorner(3, 3) = system.blocks()[0].S;
  A.bottomRightCorner(4, 4) = system.blocks()[1].S;
  Eigen::MatrixXd G = Eigen::MatrixXd::Zero(10, 7);
  G.topLeftCorner(4, 3) = Eigen::MatrixXd(parts[0].G);
  G.bottomRightCorner(6, 4) = Eigen::MatrixXd(parts[1].G);
  A += G.transpose() * Eigen::MatrixXd(contact.K) * G;
  const double exact =
      A.cwiseAbs().colwise().sum().maxCoeff() * A.inverse().cwiseAbs().colwise().sum().maxCoeff();
  const double estimate = system.solve(contact, "test", true).condition;
  EXPECT_LE(estimate, exact * (1 + 1e-10));
  EXPECT_GE(estimate, exact / 3);
}
