// SPDX-License-Identifier: BSD-3-Clause
/// @file polygon.hpp
/// @brief Measures of closed polygons given as 3 x N Eigen expressions.
///
/// Every function takes any Eigen expression with 3 rows whose columns are the
/// vertices of a closed polygon (the last vertex connects back to the first)
/// and works for any floating-point scalar type.
#pragma once

#include <Eigen/Core>
#include <Eigen/Eigenvalues>
#include <cmath>
#include <stdexcept>

#include "../config.hpp"

namespace abcm {

/// Scalar type of an Eigen expression.
template <class Derived>
using ScalarOf = typename Derived::Scalar;

/// @brief Mean of the vertices, \f$ m_p = \frac{1}{N}\sum_i p_i \f$ (used in Eq. 15 and 21).
/// @param P 3 x N vertices, N >= 1.
template <class Derived>
Vec3<ScalarOf<Derived>> mean_point(const Eigen::MatrixBase<Derived>& P) {
  static_assert(Derived::RowsAtCompileTime == 3 || Derived::RowsAtCompileTime == Eigen::Dynamic,
                "abcm: a polygon is a 3 x N matrix");
  ABCM_ASSERT(P.rows() == 3 && P.cols() >= 1, "mean_point needs a 3 x N matrix, N >= 1");
  return P.rowwise().mean();
}

/// @brief Arc length \f$ L = \sum_{i=1}^{N} |p_{i+1} - p_i| \f$ of a closed polygon
/// (\f$ p_{N+1} = p_1 \f$), as in Eq. (20) and (26).
template <class Derived>
ScalarOf<Derived> arc_length(const Eigen::MatrixBase<Derived>& P) {
  ABCM_ASSERT(P.rows() == 3, "arc_length needs a 3 x N matrix");
  using S = ScalarOf<Derived>;
  const Index n = P.cols();
  S length(0);
  for (Index i = 0; i < n; ++i)
    length += (P.col((i + 1) % n) - P.col(i)).norm();
  return length;
}

namespace detail {
/// @brief Calls `f(r_prev, r_i)` for every vertex i of the closed polygon P, with
/// \f$ r_i = p_i - m \f$ and `r_prev` the previous vertex's (cyclically): the loop of
/// polygon_normal(), shared with the constraints that need more per-vertex sums.
template <class Derived, class F>
void for_each_centred_edge(const Eigen::MatrixBase<Derived>& P, const Vec3<ScalarOf<Derived>>& m,
                           F&& f) {
  using S = ScalarOf<Derived>;
  const Index n = P.cols();
  if (n < 1) return;
  Vec3<S> prev = P.col(n - 1) - m;
  for (Index i = 0; i < n; ++i) {
    const Vec3<S> cur = P.col(i) - m;
    f(prev, cur);
    prev = cur;
  }
}
}  // namespace detail

/// @brief Shoelace normal \f$ n_p = \sum_{i=1}^{N} p_i \times p_{i+1} \f$ (Eq. 14).
///
/// Perpendicular to a planar polygon, with length twice its area, oriented by
/// the right-hand rule; the best-fit normal of a non-planar chain. The sum is
/// taken about the mean point, which gives the same vector with less rounding
/// error far from the origin.
template <class Derived>
Vec3<ScalarOf<Derived>> polygon_normal(const Eigen::MatrixBase<Derived>& P) {
  ABCM_ASSERT(P.rows() == 3, "polygon_normal needs a 3 x N matrix");
  using S = ScalarOf<Derived>;
  Vec3<S> normal = Vec3<S>::Zero();
  if (P.cols() < 3) return normal;
  detail::for_each_centred_edge(P, mean_point(P), [&](const Vec3<S>& prev, const Vec3<S>& cur) {
    normal += prev.cross(cur);
  });
  return normal;
}

/// @brief Enclosed (vector) area \f$ |n_p| / 2 \f$ of a closed polygon.
template <class Derived>
ScalarOf<Derived> polygon_area(const Eigen::MatrixBase<Derived>& P) {
  return ScalarOf<Derived>(0.5) * polygon_normal(P).norm();
}

/// @brief Relative opening size \f$ S = \frac{2\pi|n_p|}{L^2} = \frac{4\pi A}{L^2} \in [0, 1] \f$
/// (Eq. 26): the area over the area of a circle of the same arc length.
///
/// 1 for a circle, 0 for a collapsed opening. Returns 0 when the arc length is 0.
template <class Derived>
ScalarOf<Derived> relative_opening_size(const Eigen::MatrixBase<Derived>& P) {
  using S = ScalarOf<Derived>;
  const S length = arc_length(P);
  if (!(length * length > detail::tiny_squared_norm<S>())) return S(0);
  const S two_pi = S(2) * S(EIGEN_PI);
  const S s = two_pi * polygon_normal(P).norm() / (length * length);
  return s > S(1) ? S(1) : s;  // only rounding can push it above 1
}

/// @brief Internal angle at every vertex, \f$ \angle(p_{i-1} - p_i, p_{i+1} - p_i) \in [0, \pi] \f$
/// (the quantity of Eq. 5 before subtracting \f$ \phi \f$).
///
/// Computed as `atan2(|a x b|, a . b)`, accurate near 0 and pi. A vertex that
/// coincides with a neighbour has no angle; it gets pi (a straight vertex).
template <class Derived>
VecX<ScalarOf<Derived>> internal_angles(const Eigen::MatrixBase<Derived>& P) {
  ABCM_ASSERT(P.rows() == 3, "internal_angles needs a 3 x N matrix");
  using S = ScalarOf<Derived>;
  const Index n = P.cols();
  VecX<S> angles(n);
  for (Index i = 0; i < n; ++i) {
    const Vec3<S> a = P.col((i + n - 1) % n) - P.col(i);
    const Vec3<S> b = P.col((i + 1) % n) - P.col(i);
    if (!(a.squaredNorm() > detail::tiny_squared_norm<S>()) ||
        !(b.squaredNorm() > detail::tiny_squared_norm<S>())) {
      angles[i] = S(EIGEN_PI);
      continue;
    }
    using std::atan2;
    angles[i] = atan2(a.cross(b).norm(), a.dot(b));
  }
  return angles;
}

/// A plane \f$ \{x : n^T (x - p) = 0\} \f$ with unit normal.
template <class Scalar>
struct Plane {
  Vec3<Scalar> point;   ///< A point on the plane (the mean of the fitted points).
  Vec3<Scalar> normal;  ///< Unit normal.
  Scalar rms_distance;  ///< Root mean square distance of the fitted points to the plane.

