// SPDX-License-Identifier: BSD-3-Clause
/// @file delaunay.hpp
/// @brief Internal: conforming Delaunay triangulation of a simple polygon with interior
/// points (Bowyer-Watson; missing boundary edges are split until all are present).
#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <array>
#include <cmath>
#include <stdexcept>
#include <vector>

#include "../../core/geometry/polygon2d.hpp"

namespace abcm::sim::detail {

/// A 2D point in double precision (the triangulation always runs in double).
using P2 = Eigen::Vector2d;

// The planar polygon tests of the core (core/geometry/polygon2d.hpp).
using abcm::distance_to_boundary;
using abcm::point_in_polygon;
using abcm::point_segment_distance;

/// @brief Bowyer-Watson Delaunay triangulation of `pts`; returns counter-clockwise triangles.
inline std::vector<std::array<int, 3>> delaunay(const std::vector<P2>& pts) {
  struct Tri {
    std::array<int, 3> v;
    P2 c;
    double r2;
  };
  const int n = static_cast<int>(pts.size());
  std::vector<P2> p = pts;
  P2 lo = p[0], hi = p[0];
  for (const auto& q : p) {
    lo = lo.cwiseMin(q);
    hi = hi.cwiseMax(q);
  }
  const P2 mid = 0.5 * (lo + hi);
  const double span = std::max(hi.x() - lo.x(), hi.y() - lo.y()) + 1.0;
  p.push_back(mid + P2(-20.0 * span, -10.0 * span));
  p.push_back(mid + P2(20.0 * span, -10.0 * span));
  p.push_back(mid + P2(0.0, 20.0 * span));
  auto make = [&](int a, int b, int c) {
    const P2 &A = p[a], &B = p[b], &C = p[c];
    const double d =
        2.0 * (A.x() * (B.y() - C.y()) + B.x() * (C.y() - A.y()) + C.x() * (A.y() - B.y()));
    Tri t;
    t.v = {a, b, c};
    if (d > 0.0) {
      const double a2 = A.squaredNorm(), b2 = B.squaredNorm(), c2 = C.squaredNorm();
      t.c = P2((a2 * (B.y() - C.y()) + b2 * (C.y() - A.y()) + c2 * (A.y() - B.y())) / d,
               (a2 * (C.x() - B.x()) + b2 * (A.x() - C.x()) + c2 * (B.x() - A.x())) / d);
      t.r2 = (A - t.c).squaredNorm();
    } else {  // degenerate (collinear) triangle: never created by a valid cavity
      t.c = A;
      t.r2 = 0.0;
    }
    return t;
  };
  std::vector<Tri> tris{make(n, n + 1, n + 2)};
  std::vector<std::array<int, 2>> edges;
  std::vector<Tri> keep;
  for (int i = 0; i < n; ++i) {
    const P2& q = p[i];
    edges.clear();
    keep.clear();
    for (const Tri& t : tris) {
      if ((q - t.c).squaredNorm() < t.r2 * (1.0 - 1e-12)) {
        for (int e = 0; e < 3; ++e)
          edges.push_back({t.v[e], t.v[(e + 1) % 3]});
      } else {
        keep.push_back(t);
      }
    }
    // cavity boundary: edges that appear once (an interior edge appears in both directions)
    for (std::size_t a = 0; a < edges.size(); ++a) {
      bool shared = false;
      for (std::size_t b = 0; b < edges.size(); ++b)
        if (a != b && edges[a][0] == edges[b][1] && edges[a][1] == edges[b][0]) {
          shared = true;
          break;
        }
      if (!shared) keep.push_back(make(edges[a][0], edges[a][1], i));
    }
    tris.swap(keep);
  }
  std::vector<std::array<int, 3>> out;
  for (const Tri& t : tris)
    if (t.v[0] < n && t.v[1] < n && t.v[2] < n) out.push_back(t.v);
  return out;
}

/// @brief Result of triangulate_polygon().
struct PolygonTriangulation {
  std::vector<P2> points;      ///< boundary points first (counter-clockwise), then interior ones
  int boundary_count = 0;      ///< number of boundary points
  std::vector<int> corner_of;  ///< per boundary point: outline vertex index, or -1
  std::vector<std::array<int, 3>> triangles;  ///< counter-clockwise index triples
};

/// @brief Triangulates a simple counter-clockwise polygon at target edge length `h`.
///
/// The outline is resampled at spacing <= h (its vertices kept), a hexagonal lattice of
/// spacing h fills the interior (points closer than 0.55 h to the boundary dropped), the
/// Delaunay triangulation is computed and triangles outside the polygon removed. A boundary
/// edge missing from the triangulation is split at its midpoint and the triangulation
/// repeated, so the result always contains every boundary edge (a conforming triangulation).
/// `min_segments[i]` (optional) is the least number of segments outline edge i is split into.
inline PolygonTriangulation triangulate_polygon(const std::vector<P2>& outline, double h,
                                                const std::vector<int>& min_segments = {}) {
  if (!(h > 0.0)) throw std::invalid_argument("abcm::sim: mesh resolution must be > 0");
  PolygonTriangulation r;
  std::vector<P2> boundary;
  std::vector<int> corner;
  const std::size_t m = outline.size();
  for (std::size_t i = 0; i < m; ++i) {
    const P2 a = outline[i], b = outline[(i + 1) % m];
    const int least = i < min_segments.size() ? std::max(1, min_segments[i]) : 1;
    const int k = std::max(least, static_cast<int>(std::ceil((b - a).norm() / h - 1e-9)));
    for (int s = 0; s < k; ++s) {
      boundary.push_back(a + (b - a) * (double(s) / k));
      corner.push_back(s == 0 ? static_cast<int>(i) : -1);
    }
  }
  P2 lo = outline[0], hi = outline[0];
  for (const auto& q : outline) {
    lo = lo.cwiseMin(q);
    hi = hi.cwiseMax(q);
  }
  std::vector<P2> interior;
  const double dy = h * std::sqrt(3.0) / 2.0;
  int row = 0;
  for (double y = lo.y() + 0.5 * dy; y < hi.y(); y += dy, ++row) {
    const double x0 = lo.x() + ((row % 2) ? 0.5 * h : 0.0) + 0.25 * h;
    for (double x = x0; x < hi.x(); x += h) {
      // a tiny deterministic perturbation avoids exactly cocircular lattice points
      const P2 q(x + 1e-7 * h * ((row * 7 + static_cast<int>(x / h) * 13) % 5),
                 y + 1e-7 * h * ((row * 3 + static_cast<int>(x / h) * 5) % 7));
      if (point_in_polygon(outline, q) && distance_to_boundary(outline, q) > 0.55 * h)
        interior.push_back(q);
    }
  }
  for (int attempt = 0; attempt < 64; ++attempt) {
    std::vector<P2> pts = boundary;
    pts.insert(pts.end(), interior.begin(), interior.end());
    const int nb = static_cast<int>(boundary.size());
    auto tris = delaunay(pts);
    std::vector<std::array<int, 3>> inside;
    for (const auto& t : tris) {
      const P2 c = (pts[t[0]] + pts[t[1]] + pts[t[2]]) / 3.0;
      if (point_in_polygon(outline, c)) inside.push_back(t);
    }
    // which boundary edges are present
    std::vector<char> present(static_cast<std::size_t>(nb), 0);
    for (const auto& t : inside)
      for (int e = 0; e < 3; ++e) {
        const int a = t[e], b = t[(e + 1) % 3];
        if (a < nb && b < nb && (a + 1) % nb == b) present[static_cast<std::size_t>(a)] = 1;
      }
    std::vector<P2> nbnd;
    std::vector<int> ncorner;
    bool all = true;
    for (int i = 0; i < nb; ++i) {
      nbnd.push_back(boundary[static_cast<std::size_t>(i)]);
      ncorner.push_back(corner[static_cast<std::size_t>(i)]);
      if (!present[static_cast<std::size_t>(i)]) {
        all = false;
        nbnd.push_back(0.5 * (boundary[static_cast<std::size_t>(i)] +
                              boundary[static_cast<std::size_t>((i + 1) % nb)]));
        ncorner.push_back(-1);
      }
    }
    if (all) {
      r.points = pts;
      r.boundary_count = nb;
      r.corner_of = corner;
      r.triangles = inside;
      return r;
    }
    boundary.swap(nbnd);
    corner.swap(ncorner);
    // drop interior points now too close to the refined boundary
    std::vector<P2> kept;
    for (const auto& q : interior) {
      double d = 1e300;
      for (std::size_t i = 0; i < boundary.size(); ++i)
        d = std::min(d, (boundary[i] - q).norm());
      if (d > 0.45 * h) kept.push_back(q);
    }
    interior.swap(kept);
  }
  throw std::runtime_error("abcm::sim: could not triangulate the garment outline");
}

}  // namespace abcm::sim::detail
