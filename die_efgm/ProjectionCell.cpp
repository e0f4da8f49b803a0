#include "die_efgm/ProjectionCell.hpp"

#include <algorithm>

namespace flexdie {

namespace {

void collectNodes(ProjectionCell& cell, const std::vector<MaterialPoint>& points) {
  for (int q : cell.points)
    cell.nodes.insert(cell.nodes.end(), points[q].shape.nodes.begin(), points[q].shape.nodes.end());
  std::sort(cell.nodes.begin(), cell.nodes.end());
  cell.nodes.erase(std::unique(cell.nodes.begin(), cell.nodes.end()), cell.nodes.end());
  for (int node : cell.nodes) {
    cell.dofs.push_back(2 * node);
    cell.dofs.push_back(2 * node + 1);
  }
}

}  // namespace

std::vector<ProjectionCell> projectionCells(const std::vector<MaterialPoint>& points,
                                            size_t count) {
  std::vector<ProjectionCell> cells(count);
  for (size_t q = 0; q < points.size(); ++q) cells[points[q].cell].points.push_back(int(q));
  for (ProjectionCell& cell : cells) {
    collectNodes(cell, points);
    for (int q : cell.points) {
      std::vector<int> local;
      for (int node : points[q].shape.nodes)
        local.push_back(
            int(std::lower_bound(cell.nodes.begin(), cell.nodes.end(), node) - cell.nodes.begin()));
      bool identity = local.size() == cell.nodes.size();
      for (size_t a = 0; identity && a < local.size(); ++a) identity = local[a] == int(a);
      cell.local_is_identity.push_back(identity);
      cell.local.push_back(std::move(local));
    }
  }
  return cells;
}

}  // namespace flexdie
