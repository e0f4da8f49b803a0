// CellGridNeighbourSearch (die_efgm/CellGridNeighbourSearch.hpp) against a brute-force search:
// on a random cloud with random support radii, for random query points (and the nodes
// themselves), the nodes it finds are exactly those with |x - x_I| < rho_I, in ascending order.
// Exact equality: both evaluate the same strict inequality |x - x_I|^2 < rho_I^2 on the same
// numbers.
#include <gtest/gtest.h>

#include <random>
#include <vector>

#include "die_efgm/CellGridNeighbourSearch.hpp"

namespace flexdie {
namespace {

std::vector<int> bruteForce(const Eigen::Matrix2Xd& positions, const Eigen::VectorXd& radii,
                            const Eigen::Vector2d& x) {
  std::vector<int> nodes;
  for (Eigen::Index i = 0; i < positions.cols(); ++i)
    if ((positions.col(i) - x).squaredNorm() < radii(i) * radii(i)) nodes.push_back(int(i));
  return nodes;
}

TEST(CellGridNeighbourSearch, FindsExactlyTheBruteForceNeighbours) {
  std::mt19937 random(17);
  std::uniform_real_distribution<double> r(0.0, 50.0), z(-5.0, 35.0), rho(0.5, 6.0);
  const int n = 400;
  Eigen::Matrix2Xd positions(2, n);
  Eigen::VectorXd radii(n);
  for (int i = 0; i < n; ++i) {
    positions.col(i) << r(random), z(random);
    radii(i) = rho(random);
  }
  const CellGridNeighbourSearch search(positions, radii);
  std::vector<Eigen::Vector2d> queries;
  for (int k = 0; k < 2000; ++k) queries.emplace_back(r(random), z(random));
  for (int i = 0; i < n; ++i) queries.push_back(positions.col(i));
  std::vector<int> found;
  size_t total = 0;
  for (const Eigen::Vector2d& x : queries) {
    search.query(x, found);
    EXPECT_EQ(found, bruteForce(positions, radii, x)) << "at (" << x(0) << ", " << x(1) << ")";
    total += found.size();
  }
  EXPECT_GT(total, queries.size());  // the supports overlap: the test is not vacuous
}

}  // namespace
}  // namespace flexdie
