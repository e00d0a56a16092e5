// SPDX-License-Identifier: BSD-3-Clause
/// @file widest_point.hpp
/// @brief The point of an opening farthest from its rim (where a limb or a rod passes with the
/// most room), in the opening's best-fit plane.
#pragma once

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "polygon.hpp"
#include "polygon2d.hpp"

namespace abcm {

/// @brief Result of widest_point().
template <class Scalar>
struct WidestPoint {
  /// The point (in the opening's best-fit plane); the mean point when `clearance` is 0.
  Vec3<Scalar> point = Vec3<Scalar>::Zero();
  /// Its distance to the nearest rim edge, measured in that plane (0: no point inside found,
  /// e.g. a flat, closed opening).
  Scalar clearance = Scalar(0);
};

/// @brief The widest point of the closed polygon P (3 x N, N >= 3): the point of its
/// best-fit plane (best_fit_plane()) inside the polygon projected onto that plane (even-odd
/// rule) that is farthest from its edges (the centre of the largest inscribed circle, the
/// "pole of inaccessibility"). The mean point m_p of Eq. (21) is where the rim's points are;
/// for an opening lifted from a flat layer, half its points lie along the table and m_p lies
/// a quarter of the way up, where a rod passing through grazes the bottom layer.
///
/// A `grid` x `grid` search over the projected bounding box, then `refinements` halvings of
/// the step around the best point: O((grid^2 + 9 refinements) N). A polygon with nothing
/// inside (collinear, coincident or zero-area points, or fewer than 3) gives its mean point
/// with clearance 0 (also when the best clearance is below 1e-6 of the projected bounding box's
/// diagonal: a polygon folded flat), never NaN.
template <class Derived>
WidestPoint<ScalarOf<Derived>> widest_point(const Eigen::MatrixBase<Derived>& P, int grid = 24,
                                            int refinements = 10) {
  using S = ScalarOf<Derived>;
  WidestPoint<S> out;
  const Index n = P.cols();
  if (P.rows() != 3 || n < 1 || !P.allFinite()) return out;
  out.point = mean_point(P);
  if (n < 3) return out;
  const Plane<S> plane = best_fit_plane(P);
  const Vec3<S> u = plane.normal.unitOrthogonal(), v = plane.normal.cross(u);
  std::vector<Point2<S>> poly(static_cast<std::size_t>(n));
  Eigen::Matrix<S, 2, Eigen::Dynamic> q(2, n);
  for (Index i = 0; i < n; ++i) {
    const Vec3<S> d = P.col(i) - plane.point;
    q.col(i) << d.dot(u), d.dot(v);
    poly[static_cast<std::size_t>(i)] = q.col(i);
  }
  // signed clearance of a planar point: distance to the boundary, negative outside
  const auto clearance = [&](S x, S y) {
    const Point2<S> p(x, y);
    const S d = distance_to_boundary(poly, p);
    return point_in_polygon(poly, p) ? d : -d;
  };
  const Eigen::Matrix<S, 2, 1> lo = q.rowwise().minCoeff(), hi = q.rowwise().maxCoeff();
  const int g = std::max(2, grid);
  const Eigen::Matrix<S, 2, 1> step = (hi - lo) / S(g);
  if (!(step.maxCoeff() > S(0))) return out;
  S bx = 0, by = 0, bc = -std::numeric_limits<S>::infinity();
  for (int a = 0; a < g; ++a)
    for (int b = 0; b < g; ++b) {
      const S x = lo(0) + (S(a) + S(0.5)) * step(0), y = lo(1) + (S(b) + S(0.5)) * step(1);
      const S c = clearance(x, y);
      if (c > bc) bc = c, bx = x, by = y;
    }
  // a clearance at rounding level (a polygon folded flat onto one line) is no inside
  if (!(bc > S(1e-6) * (hi - lo).norm())) return out;
  S sx = step(0), sy = step(1);
  for (int r = 0; r < refinements; ++r) {
    sx /= S(2);
    sy /= S(2);
    const S cx = bx, cy = by;
    for (int a = -1; a <= 1; ++a)
      for (int b = -1; b <= 1; ++b) {
        const S x = cx + S(a) * sx, y = cy + S(b) * sy;
        const S c = clearance(x, y);
        if (c > bc) bc = c, bx = x, by = y;
      }
  }
  out.point = plane.point + bx * u + by * v;
  out.clearance = bc;
  return out;
}

}  // namespace abcm
