// Assembly of a symmetric sparse tangent into a fixed pattern (2 DOFs per node): the pattern is
// built once from the node groups that couple (each group's nodes couple pairwise), and every
// later assembly only adds values into K's value array, without a search for the dense blocks
// whose positions were listed when the pattern was built.
// Threaded assembly: the blocks in two fixed halves on two threads, each into its own value
// array, summed in a fixed order, so K is the same on any machine (docs/performance.md,
// "Design choices").
#pragma once

#include <Eigen/Dense>
#include <Eigen/Sparse>
#include <functional>
#include <vector>

namespace flexdie {

class FixedPatternAssembler {
 public:
  // The pattern of `node_count` nodes: `blocks` are the node lists (ascending) of the dense
  // blocks scatterBlock adds by listed position; `couplings` further groups that only enter
  // the pattern (their blocks go through scatterAdd).
  void build(int node_count, const std::vector<std::vector<int>>& blocks,
             const std::vector<std::vector<int>>& couplings);

  const Eigen::SparseMatrix<double>& matrix() const { return K_; }
  Eigen::Index nonZeros() const { return K_.nonZeros(); }

  // K's values = constant + the blocks `work(begin, end, values)` adds for the block range
  // [begin, end) of [0, count): the first half into K's values, the second on its own thread
  // into a second array, added after. An exception of either half reaches the caller.
  const Eigen::SparseMatrix<double>& assemble(
      const std::vector<double>& constant, size_t count,
      const std::function<void(size_t begin, size_t end, double* values)>& work);

  // Into `values` (K's value array): the dense block over `dofs` (ascending), by search in the
  // pattern; block `block` of build() (DOF order: node by node, u_r then u_z), by position.
  void scatterAdd(const std::vector<int>& dofs, const Eigen::MatrixXd& block, double* values) const;
  void scatterBlock(size_t block, const Eigen::MatrixXd& K, double* values) const;

 private:
  void listPositions(const std::vector<std::vector<int>>& blocks);

  Eigen::SparseMatrix<double> K_;
  // Where block k's entries go in K's value array: entry (2a, 2b) of node pair (a, b) at
  // positions[b * nodes + a], (2a + 1, 2b) right after it, and column 2b + 1's two entries
  // column_length[b] further on (the two columns of a node share their row pattern).
  struct BlockPositions {
    std::vector<int> positions;
    std::vector<int> column_length;
  };
  std::vector<BlockPositions> blocks_;
  std::vector<double> second_half_values_;
};

}  // namespace flexdie
