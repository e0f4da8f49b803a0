// Background-cell Gauss quadrature of the EFG weak form (Belytschko, Lu & Gu 1994): the reference
// rectangle is cut into a grid of cells (by default one per nodal interval, (nr-1) x (nz-1)) with
// order x order Gauss-Legendre points each; boundary integrals use order points per side segment.
// The points are material points: they are laid out once in the reference configuration and
// then carried by the body's motion (no remeshing, ever).
#pragma once

#include <Eigen/Dense>
#include <vector>

#include "die_efgm/NodeCloud.hpp"

namespace flexdie {

struct QuadraturePoint {
  Eigen::Vector2d X;  // reference position [mm]
  double area = 0;    // reference area weight dA [mm^2] (no 2 pi r)
  int cell = 0;       // background cell
};

class BackgroundCellQuadrature {
 public:
  BackgroundCellQuadrature(const RectangleDomain& domain, int cells_radial, int cells_axial,
                           int order);

  const std::vector<QuadraturePoint>& points() const { return points_; }
  int cellCount() const { return cells_radial_ * cells_axial_; }
  // Points on one side of the rectangle between consecutive side nodes (their reference
  // positions), `area` holding the segment length weight ds [mm].
  static std::vector<QuadraturePoint> sidePoints(const NodeCloud& cloud, DomainSide side,
                                                 int order);

 private:
  int cells_radial_ = 0;
  int cells_axial_ = 0;
  std::vector<QuadraturePoint> points_;
};

}  // namespace flexdie
