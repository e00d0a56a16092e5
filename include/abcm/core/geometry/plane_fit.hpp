// SPDX-License-Identifier: BSD-3-Clause
/// @file plane_fit.hpp
/// @brief Robust plane fit (RANSAC, then least-squares refinement on the inliers) of a 3 x N
/// point set with missing points, e.g. the packed xyz of an organized cloud: the table plane
/// for initialisation (Sec. VI) and for tracking (the near-table edge parameters, Sec. VII).
/// Also the table frame a plane defines.
#pragma once

#include <Eigen/Core>
#include <cmath>
#include <cstdint>
#include <vector>

#include "polygon.hpp"

namespace abcm {

/// @brief Settings of robust_plane_fit(). Lengths in the units of the points (metres).
template <class Scalar>
struct RobustPlaneSettings {
  /// A point within this distance of a candidate plane is its inlier.
  Scalar inlier_distance = Scalar(0.01);
  int iterations = 300;            ///< RANSAC hypotheses (three points each)
  std::size_t max_points = 20000;  ///< a regular subsample of at most this many finite points
  int refinements = 3;             ///< least-squares refits on the inliers of the previous fit
  /// Inlier distance of the refits after the first (0: `inlier_distance`): tighter than the
  /// RANSAC tolerance, so that what lies on the plane (cloth on a table, a few mm high) does
  /// not lift the fitted plane; about 2.5 sigma of the sensor noise.
  Scalar refine_distance = Scalar(0.004);
  std::uint64_t seed = 1;  ///< the hypotheses' random sequence (deterministic)
  /// The normal is oriented towards this point (the camera centre for camera-frame clouds).
  Vec3<Scalar> viewpoint = Vec3<Scalar>::Zero();
};

/// @brief Result of robust_plane_fit().
template <class Scalar>
struct RobustPlane {
  /// The plane: `point` the mean of its inliers, unit `normal` towards the viewpoint,
  /// `rms_distance` of the inliers.
  Plane<Scalar> plane{Vec3<Scalar>::Zero(), Vec3<Scalar>::UnitZ(), Scalar(0)};
  std::size_t inliers = 0;  ///< inliers among the points considered
  std::size_t points = 0;   ///< finite points considered (after subsampling)
  bool found = false;       ///< false: fewer than 3 finite points, or all collinear
};

/// @brief The dominant plane of a point set: RANSAC over three-point hypotheses on a regular
/// subsample of the finite points, the hypothesis with the most inliers refined by
/// least-squares fits (best_fit_plane()) to its inliers.
///
/// Deterministic for given settings. Non-finite columns (missing depth) are skipped. A cloud
/// with no plane holding a clear majority still returns its largest plane: check `inliers`.
/// @param P 3 x N points.
template <class Derived>
RobustPlane<ScalarOf<Derived>> robust_plane_fit(
    const Eigen::MatrixBase<Derived>& P,
    const RobustPlaneSettings<ScalarOf<Derived>>& settings = {}) {
  using S = ScalarOf<Derived>;
  RobustPlane<S> out;
  // regular subsample of the finite points
  std::size_t finite = 0;
  for (Index i = 0; i < P.cols(); ++i)
    finite += P.col(i).allFinite() ? 1 : 0;
  const std::size_t cap = settings.max_points > 3 ? settings.max_points : 3;
  const std::size_t stride = finite > cap ? (finite + cap - 1) / cap : 1;
  Points3<S> Q(3, Index(finite / stride + 1));
  Index n = 0;
  std::size_t seen = 0;
  for (Index i = 0; i < P.cols(); ++i) {
    if (!P.col(i).allFinite()) continue;
    if (seen++ % stride == 0) Q.col(n++) = P.col(i);
  }
  Q.conservativeResize(3, n);
  out.points = std::size_t(n);
  if (n < 3) return out;

  const S tol = settings.inlier_distance;
  auto count = [&](const Vec3<S>& normal, const Vec3<S>& point) {
    std::size_t c = 0;
    for (Index i = 0; i < n; ++i)
      c += std::abs(normal.dot(Q.col(i) - point)) <= tol ? 1 : 0;
    return c;
  };
  // splitmix64: a portable, deterministic sequence (std distributions are not)
  std::uint64_t state = settings.seed;
  auto next = [&state, n]() {
    std::uint64_t z = (state += 0x9E3779B97F4A7C15ULL);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
    return Index((z ^ (z >> 31)) % std::uint64_t(n));
  };
  Vec3<S> best_n = Vec3<S>::UnitZ(), best_p = Vec3<S>::Zero();
  std::size_t best = 0;
  for (int it = 0; it < settings.iterations; ++it) {
    const Vec3<S> a = Q.col(next()), b = Q.col(next()), c = Q.col(next());
    Vec3<S> nn = (b - a).cross(c - a);
    const S len = nn.norm();
    if (!(len > S(1e-12))) continue;
    nn /= len;
    const std::size_t k = count(nn, a);
    if (k > best) {
      best = k;
      best_n = nn;
      best_p = a;
    }
  }
  if (best < 3) return out;
  // least-squares refinement on the inliers
  Points3<S> inl(3, n);
  for (int r = 0; r <= settings.refinements; ++r) {
    Index m = 0;
    const S d = r > 0 && settings.refine_distance > S(0) && settings.refine_distance < tol
                    ? settings.refine_distance
                    : tol;
    for (Index i = 0; i < n; ++i)
      if (std::abs(best_n.dot(Q.col(i) - best_p)) <= d) inl.col(m++) = Q.col(i);
    if (m < 3) break;
    out.inliers = std::size_t(m);
    out.plane = best_fit_plane(inl.leftCols(m));
    if (r == settings.refinements) break;
    best_n = out.plane.normal;
    best_p = out.plane.point;
  }
  if (out.inliers < 3) return out;
  if (out.plane.normal.dot(settings.viewpoint - out.plane.point) < S(0))
    out.plane.normal = -out.plane.normal;
  out.found = true;
  return out;
}

/// @brief The rigid transform to the table frame of a plane: z along the plane's normal, the
/// origin at `plane.point`, x = `normal.unitOrthogonal()`; \f$ x_{table} = R x + t \f$.
template <class Scalar>
void table_frame_from_plane(const Plane<Scalar>& plane, Eigen::Matrix<Scalar, 3, 3>& R,
                            Vec3<Scalar>& t) {
  const Vec3<Scalar> z = plane.normal.normalized(), x = z.unitOrthogonal(), y = z.cross(x);
  R.row(0) = x.transpose();
  R.row(1) = y.transpose();
  R.row(2) = z.transpose();
  t = -R * plane.point;
}

}  // namespace abcm
