// Stabilized conforming nodal integration (SCNI; Chen, Wu, Yoon & You 2001) of the EFG weak
// form: one integration point per node, whose "gradient" is the strain smoothing of the MLS
// shape functions over the node's smoothing cell Omega_L (a dual cell of the logical node grid:
// the polygon through the centroids of the surrounding grid quadrilaterals and the midpoints of
// the grid edges, so that neighbouring cells share their sides and the cells tile the domain).
//
// Axisymmetric smoothing, weighted with r (the ring measure), by the divergence theorem:
//   G_I = (1 / (A_L rbar_L)) [ oint_{dOmega_L} Phi_I n r ds - A_L Phi_I(xbar_L) e_r ],
// hoop term Phi_I(xbar_L) / rbar_L and volume weight 2 pi rbar_L A_L, with xbar_L the cell's
// centroid. For a linear field u both G u and the hoop term are exact, and for a hydrostatic
// stress the discrete equilibrium sum_L w_L (G_I^T sigma + hoop) equals the boundary integral
// oint Phi_I n sigma 2 pi r ds exactly (the integration constraint of Chen et al. in its
// axisymmetric form). Plane strain: G_I = (1 / A_L) oint Phi_I n ds, weight A_L.
//
// Each node is its own volume: its Jacobian is (exactly for an affine field, approximately
// otherwise) the ratio of its smoothing cell's deformed to reference volume, so no pattern of
// point volumes inside a cell can hide from the energy (the
// intra-cell mode of the background-cell F-bar, docs/validation-die.md), and one volume
// constraint per node against two displacement parameters does not lock.
#pragma once

#include <Eigen/Dense>
#include <vector>

#include "die_efgm/MlsShapeFunctions.hpp"
#include "die_efgm/NodeCloud.hpp"

namespace flexdie {

// A sub-cell of a smoothing cell: each quadrant (node, edge midpoint, grid-cell centroid, edge
// midpoint) split along the node-centroid diagonal into two triangles (two at a corner node,
// four at a side node, eight inside), with its own smoothed gradient G_s; `difference` holds
// G_s - G_L over the point's nodes (row 0 d/dr, row 1 d/dz). Zero for every linear field.
struct SmoothingSubcell {
  double weight = 0;  // reference volume 2 pi rbar_s A_s (axisymmetric) or A_s
  Eigen::Matrix2Xd difference;
};

struct NodalIntegrationPoint {
  Eigen::Vector2d X;  // centroid of the smoothing cell (reference) [mm]
  double area = 0;    // A_L [mm^2] (no 2 pi r)
  ShapeValues shape;  // phi at the centroid; dphi_dr, dphi_dz the smoothed gradients G_I
  std::vector<SmoothingSubcell> subcells;
};

class StabilizedNodalQuadrature {
 public:
  // `edge_order` Gauss points on each side of each smoothing cell.
  StabilizedNodalQuadrature(const NodeCloud& cloud, const MlsShapeFunctions& shapes, int edge_order,
                            bool axisymmetric);

  // One point per node, in node order.
  const std::vector<NodalIntegrationPoint>& points() const { return points_; }

  // The smoothing cell of a node: polygon vertices counter-clockwise (reference).
  static std::vector<Eigen::Vector2d> smoothingCell(const NodeCloud& cloud, int node);
  // Its sub-cells (two triangles per quadrant inside the grid), each counter-clockwise, node
  // first.
  static std::vector<std::vector<Eigen::Vector2d>> smoothingSubcells(const NodeCloud& cloud,
                                                                     int node);

 private:
  std::vector<NodalIntegrationPoint> points_;
};

}  // namespace flexdie
