// coupler/RigidToolSurface on arcs: closest point, outward normal and gap against the closed
// forms of a circle. The tool is scene B's die ring entry (docs/architecture.md): the hole wall
// r = 35 walked downward, the fillet of radius 3 centred at (38, 43.978) from 180 to 270 degrees,
// the flat face z = 40.978 walked outward, outward side -1 (away from the ring, towards the
// sheet). For x = c + rho (cos phi, sin phi) with phi on the arc: closest point
// c + R (cos phi, sin phi), normal (cos phi, sin phi), gap rho - R. Tolerance 1e-12 mm: a few
// ulps of the coordinates (atan2, cos, sin of one angle).
#include "coupler/RigidToolSurface.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

using namespace flexdie;

namespace {

const Eigen::Vector2d kCentre(38.0, 43.978);
constexpr double kRadius = 3.0;
constexpr double kTolerance = 1e-12;

RigidToolParameters dieRing(bool with_segments) {
  RigidToolParameters tool;
  tool.name = "ring";
  tool.outward_side = -1;
  RigidToolParameters::Piece wall, fillet, face;
  wall.segment = RigidSegment{35.0, 50.0, 35.0, 43.978};
  fillet.arc = RigidArc{38.0, 43.978, kRadius, 180.0, 270.0};
  face.segment = RigidSegment{38.0, 40.978, 45.0, 40.978};
  if (with_segments) tool.pieces.push_back(wall);
  tool.pieces.push_back(fillet);
  if (with_segments) tool.pieces.push_back(face);
  return tool;
}

Eigen::Vector2d polar(double rho, double phi_deg) {
  const double phi = phi_deg * std::numbers::pi / 180;
  return kCentre + rho * Eigen::Vector2d(std::cos(phi), std::sin(phi));
}

void expectOnArc(const ClosestPoint& c, double rho, double phi_deg) {
  const double phi = phi_deg * std::numbers::pi / 180;
  const Eigen::Vector2d radial(std::cos(phi), std::sin(phi));
  EXPECT_LT((c.point - (kCentre + kRadius * radial)).norm(), kTolerance) << c.point.transpose();
  EXPECT_LT((c.normal - radial).norm(), kTolerance) << c.normal.transpose();
  EXPECT_LT((c.tangent - Eigen::Vector2d(-radial.y(), radial.x())).norm(), kTolerance);
  EXPECT_NEAR(c.gap, rho - kRadius, kTolerance);
  EXPECT_NEAR(c.distance, std::abs(rho - kRadius), kTolerance);
}

}  // namespace

// Both sides of the arc: outside the fillet (towards the sheet) the gap is positive, inside the
// ring's material negative, with the same closest point and normal; xi runs 0 -> 1 over the arc.
TEST(RigidToolSurface, ArcGivesTheCircleClosedFormOnBothSides) {
  const RigidToolSurface ring(dieRing(false));
  for (double phi : {190.0, 225.0, 260.0}) {
    for (double rho : {3.5, 2.0}) {
      const ClosestPoint c = ring.closest(polar(rho, phi));
      expectOnArc(c, rho, phi);
      EXPECT_NEAR(c.xi, (phi - 180.0) / 90.0, 1e-12);
      EXPECT_EQ(c.beyond_ends, 0);
    }
  }
}

// Past an end of a lone arc the closest point is that end, and the point lies beyond the tool.
TEST(RigidToolSurface, PastTheArcsEndsTheEndIsClosestAndBeyond) {
  const RigidToolSurface ring(dieRing(false));
  const ClosestPoint after = ring.closest(polar(4.0, 300.0));
  EXPECT_EQ(after.beyond_ends, 1);
  EXPECT_EQ(after.xi, 1.0);
  EXPECT_LT((after.point - polar(kRadius, 270.0)).norm(), kTolerance);
  const ClosestPoint before = ring.closest(polar(4.0, 150.0));
  EXPECT_EQ(before.beyond_ends, -1);
  EXPECT_EQ(before.xi, 0.0);
  EXPECT_LT((before.point - polar(kRadius, 180.0)).norm(), kTolerance);
}

// At the tangent points the arc meets the wall and the face with the same normal: a point 0.5
// mm off the tangent point along that normal has gap 0.5 and the tangent point as closest point
// whichever piece gives it, and is not beyond the tool.
TEST(RigidToolSurface, AtTheTangentPointsTheNormalIsContinuous) {
  const RigidToolSurface ring(dieRing(true));
  const struct {
    Eigen::Vector2d point, normal;
  } tangent_points[] = {{{35.0, 43.978}, {-1.0, 0.0}}, {{38.0, 40.978}, {0.0, -1.0}}};
  for (const auto& tp : tangent_points) {
    for (double offset : {0.5, -0.5}) {
      const ClosestPoint c = ring.closest(tp.point + offset * tp.normal);
      EXPECT_LT((c.point - tp.point).norm(), kTolerance) << tp.point.transpose();
      EXPECT_LT((c.normal - tp.normal).norm(), kTolerance) << c.normal.transpose();
      EXPECT_NEAR(c.gap, offset, kTolerance);
      EXPECT_EQ(c.beyond_ends, 0);
    }
  }
  // On the flat face beside the fillet: the face's closed form, z = 40.978 with normal -z.
  const ClosestPoint face = ring.closest({41.0, 40.5});
  EXPECT_EQ(face.piece, 2);
  EXPECT_NEAR(face.gap, 40.978 - 40.5, kTolerance);
  EXPECT_LT((face.normal - Eigen::Vector2d(0, -1)).norm(), kTolerance);
}
