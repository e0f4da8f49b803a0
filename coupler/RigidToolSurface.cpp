#include "coupler/RigidToolSurface.hpp"

#include <cmath>
#include <numbers>

#include "base/Error.hpp"

namespace flexdie {

RigidToolSurface::RigidToolSurface(const RigidToolParameters& p)
    : name_(p.name), outward_side_(p.outward_side) {
  for (const auto& piece : p.pieces) {
    Piece q;
    if (piece.segment) {
      q.a = {piece.segment->r0, piece.segment->z0};
      q.b = {piece.segment->r1, piece.segment->z1};
      if ((q.b - q.a).norm() == 0)
        throw UserError("rigid tool '" + name_ + "': a segment has zero length");
    } else {
      FLEXDIE_ASSERT(piece.arc.has_value(), "a rigid piece is a segment or an arc");
      q.arc = true;
      q.centre = {piece.arc->centre_r, piece.arc->centre_z};
      q.radius = piece.arc->radius;
      q.start = piece.arc->start_deg * std::numbers::pi / 180;
      q.end = piece.arc->end_deg * std::numbers::pi / 180;
      if (!(q.end > q.start))
        throw UserError("rigid tool '" + name_ + "': an arc needs end_deg > start_deg");
    }
    pieces_.push_back(q);
  }
}

ClosestPoint RigidToolSurface::onSegment(const Piece& p, const Eigen::Vector2d& x) const {
  const Eigen::Vector2d d = p.b - p.a;
  ClosestPoint c;
  const double xi_free = (x - p.a).dot(d) / d.squaredNorm();
  c.beyond_ends = xi_free < -1e-9 ? -1 : (xi_free > 1 + 1e-9 ? 1 : 0);
  c.xi = std::clamp(xi_free, 0.0, 1.0);
  c.point = p.a + c.xi * d;
  c.tangent = d.normalized();
  c.normal = outwardNormal(c.tangent, outward_side_);
  return c;
}

ClosestPoint RigidToolSurface::onArc(const Piece& p, const Eigen::Vector2d& x) const {
  const Eigen::Vector2d v = x - p.centre;
  double angle = std::atan2(v.y(), v.x());
  // Bring the angle into [start, start + 2 pi) and clamp to the arc.
  while (angle < p.start) angle += 2 * std::numbers::pi;
  while (angle >= p.start + 2 * std::numbers::pi) angle -= 2 * std::numbers::pi;
  ClosestPoint c;
  if (angle > p.end) {
    const double past_end = angle - p.end, before_start = p.start + 2 * std::numbers::pi - angle;
    angle = past_end < before_start ? p.end : p.start;
    c.beyond_ends = past_end < before_start ? 1 : -1;
  }
  c.xi = (angle - p.start) / (p.end - p.start);
  c.point = p.centre + p.radius * Eigen::Vector2d(std::cos(angle), std::sin(angle));
  c.tangent = Eigen::Vector2d(-std::sin(angle), std::cos(angle));  // counter-clockwise walk
  c.normal = outwardNormal(c.tangent, outward_side_);
  return c;
}

ClosestPoint RigidToolSurface::closest(const Eigen::Vector2d& x) const {
  ClosestPoint best;
  best.distance = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < pieces_.size(); ++i) {
    ClosestPoint c = pieces_[i].arc ? onArc(pieces_[i], x) : onSegment(pieces_[i], x);
    c.distance = (x - c.point).norm();
    c.gap = (x - c.point).dot(c.normal);
    c.piece = static_cast<int>(i);
    // Only past the first piece's start or the last piece's end is the point beyond the tool.
    const int side = c.beyond_ends;
    c.beyond_ends = (side < 0 && i == 0) ? -1 : (side > 0 && i + 1 == pieces_.size()) ? 1 : 0;
    if (c.distance < best.distance - 1e-14) best = c;
  }
  return best;
}

}  // namespace flexdie