  /// Signed distance of `x` to the plane.
  Scalar signed_distance(const Vec3<Scalar>& x) const { return normal.dot(x - point); }
};

/// @brief Least-squares plane through the vertices (the smallest principal axis of their
/// covariance), its normal oriented like the shoelace normal (Eq. 14) when that is defined.
///
/// Collinear or coincident points have no unique plane: the returned normal is then
/// still a unit vector perpendicular to the points' main direction (chosen
/// deterministically), never NaN.
template <class Derived>
Plane<ScalarOf<Derived>> best_fit_plane(const Eigen::MatrixBase<Derived>& P) {
  using S = ScalarOf<Derived>;
  ABCM_ASSERT(P.rows() == 3 && P.cols() >= 1, "best_fit_plane needs a 3 x N matrix, N >= 1");
  Plane<S> plane;
  plane.point = mean_point(P);
  const auto centered = (P.colwise() - plane.point).eval();
  const Eigen::Matrix<S, 3, 3> cov = centered * centered.transpose() / S(P.cols());
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix<S, 3, 3>> eig(cov);
  plane.normal = eig.eigenvectors().col(0);  // eigenvalues ascending
  if (!plane.normal.allFinite() || !(plane.normal.squaredNorm() > S(0.5))) {
    plane.normal = Vec3<S>::UnitZ();
  }
  const Vec3<S> np = polygon_normal(P);
  if (np.dot(plane.normal) < S(0)) plane.normal = -plane.normal;
  using std::sqrt;
  const S mean_sq = (plane.normal.transpose() * centered).squaredNorm() / S(P.cols());
  plane.rms_distance = sqrt(mean_sq);
  return plane;
}

/// @brief Resamples a closed polyline to `count` points evenly spaced by arc length,
/// the first output point at the first input vertex, order preserved.
/// @param P 3 x N vertices of the closed polyline (N >= 1).
/// @param count number of output points (>= 1).
/// @throws std::invalid_argument if P is not 3 x N with N >= 1, has a non-finite
/// vertex, `count` < 1, or the polyline has zero length (all vertices coincide)
/// while `count` > 1.
template <class Derived>
Points3<ScalarOf<Derived>> resample_closed(const Eigen::MatrixBase<Derived>& P, Index count) {
  using S = ScalarOf<Derived>;
  const Index n = P.cols();
  if (P.rows() != 3) throw std::invalid_argument("abcm::resample_closed: need a 3 x N polyline");
  if (count < 1 || n < 1)
    throw std::invalid_argument("abcm::resample_closed: empty input or count < 1");
  if (!P.allFinite()) throw std::invalid_argument("abcm::resample_closed: non-finite vertex");
  Points3<S> out(3, count);
  const S total = arc_length(P);
  if (count == 1) {
    out.col(0) = P.col(0);
    return out;
  }
  if (!(total > S(0)))
    throw std::invalid_argument("abcm::resample_closed: polyline has zero length");
  const S step = total / S(count);
  Index seg = 0;
  S seg_start = S(0);  // arc length at the start of segment `seg`
  S seg_len = (P.col(1 % n) - P.col(0)).norm();
  for (Index k = 0; k < count; ++k) {
    const S target = step * S(k);
    while (seg < n - 1 && seg_start + seg_len < target) {
      seg_start += seg_len;
      ++seg;
      seg_len = (P.col((seg + 1) % n) - P.col(seg)).norm();
    }
    const S t = seg_len > S(0) ? (target - seg_start) / seg_len : S(0);
    const S tc = t < S(0) ? S(0) : (t > S(1) ? S(1) : t);
    out.col(k) = P.col(seg) + tc * (P.col((seg + 1) % n) - P.col(seg));
  }
  return out;
}

}  // namespace abcm
