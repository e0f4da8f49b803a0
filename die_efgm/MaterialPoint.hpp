// A material point of the die body (a background-cell Gauss point or a node's nodal-integration
// point) with its state, and the two 2D kinematics the body offers.
#pragma once

#include <Eigen/Dense>
#include <sstream>
#include <string>

#include "die_efgm/MlsShapeFunctions.hpp"

namespace flexdie {

// Axisymmetric: (r, z, theta) with eps_tt = u_r / r and the ring measure 2 pi r; plane strain:
// eps_tt = 0 and unit thickness.
enum class Kinematics { Axisymmetric, PlaneStrain };

struct MaterialPoint {
  Eigen::Vector2d X;  // reference position
  double weight = 0;  // reference volume weight: 2 pi R dA (axisymmetric) or dA
  int cell = 0;       // its projection domain (ProjectionCell)
  ShapeValues shape;  // reference-configuration MLS values and gradients
  Eigen::Matrix3d F = Eigen::Matrix3d::Identity();  // (r, z, theta)
  Eigen::Matrix3d sigma = Eigen::Matrix3d::Zero();  // Cauchy stress
  double equivalent_strain = 0;                     // sum of sqrt(2/3 de' : de')
};

// "die material point q (cell c, reference (r, z) = (R, Z))", for diagnostics.
inline std::string materialPointName(int q, const MaterialPoint& p) {
  std::ostringstream s;
  s << "die material point " << q << " (cell " << p.cell << ", reference (r, z) = (" << p.X(0)
    << ", " << p.X(1) << "))";
  return s.str();
}

}  // namespace flexdie
