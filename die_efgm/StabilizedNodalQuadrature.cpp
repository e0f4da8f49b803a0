#include "die_efgm/StabilizedNodalQuadrature.hpp"

#include <algorithm>
#include <map>
#include <optional>
#include <string>

#include "base/Error.hpp"
#include "base/GaussLegendreRule.hpp"
#include "die_efgm/RingMeasure.hpp"

namespace flexdie {

namespace {

// Quadrant k (0..3: NE, NW, SW, SE, counter-clockwise) of node `node`: the midpoint of its first
// grid edge, the centroid of its grid quadrilateral and the midpoint of its second grid edge;
// nothing when the quadrilateral lies outside the grid.
struct Quadrant {
  Eigen::Vector2d first, centroid, second;
};

std::optional<Quadrant> quadrant(const NodeCloud& cloud, int node, int k) {
  const int nr = cloud.nodesRadial(), nz = cloud.nodesAxial();
  const int i = node % nr, j = node / nr;
  const int di[5] = {1, 0, -1, 0, 1}, dj[5] = {0, 1, 0, -1, 0};  // E, N, W, S, E
  auto inside = [&](int ii, int jj) { return ii >= 0 && jj >= 0 && ii < nr && jj < nz; };
  auto at = [&](int ii, int jj) { return cloud.position(cloud.index(ii, jj)); };
  const int ia = i + di[k], ja = j + dj[k], ib = i + di[k + 1], jb = j + dj[k + 1];
  const int ic = i + di[k] + di[k + 1], jc = j + dj[k] + dj[k + 1];
  if (!(inside(ia, ja) && inside(ib, jb) && inside(ic, jc))) return std::nullopt;
  const Eigen::Vector2d x = cloud.position(node);
  return Quadrant{0.5 * (x + at(ia, ja)), 0.25 * (x + at(ia, ja) + at(ic, jc) + at(ib, jb)),
                  0.5 * (x + at(ib, jb))};
}

}  // namespace

// Walks the four quadrants counter-clockwise: an existing one contributes its first edge
// midpoint, centroid and second edge midpoint; a missing one (outside the grid) the node itself,
// which then lies on the domain's boundary.
std::vector<Eigen::Vector2d> StabilizedNodalQuadrature::smoothingCell(const NodeCloud& cloud,
                                                                      int node) {
  std::vector<Eigen::Vector2d> polygon;
  auto push = [&polygon](const Eigen::Vector2d& v) {
    if (polygon.empty() || polygon.back() != v) polygon.push_back(v);
  };
  for (int k = 0; k < 4; ++k) {
    if (const auto q = quadrant(cloud, node, k)) {
      push(q->first);
      push(q->centroid);
      push(q->second);
    } else {
      push(cloud.position(node));
    }
  }
  if (polygon.size() > 1 && polygon.front() == polygon.back()) polygon.pop_back();
  return polygon;
}

// Each quadrant (node, edge midpoint, grid-cell centroid, edge midpoint) split along the
// node-centroid diagonal: a corner node, whose cell is one quadrant, still gets two sub-cells.
std::vector<std::vector<Eigen::Vector2d>> StabilizedNodalQuadrature::smoothingSubcells(
    const NodeCloud& cloud, int node) {
  const Eigen::Vector2d x = cloud.position(node);
  std::vector<std::vector<Eigen::Vector2d>> triangles;
  for (int k = 0; k < 4; ++k) {
    if (const auto q = quadrant(cloud, node, k)) {
      triangles.push_back({x, q->first, q->centroid});
      triangles.push_back({x, q->centroid, q->second});
    }
  }
  return triangles;
}

namespace {

// The smoothing integrals of one polygon (counter-clockwise): its area and centroid, and per node
// oint Phi_I n (r) ds with the outward normal (t_z, -t_r) / |t|, plus Phi_I at the centroid.
struct PolygonSmoothing {
  double area = 0;
  Eigen::Vector2d centroid = Eigen::Vector2d::Zero();
  std::map<int, Eigen::Vector2d> flux;
  std::map<int, double> phi;  // at the centroid
};

PolygonSmoothing smooth(const std::vector<Eigen::Vector2d>& polygon,
                        const MlsShapeFunctions& shapes, const GaussLegendreRule& rule,
                        bool axisymmetric, const std::string& where) {
  PolygonSmoothing out;
  for (size_t k = 0; k < polygon.size(); ++k) {
    const Eigen::Vector2d& a = polygon[k];
    const Eigen::Vector2d& b = polygon[(k + 1) % polygon.size()];
    const double cross = a(0) * b(1) - b(0) * a(1);
    out.area += 0.5 * cross;
    out.centroid += (a + b) * cross / 6.0;
  }
  if (!(out.area > 0))
    throw UserError("die: the " + where + " is degenerate or inverted (area " +
                    std::to_string(out.area) +
                    "); the cloud perturbation is too large for nodal integration");
  out.centroid /= out.area;
  for (size_t k = 0; k < polygon.size(); ++k) {
    const Eigen::Vector2d a = polygon[k], t = polygon[(k + 1) % polygon.size()] - a;
    const Eigen::Vector2d n_ds(t(1), -t(0));  // outward normal times the side's length
    for (size_t g = 0; g < rule.points.size(); ++g) {
      const Eigen::Vector2d X = a + 0.5 * (1.0 + rule.points[g]) * t;
      const double w = 0.5 * rule.weights[g] * (axisymmetric ? X(0) : 1.0);
      const ShapeValues s = shapes.evaluate(X, false, where);
      for (size_t m = 0; m < s.nodes.size(); ++m) {
        auto [it, fresh] = out.flux.try_emplace(s.nodes[m], Eigen::Vector2d::Zero());
        it->second += w * s.phi(Eigen::Index(m)) * n_ds;
      }
    }
  }
  const ShapeValues c = shapes.evaluate(out.centroid, false, where);
  for (size_t m = 0; m < c.nodes.size(); ++m) out.phi[c.nodes[m]] = c.phi(Eigen::Index(m));
  return out;
}

// G_I of the polygon for node I (zero if I does not reach it).
Eigen::Vector2d gradient(const PolygonSmoothing& p, int node, bool axisymmetric) {
  const auto f = p.flux.find(node);
  const auto v = p.phi.find(node);
  Eigen::Vector2d g = f == p.flux.end() ? Eigen::Vector2d::Zero() : f->second;
  const double phi = v == p.phi.end() ? 0.0 : v->second;
  if (!axisymmetric) return g / p.area;
  g(0) -= p.area * phi;
  return g / (p.area * p.centroid(0));
}

}  // namespace

StabilizedNodalQuadrature::StabilizedNodalQuadrature(const NodeCloud& cloud,
                                                     const MlsShapeFunctions& shapes,
                                                     int edge_order, bool axisymmetric) {
  if (edge_order < 1 || edge_order > 6)
    throw UserError("die gauss_order must lie in [1, 6], got " + std::to_string(edge_order));
  // Axisymmetric, the side integrand Phi r is quadratic for a linear Phi: two points at least,
  // or the smoothed gradient is not exact for linear fields.
  const GaussLegendreRule rule(axisymmetric ? std::max(2, edge_order) : edge_order);
  points_.reserve(size_t(cloud.size()));
  for (int node = 0; node < cloud.size(); ++node) {
    const std::string where = "smoothing cell of die node " + std::to_string(node);
    const PolygonSmoothing cell =
        smooth(smoothingCell(cloud, node), shapes, rule, axisymmetric, where);
    std::vector<PolygonSmoothing> subcells;
    for (const auto& q : smoothingSubcells(cloud, node))
      subcells.push_back(smooth(q, shapes, rule, axisymmetric, where + " (a sub-cell)"));
    std::vector<int> nodes;
    auto collect = [&nodes](const PolygonSmoothing& p) {
      for (const auto& [other, f] : p.flux) nodes.push_back(other);
      for (const auto& [other, v] : p.phi) nodes.push_back(other);
    };
    collect(cell);
    for (const auto& q : subcells) collect(q);
    std::sort(nodes.begin(), nodes.end());
    nodes.erase(std::unique(nodes.begin(), nodes.end()), nodes.end());

    NodalIntegrationPoint p;
    p.X = cell.centroid;
    p.area = cell.area;
    const Eigen::Index n = Eigen::Index(nodes.size());
    p.shape.nodes = nodes;
    p.shape.phi = Eigen::VectorXd::Zero(n);
    p.shape.dphi_dr.resize(n);
    p.shape.dphi_dz.resize(n);
    for (Eigen::Index m = 0; m < n; ++m) {
      const auto v = cell.phi.find(nodes[size_t(m)]);
      if (v != cell.phi.end()) p.shape.phi(m) = v->second;
      const Eigen::Vector2d g = gradient(cell, nodes[size_t(m)], axisymmetric);
      p.shape.dphi_dr(m) = g(0);
      p.shape.dphi_dz(m) = g(1);
    }
    for (const PolygonSmoothing& q : subcells) {
      SmoothingSubcell sub;
      sub.weight = ringVolume(q.area, q.centroid(0), axisymmetric);
      sub.difference.resize(2, n);
      for (Eigen::Index m = 0; m < n; ++m)
        sub.difference.col(m) = gradient(q, nodes[size_t(m)], axisymmetric) -
                                Eigen::Vector2d(p.shape.dphi_dr(m), p.shape.dphi_dz(m));
      p.subcells.push_back(std::move(sub));
    }
    points_.push_back(std::move(p));
  }
}

}  // namespace flexdie
