#include "die_efgm/FixedPatternAssembler.hpp"

#include <algorithm>
#include <future>

#include "base/Error.hpp"

namespace flexdie {

// Node adjacency from the groups, expanded to 2 DOFs per node.
void FixedPatternAssembler::build(int node_count, const std::vector<std::vector<int>>& blocks,
                                  const std::vector<std::vector<int>>& couplings) {
  std::vector<std::vector<int>> adjacency(node_count);
  auto couple = [&adjacency](const std::vector<int>& nodes) {
    for (int a : nodes) adjacency[a].insert(adjacency[a].end(), nodes.begin(), nodes.end());
  };
  for (const std::vector<int>& nodes : blocks) couple(nodes);
  for (const std::vector<int>& nodes : couplings) couple(nodes);
  K_ = Eigen::SparseMatrix<double>(2 * node_count, 2 * node_count);
  size_t nonzeros = 0;
  for (auto& list : adjacency) {
    std::sort(list.begin(), list.end());
    list.erase(std::unique(list.begin(), list.end()), list.end());
    nonzeros += 4 * list.size();
  }
  K_.reserve(Eigen::Index(nonzeros));
  for (int node = 0; node < node_count; ++node) {
    for (int c = 0; c < 2; ++c) {
      K_.startVec(2 * node + c);
      for (int other : adjacency[node]) {
        K_.insertBack(2 * other, 2 * node + c) = 0.0;
        K_.insertBack(2 * other + 1, 2 * node + c) = 0.0;
      }
    }
  }
  K_.finalize();
  K_.makeCompressed();
  listPositions(blocks);
}

void FixedPatternAssembler::listPositions(const std::vector<std::vector<int>>& blocks) {
  const int* outer = K_.outerIndexPtr();
  const int* rows = K_.innerIndexPtr();
  blocks_.assign(blocks.size(), {});
  for (size_t k = 0; k < blocks.size(); ++k) {
    const std::vector<int>& nodes = blocks[k];
    BlockPositions& block = blocks_[k];
    const size_t nc = nodes.size();
    block.positions.resize(nc * nc);
    block.column_length.resize(nc);
    for (size_t b = 0; b < nc; ++b) {
      const int column = 2 * nodes[b];
      block.column_length[b] = outer[column + 1] - outer[column];
      for (size_t a = 0; a < nc; ++a) {
        const int* row =
            std::lower_bound(rows + outer[column], rows + outer[column + 1], 2 * nodes[a]);
        FLEXDIE_ASSERT(*row == 2 * nodes[a] && row[1] == 2 * nodes[a] + 1,
                       "die: a cell's node pair is missing from the stiffness pattern");
        block.positions[b * nc + a] = int(row - rows);
      }
    }
  }
}

const Eigen::SparseMatrix<double>& FixedPatternAssembler::assemble(
    const std::vector<double>& constant, size_t count,
    const std::function<void(size_t begin, size_t end, double* values)>& work) {
  FLEXDIE_ASSERT(constant.size() == size_t(K_.nonZeros()), "constant part of another pattern");
  second_half_values_.assign(size_t(K_.nonZeros()), 0.0);
  double* values = K_.valuePtr();
  std::copy(constant.begin(), constant.end(), values);
  const size_t half = count / 2;
  std::future<void> second =
      std::async(std::launch::async, [&] { work(half, count, second_half_values_.data()); });
  work(0, half, values);
  second.get();
  for (size_t i = 0; i < second_half_values_.size(); ++i) values[i] += second_half_values_[i];
  return K_;
}

void FixedPatternAssembler::scatterAdd(const std::vector<int>& dofs, const Eigen::MatrixXd& block,
                                       double* values) const {
  const int* outer = K_.outerIndexPtr();
  const int* rows = K_.innerIndexPtr();
  for (size_t b = 0; b < dofs.size(); ++b) {
    int position = outer[dofs[b]];
    for (size_t a = 0; a < dofs.size(); ++a) {
      while (rows[position] < dofs[a]) ++position;
      values[position] += block(a, b);
    }
  }
}

void FixedPatternAssembler::scatterBlock(size_t k, const Eigen::MatrixXd& K, double* values) const {
  const BlockPositions& block = blocks_[k];
  const Eigen::Index nc = Eigen::Index(block.column_length.size());
  for (Eigen::Index b = 0; b < nc; ++b) {
    const int* position = block.positions.data() + b * nc;
    const int next = block.column_length[size_t(b)];
    for (Eigen::Index a = 0; a < nc; ++a) {
      double* v = values + position[a];
      v[0] += K(2 * a, 2 * b);
      v[1] += K(2 * a + 1, 2 * b);
      v[next] += K(2 * a, 2 * b + 1);
      v[next + 1] += K(2 * a + 1, 2 * b + 1);
    }
  }
}

}  // namespace flexdie
