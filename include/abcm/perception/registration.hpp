// SPDX-License-Identifier: BSD-3-Clause
/// @file registration.hpp
/// @brief Moving an ABCM onto edge points (Sec. VII): reverse ICP (the rigid transform
/// from the edge points to the model, whose inverse moves the model) and the Voronoi step
/// (each model point moves toward the centroid of the edge points in its Voronoi region).
#pragma once

#include <Eigen/Core>
#include <Eigen/SVD>
#include <cmath>
#include <limits>
#include <vector>

#include "../core/config.hpp"
#include "../core/models/garment.hpp"  // detail::kabsch_rotation

namespace abcm::perception {

/// @brief Options of reverse_icp().
template <class Scalar>
struct IcpSettings {
  int iterations = 3;  ///< correspondence / alignment rounds
  /// Correspondences farther than this (m) are ignored (outliers) in the first round; <= 0
  /// keeps all. It is also the truncation of the residuals (`rms_before`, `rms_after`).
  Scalar max_distance = Scalar(0.03);
  /// Outlier distance of the last round (m): the rounds shrink it geometrically from
  /// `max_distance` to this value, so a far model is first pulled in by all the edges
  /// around it and then fitted to the nearest ones only (<= 0: `max_distance` throughout).
  Scalar final_max_distance = Scalar(0);
  /// Stop when an iteration moves the model by less than this (m, largest point motion).
  Scalar tolerance = Scalar(1e-5);
  int min_correspondences = 6;  ///< fewer: the model is left unchanged
  /// Rotation damping \f$ \mu \ge 0 \f$: each alignment maximises
  /// \f$ \mathrm{tr}(R H) + \mu \sum_k |e_k - \bar e|^2 \mathrm{tr}(R) \f$, a prior toward no
  /// rotation, relative to the spread of the edge points. About an axis the correspondences
  /// do not determine (edge points along one line: the rim of a flat opening, a partly seen
  /// hem) plain Kabsch returns an arbitrary rotation that flips the model over; with
  /// damping it does not rotate there. Well-spread edges are barely affected (0 = Kabsch).
  Scalar rotation_damping = Scalar(0.05);
};

/// @brief Result of reverse_icp().
template <class Scalar>
struct IcpResult {
  /// Total rigid transform T (edges -> model): \f$ T(e) = R e + t \f$; the model was moved
  /// by \f$ T^{-1} \f$.
  Eigen::Matrix<Scalar, 3, 3> rotation = Eigen::Matrix<Scalar, 3, 3>::Identity();
  Vec3<Scalar> translation = Vec3<Scalar>::Zero();  ///< t of T
  /// Truncated RMS edge-to-model distance before (m): \f$ \sqrt{\frac{1}{M}\sum_k
  /// \min(d_k^2, \tau^2)} \f$ over the M finite edge points, \f$ \tau \f$ = `max_distance`
  /// (no truncation when that is <= 0). Comparable before and after, however many edges are
  /// inliers.
  Scalar rms_before = Scalar(0);
  Scalar rms_after = Scalar(0);  ///< the same after the alignment (m)
  int iterations = 0;            ///< alignment rounds performed
  Index correspondences = 0;     ///< inlier edge points of the last round
  bool moved = false;            ///< false when too few correspondences (model unchanged)
};

namespace detail {

/// Closest point to `e` on the closed polyline `P` (3 x N), searched on the two segments
/// around the nearest vertex; returns the squared distance and the nearest vertex index.
template <class DP, class Scalar>
Scalar closest_on_loop(const Eigen::MatrixBase<DP>& P, const Vec3<Scalar>& e, Vec3<Scalar>& out,
                       Index& nearest) {
  const Index n = P.cols();
  Scalar best = std::numeric_limits<Scalar>::infinity();
  nearest = 0;
  for (Index i = 0; i < n; ++i) {
    const Scalar d = (P.col(i) - e).squaredNorm();
    if (d < best) {
      best = d;
      nearest = i;
    }
  }
  out = P.col(nearest);
  if (n < 2) return best;
  for (int side = 0; side < 2; ++side) {
    const Index j = side == 0 ? (nearest + 1) % n : (nearest + n - 1) % n;
    const Vec3<Scalar> a = P.col(nearest), ab = P.col(j) - a;
    const Scalar len2 = ab.squaredNorm();
    if (!(len2 > abcm::detail::tiny_squared_norm<Scalar>())) continue;
    Scalar t = ab.dot(e - a) / len2;
    t = t < Scalar(0) ? Scalar(0) : (t > Scalar(1) ? Scalar(1) : t);
    const Vec3<Scalar> q = a + t * ab;
    const Scalar d = (q - e).squaredNorm();
    if (d < best) {
      best = d;
      out = q;
    }
  }
  return best;
}

/// Calls `f(e, c, d2)` for every finite point `e` of `edges` (3 x M) with its closest point
/// `c` on the closed polyline `P` and their squared distance `d2`.
template <class DP, class DE, class F>
void for_each_closest(const Eigen::MatrixBase<DP>& P, const Eigen::MatrixBase<DE>& edges, F&& f) {
  using Scalar = typename DP::Scalar;
  for (Index k = 0; k < edges.cols(); ++k) {
    const Vec3<Scalar> e = edges.col(k).template cast<Scalar>();
    if (!e.allFinite()) continue;
    Vec3<Scalar> c;
    Index nearest;
    const Scalar d2 = closest_on_loop(P, e, c, nearest);
    f(e, c, d2);
  }
}

/// Accumulates \f$ \sqrt{\frac{1}{M}\sum_k \min(d_k^2, \tau^2)} \f$ over M squared
/// distances \f$ d_k^2 \f$ (`max_d2` = \f$ \tau^2 \f$), in double.
template <class Scalar>
struct TruncatedRms {
  Scalar max_d2;     ///< \f$ \tau^2 \f$
  double sum = 0.0;  ///< sum of the truncated squared distances
  Index count = 0;   ///< M
  /// Adds one squared distance.
  void add(Scalar d2) {
    sum += double(std::min(d2, max_d2));
    ++count;
  }
  /// The truncated RMS (0 for M = 0).
  Scalar value() const { return Scalar(count > 0 ? std::sqrt(sum / double(count)) : 0.0); }
};

/// The truncated RMS distance (TruncatedRms) of the finite points of `edges` to the closed
/// polyline `P`.
template <class DP, class DE, class Scalar>
Scalar truncated_rms(const Eigen::MatrixBase<DP>& P, const Eigen::MatrixBase<DE>& edges,
                     Scalar max_d2) {
  TruncatedRms<Scalar> rms{max_d2};
  for_each_closest(P, edges,
                   [&](const Vec3<Scalar>&, const Vec3<Scalar>&, Scalar d2) { rms.add(d2); });
  return rms.value();
}

/// Index of the model point nearest to `e` (its Voronoi region) and the squared distance.
template <class DP, class Scalar>
Index nearest_point(const Eigen::MatrixBase<DP>& P, const Vec3<Scalar>& e, Scalar& d2) {
  Index nearest = -1;
  d2 = std::numeric_limits<Scalar>::infinity();
  for (Index i = 0; i < P.cols(); ++i) {
    const Scalar d = (P.col(i) - e).squaredNorm();
    if (d < d2) {
      d2 = d;
      nearest = i;
    }
  }
  return nearest;
}

}  // namespace detail

/// @brief Reverse ICP (Sec. VII, footnote 3): finds the rigid transform T taking the edge
/// points E to the model (point-to-polyline correspondences, Kabsch / SVD alignment) and
/// applies \f$ T^{-1} \f$ to the model, so the model moves onto the edges as a rigid body.
///
/// Allocation-free. Non-finite edge points are skipped; with fewer than
/// `min_correspondences` inliers the model is left unchanged (`moved = false`).
/// @param model 3 x N closed chain (modified in place), N >= 2.
/// @param edges 3 x M edge points.
template <class Scalar, class DE>
IcpResult<Scalar> reverse_icp(Eigen::Ref<Points3<Scalar>> model, const Eigen::MatrixBase<DE>& edges,
                              const IcpSettings<Scalar>& settings = {}) {
  IcpResult<Scalar> result;
  if (model.cols() < 2 || edges.cols() == 0 || !model.allFinite()) return result;
  const Scalar max_d2 = settings.max_distance > Scalar(0)
                            ? settings.max_distance * settings.max_distance
                            : std::numeric_limits<Scalar>::infinity();
  Eigen::Matrix3d R_total = Eigen::Matrix3d::Identity();
  Eigen::Vector3d t_total = Eigen::Vector3d::Zero();
  const int rounds = std::max(1, settings.iterations);
  const bool anneal =
      settings.max_distance > Scalar(0) && settings.final_max_distance > Scalar(0) && rounds > 1;
  // the residual before is gathered in the first round's pass over the edges
  detail::TruncatedRms<Scalar> before{max_d2};
  for (int it = 0; it < rounds; ++it) {
    Scalar round_d2 = max_d2;
    if (anneal) {
      const Scalar d =
          settings.max_distance * std::pow(settings.final_max_distance / settings.max_distance,
                                           Scalar(it) / Scalar(rounds - 1));
      round_d2 = d * d;
    }
    // Accumulate in double: sums of ~1 m coordinates over many points.
    Eigen::Vector3d se = Eigen::Vector3d::Zero(), sc = Eigen::Vector3d::Zero();
    Eigen::Matrix3d sec = Eigen::Matrix3d::Zero();
    double see = 0.0;
    Index m = 0;
    detail::for_each_closest(
        model, edges, [&](const Vec3<Scalar>& e, const Vec3<Scalar>& c, Scalar d2) {
          if (it == 0) before.add(d2);
          if (!(d2 <= round_d2)) return;
          const Eigen::Vector3d ed = e.template cast<double>(), cd = c.template cast<double>();
          se += ed;
          sc += cd;
          sec += ed * cd.transpose();
          see += ed.squaredNorm();
          ++m;
        });
    if (it == 0) result.rms_before = before.value();
    result.correspondences = m;
    if (m < std::max(3, settings.min_correspondences)) break;
    const Eigen::Vector3d me = se / double(m), mc = sc / double(m);
    const double spread = std::max(0.0, see - double(m) * me.squaredNorm());
    const Eigen::Matrix3d H =
        sec - double(m) * me * mc.transpose() +
        double(settings.rotation_damping) * spread * Eigen::Matrix3d::Identity();
    const Eigen::Matrix3d R = abcm::detail::kabsch_rotation(H);
    const Eigen::Vector3d t = mc - R * me;
    if (!R.allFinite() || !t.allFinite()) break;
    // model <- T^{-1}(model) = R^T (p - t)
    const Eigen::Matrix<Scalar, 3, 3> Rt = R.transpose().cast<Scalar>();
    const Vec3<Scalar> ts = t.cast<Scalar>();
    Scalar motion(0);
    for (Index i = 0; i < model.cols(); ++i) {
      const Vec3<Scalar> p = model.col(i);
      const Vec3<Scalar> q = Rt * (p - ts);
      motion = std::max(motion, (q - p).squaredNorm());
      model.col(i) = q;
    }
    R_total = R * R_total;
    t_total = R * t_total + t;
    result.moved = true;
    ++result.iterations;
    if (std::sqrt(motion) < settings.tolerance) break;
  }
  result.rms_after = result.moved ? detail::truncated_rms(model, edges, max_d2) : result.rms_before;
  result.rotation = R_total.cast<Scalar>();
  result.translation = t_total.cast<Scalar>();
  return result;
}

/// @brief Scratch buffers of voronoi_step() (reuse one per model to avoid allocation).
template <class Scalar>
struct VoronoiWorkspace {
  Points3<Scalar> sums;          ///< per model point: sum of its edge points
  std::vector<int> counts;       ///< per model point: number of its edge points
  std::vector<Scalar> nearest;   ///< per model point: its nearest edge point's distance (shell)
  std::vector<Index> owner;      ///< per edge point: its model point (-1: none; shell)
  std::vector<Scalar> distance;  ///< per edge point: its distance to that model point (shell)
};

/// @brief The Voronoi step (Sec. VII): every model point whose Voronoi region (the space
/// closer to it than to any other model point) holds edge points moves by
/// `gain` times the vector to their centroid; points with an empty region stay.
/// @param model 3 x N points (modified in place).
/// @param edges 3 x M edge points (non-finite ones are skipped).
/// @param gain in [0, 1]: 1 moves onto the centroid.
/// @param max_distance edge points farther than this from their model point are ignored
///        (<= 0: none ignored).
/// @param shell not in the paper (<= 0: off, the paper's centroid of the whole region): only
///        the edge points of a region within `shell` (m) of the distance of its nearest one
///        count. At the fold of a flat opening the region holds the outline of the cloth
///        running on from the rim into the garment, up to `max_distance` away on one side
///        only; its centroid pulls the fold into the garment every frame. The nearest shell
///        of edge points is what the rim itself shows there.
/// @return the number of model points moved.
template <class Scalar, class DE>
Index voronoi_step(Eigen::Ref<Points3<Scalar>> model, const Eigen::MatrixBase<DE>& edges,
                   Scalar gain, VoronoiWorkspace<Scalar>& ws, Scalar max_distance = Scalar(0),
                   Scalar shell = Scalar(0)) {
  const Index n = model.cols(), m = edges.cols();
  if (n == 0 || m == 0) return 0;
  if (ws.sums.cols() < n) ws.sums.resize(3, n);
  if (Index(ws.counts.size()) < n) ws.counts.resize(std::size_t(n));
  ws.sums.leftCols(n).setZero();
  std::fill(ws.counts.begin(), ws.counts.begin() + n, 0);
  const Scalar max_d2 = max_distance > Scalar(0) ? max_distance * max_distance
                                                 : std::numeric_limits<Scalar>::infinity();
  const bool use_shell = shell > Scalar(0);
  if (use_shell) {
    if (Index(ws.nearest.size()) < n) ws.nearest.resize(std::size_t(n));
    if (Index(ws.owner.size()) < m) ws.owner.resize(std::size_t(m));
    if (Index(ws.distance.size()) < m) ws.distance.resize(std::size_t(m));
    std::fill(ws.nearest.begin(), ws.nearest.begin() + n, std::numeric_limits<Scalar>::infinity());
  }
  for (Index k = 0; k < m; ++k) {
    const Vec3<Scalar> e = edges.col(k).template cast<Scalar>();
    if (use_shell) ws.owner[std::size_t(k)] = -1;
    if (!e.allFinite()) continue;
    Scalar d2;
    const Index i = detail::nearest_point(model, e, d2);
    if (i < 0 || !(d2 <= max_d2)) continue;
    if (use_shell) {  // first pass: owners and each region's nearest distance
      const Scalar d = std::sqrt(d2);
      ws.owner[std::size_t(k)] = i;
      ws.distance[std::size_t(k)] = d;
      ws.nearest[std::size_t(i)] = std::min(ws.nearest[std::size_t(i)], d);
      continue;
    }
    ws.sums.col(i) += e;
    ++ws.counts[std::size_t(i)];
  }
  if (use_shell)
    for (Index k = 0; k < m; ++k) {
      const Index i = ws.owner[std::size_t(k)];
      if (i < 0 || ws.distance[std::size_t(k)] > ws.nearest[std::size_t(i)] + shell) continue;
      ws.sums.col(i) += edges.col(k).template cast<Scalar>();
      ++ws.counts[std::size_t(i)];
    }
  Index moved = 0;
  for (Index i = 0; i < n; ++i) {
    const int c = ws.counts[std::size_t(i)];
    if (c == 0) continue;
    const Vec3<Scalar> centroid = ws.sums.col(i) / Scalar(c);
    model.col(i) += gain * (centroid - model.col(i));
    ++moved;
  }
  return moved;
}

/// Same as voronoi_step() above with its own (allocating) workspace.
template <class Scalar, class DE>
Index voronoi_step(Eigen::Ref<Points3<Scalar>> model, const Eigen::MatrixBase<DE>& edges,
                   Scalar gain, Scalar max_distance = Scalar(0), Scalar shell = Scalar(0)) {
  VoronoiWorkspace<Scalar> ws;
  return voronoi_step<Scalar>(model, edges, gain, ws, max_distance, shell);
}

}  // namespace abcm::perception
