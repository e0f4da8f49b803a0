// The projection domains of the die body: a background cell with its Gauss points, or with
// nodal integration one node's point, over which the volumetric strain is projected (B-bar /
// F-bar) and whose dense tangent block is assembled at once.
#pragma once

#include <vector>

#include "die_efgm/MaterialPoint.hpp"

namespace flexdie {

// The cell's points, the union of their neighbour nodes (ascending) with its DOFs (2 per node),
// and per point where each of the point's nodes sits in that union.
struct ProjectionCell {
  std::vector<int> nodes;
  std::vector<int> dofs;
  std::vector<int> points;
  std::vector<std::vector<int>> local;
  std::vector<char> local_is_identity;  // per point: its nodes are the cell's, in order
};

// The `count` cells of the points (MaterialPoint::cell), each point in its cell in point order.
std::vector<ProjectionCell> projectionCells(const std::vector<MaterialPoint>& points, size_t count);

}  // namespace flexdie
