// An analytic rigid tool (zero DOFs): line segments and circular arcs in walking order
// (SceneParameters RigidToolParameters). Gives, for any point, the closest point on the tool,
// the outward normal there (away from the tool's material, by the scene's outward_side) and the
// signed gap g = (x - x_c) . n (g < 0: penetration).
#pragma once

#include <Eigen/Dense>
#include <string>
#include <vector>

#include "base/SceneParameters.hpp"

namespace flexdie {

struct ClosestPoint {
  Eigen::Vector2d point = Eigen::Vector2d::Zero();
  Eigen::Vector2d normal = Eigen::Vector2d::UnitZ().head<2>();  // outward, unit
  Eigen::Vector2d tangent = Eigen::Vector2d::UnitX();           // walking direction, unit
  double gap = 0;                                               // (x - point) . normal
  double distance = 0;                                          // |x - point|
  int piece = -1;
  double xi = 0;        // position along the piece
  int beyond_ends = 0;  // -1 / +1: the point projects before the tool's first / past its last end
};

class RigidToolSurface {
 public:
  explicit RigidToolSurface(const RigidToolParameters& parameters);
  const std::string& name() const { return name_; }
  ClosestPoint closest(const Eigen::Vector2d& x) const;

 private:
  struct Piece {
    bool arc = false;
    Eigen::Vector2d a, b;                   // segment ends
    Eigen::Vector2d centre;                 // arc
    double radius = 0, start = 0, end = 0;  // arc angles [rad], counter-clockwise start -> end
  };
  ClosestPoint onSegment(const Piece& p, const Eigen::Vector2d& x) const;
  ClosestPoint onArc(const Piece& p, const Eigen::Vector2d& x) const;

  std::string name_;
  std::vector<Piece> pieces_;
  int outward_side_ = 1;
};

// (tr, tz) turned by +90 degrees times side: the outward normal convention of Surface.
inline Eigen::Vector2d outwardNormal(const Eigen::Vector2d& tangent, int side) {
  return side * Eigen::Vector2d(-tangent.y(), tangent.x());
}

}  // namespace flexdie
