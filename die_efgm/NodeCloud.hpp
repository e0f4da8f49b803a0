// The die's node cloud in the reference configuration: a grid of nodes_radial x nodes_axial
// nodes over a rectangle (r, z), optionally perturbed (hard variant H4), and the per-node support
// radius rho_I = dilation * h_I, with h_I the local nodal spacing (the largest distance from node I
// to its grid neighbours: left, right, below, above).
//
// Boundary nodes stay on their side of the rectangle: a perturbed side node only slides along its
// side and the four corners never move, so essential conditions and the interface surface always
// have nodes on them.
#pragma once

#include <Eigen/Dense>
#include <vector>

#include "base/DieParameters.hpp"

namespace flexdie {

// Reference domain [r_min, r_max] x [z_min, z_max] [mm].
struct RectangleDomain {
  double r_min = 0, r_max = 1, z_min = 0, z_max = 1;
};

// The four sides of the rectangle: Inner r = r_min (the symmetry axis when r_min = 0),
// Outer r = r_max, Bottom z = z_min, Top z = z_max.
enum class DomainSide { Inner, Outer, Bottom, Top };

class NodeCloud {
 public:
  NodeCloud(const RectangleDomain& domain, int nodes_radial, int nodes_axial, double dilation,
            const CloudPerturbation& perturbation);

  int size() const { return static_cast<int>(positions_.cols()); }
  int nodesRadial() const { return nodes_radial_; }
  int nodesAxial() const { return nodes_axial_; }
  const RectangleDomain& domain() const { return domain_; }
  const Eigen::Matrix2Xd& positions() const { return positions_; }
  Eigen::Vector2d position(int node) const { return positions_.col(node); }
  double spacing(int node) const { return spacing_(node); }
  double supportRadius(int node) const { return support_(node); }
  const Eigen::VectorXd& supportRadii() const { return support_; }
  double maxSupportRadius() const { return support_.maxCoeff(); }
  // Nominal spacing of the unperturbed grid, max(h_r, h_z).
  double nominalSpacing() const;
  // Node index of grid position (i radial, j axial).
  int index(int i, int j) const { return j * nodes_radial_ + i; }
  // The nodes on one side, ordered by increasing r (Bottom, Top) or z (Inner, Outer).
  std::vector<int> sideNodes(DomainSide side) const;

 private:
  void perturb(const CloudPerturbation& perturbation);
  void computeSupports(double dilation);

  RectangleDomain domain_;
  int nodes_radial_ = 0;
  int nodes_axial_ = 0;
  Eigen::Matrix2Xd positions_;
  Eigen::VectorXd spacing_;
  Eigen::VectorXd support_;
};

}  // namespace flexdie
