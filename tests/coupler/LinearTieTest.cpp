// coupler/LinearTie: springs of stiffness k between the j-th points of two surfaces, energy
// 1/2 k |d_a - d_b|^2, so Kc = k [I -I; -I I] on each pair's (d_a, d_b) and fc = 0. Checked on
// two participants with two points each, the second's surface listing its points in reverse.
#include "coupler/LinearTie.hpp"

#include <gtest/gtest.h>

#include "base/Error.hpp"

using namespace flexdie;

namespace {

constexpr double kTie = 40.0;  // N/mm

CondensedSystem chainEnd(std::vector<int> surface_points) {
  CondensedSystem c;
  c.S = Eigen::MatrixXd::Identity(4, 4);
  c.g = Eigen::VectorXd::Zero(4);
  c.geometry.points = Eigen::Matrix2Xd::Zero(2, 2);
  c.geometry.G.resize(4, 4);
  c.geometry.G.setIdentity();
  c.geometry.surfaces.push_back({"end", std::move(surface_points), +1});
  return c;
}

InterfaceSystem twoChains() {
  return InterfaceSystem({"left", "right"}, {chainEnd({0, 1}), chainEnd({1, 0})});
}

}  // namespace

// Global points: left 0, 1; right 2, 3; the ties join 0-3 and 1-2. Entries exact: each is k or
// -k, written once.
TEST(LinearTie, StiffnessIsTheSpringsClosedForm) {
  const InterfaceSystem system = twoChains();
  const ContactContribution c = linearTies(system, {{"left.end", "right.end", kTie}});
  const Eigen::MatrixXd K = Eigen::MatrixXd(c.K);
  Eigen::MatrixXd expected = Eigen::MatrixXd::Zero(8, 8);
  for (const auto& [p, q] : {std::pair{0, 3}, std::pair{1, 2}})
    for (int i = 0; i < 2; ++i) {
      expected(2 * p + i, 2 * p + i) = expected(2 * q + i, 2 * q + i) = kTie;
      expected(2 * p + i, 2 * q + i) = expected(2 * q + i, 2 * p + i) = -kTie;
    }
  EXPECT_EQ(K, expected);
  EXPECT_EQ(c.f, Eigen::VectorXd::Zero(8));
  EXPECT_TRUE(c.symmetric);
}

// The energy identity 1/2 d^T Kc d = 1/2 k sum |d_a - d_b|^2 for a displacement, and zero force
// for a common translation of all points. Tolerance 1e-12 relative: sums of a few products.
TEST(LinearTie, EnergyIsHalfKTimesTheSquaredStretch) {
  const InterfaceSystem system = twoChains();
  const ContactContribution c = linearTies(system, {{"left.end", "right.end", kTie}});
  Eigen::VectorXd d(8);
  d << 0.1, -0.2, 0.3, 0.05, -0.4, 0.7, 0.25, -0.15;
  const double stretch = (d.segment<2>(0) - d.segment<2>(6)).squaredNorm() +
                         (d.segment<2>(2) - d.segment<2>(4)).squaredNorm();
  const double energy = 0.5 * d.dot(c.K * d);
  EXPECT_NEAR(energy, 0.5 * kTie * stretch, 1e-12 * energy);
  Eigen::VectorXd translation(8);
  translation << 1, 2, 1, 2, 1, 2, 1, 2;
  EXPECT_EQ((c.K * translation).norm(), 0.0);
}

TEST(LinearTie, SurfacesOfUnequalSizeAreAUserError) {
  const InterfaceSystem system({"left", "right"}, {chainEnd({0, 1}), chainEnd({1})});
  EXPECT_THROW(linearTies(system, {{"left.end", "right.end", kTie}}), UserError);
}
