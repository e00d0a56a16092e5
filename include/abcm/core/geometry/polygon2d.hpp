// SPDX-License-Identifier: BSD-3-Clause
/// @file polygon2d.hpp
/// @brief Planar polygon tests: inside (even-odd rule) and distance to the boundary. Used by
/// widest_point() and by the simulation's garment triangulation.
#pragma once

#include <Eigen/Core>
#include <cstddef>
#include <limits>
#include <vector>

namespace abcm {

/// A planar point.
template <class Scalar>
using Point2 = Eigen::Matrix<Scalar, 2, 1>;

/// True when `p` lies inside the closed polygon `poly` (even-odd rule).
template <class Scalar>
bool point_in_polygon(const std::vector<Point2<Scalar>>& poly, const Point2<Scalar>& p) {
  bool inside = false;
  const std::size_t n = poly.size();
  for (std::size_t i = 0, j = n - 1; i < n; j = i++) {
    const Point2<Scalar>& a = poly[i];
    const Point2<Scalar>& b = poly[j];
    if ((a.y() > p.y()) != (b.y() > p.y()) &&
        p.x() < (b.x() - a.x()) * (p.y() - a.y()) / (b.y() - a.y()) + a.x())
      inside = !inside;
  }
  return inside;
}

/// Distance from `p` to the segment [a, b] (to `a` for a zero-length segment); any planar
/// Eigen expressions of one scalar type.
template <class DP, class DA, class DB>
typename DP::Scalar point_segment_distance(const Eigen::MatrixBase<DP>& p,
                                           const Eigen::MatrixBase<DA>& a,
                                           const Eigen::MatrixBase<DB>& b) {
  using Scalar = typename DP::Scalar;
  const Point2<Scalar> ab = b - a;
  const Scalar l2 = ab.squaredNorm();
  Scalar t = l2 > Scalar(0) ? (p - a).dot(ab) / l2 : Scalar(0);
  t = t < Scalar(0) ? Scalar(0) : (t > Scalar(1) ? Scalar(1) : t);
  return (a + t * ab - p).norm();
}

/// Distance from `p` to the boundary of the closed polygon `poly` (infinity when empty).
template <class Scalar>
Scalar distance_to_boundary(const std::vector<Point2<Scalar>>& poly, const Point2<Scalar>& p) {
  Scalar best = std::numeric_limits<Scalar>::infinity();
  for (std::size_t i = 0; i < poly.size(); ++i) {
    const Scalar d = point_segment_distance(p, poly[i], poly[(i + 1) % poly.size()]);
    if (d < best) best = d;
  }
  return best;
}

}  // namespace abcm
