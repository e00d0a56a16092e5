// SPDX-License-Identifier: BSD-3-Clause
/// @file dressing_truth.hpp
/// @brief The ground-truth test of a dressing motion: did the rod tip's path pass through
/// the true entry loop and then through the true target loop (linking numbers of the closed
/// tip path with each loop, and where the path crosses each loop's spanning cone), and was
/// the garment not dragged along.
#pragma once

#include <Eigen/Core>
#include <cmath>
#include <limits>
#include <string>

#include "../core/geometry/polygon.hpp"
#include "../core/geometry/writhe.hpp"

namespace abcm::sim {

/// @brief The open tip path closed far away from every loop: each end is extended by
/// `far` metres along its first / last direction (out of the garment), and the two far
/// points are joined by a detour `far` metres above them. For a path whose ends lie
/// outside the garment this closure passes through no opening, so the linking number of
/// the closed path with a loop counts the passages of the open path through it.
template <class Scalar>
Points3<Scalar> close_tip_path(const Points3<Scalar>& path, Scalar far = Scalar(3)) {
  const Index n = path.cols();
  if (n < 2) return path;
  auto direction = [&](Index from, Index step) {
    for (Index k = from + step; k >= 0 && k < n; k += step) {
      const Vec3<Scalar> d = path.col(from) - path.col(k);
      if (d.norm() > Scalar(1e-6)) return Vec3<Scalar>(d.normalized());
    }
    return Vec3<Scalar>(Vec3<Scalar>::UnitX());
  };
  const Vec3<Scalar> before = path.col(0) + far * direction(0, 1);
  const Vec3<Scalar> after = path.col(n - 1) + far * direction(n - 1, -1);
  const Vec3<Scalar> up = far * Vec3<Scalar>::UnitZ();
  Points3<Scalar> closed(3, n + 4);
  closed.leftCols(n) = path;
  closed.col(n) = after;
  closed.col(n + 1) = after + up;
  closed.col(n + 2) = before + up;
  closed.col(n + 3) = before;
  return closed;
}

/// @brief How a tip path meets one loop.
template <class Scalar>
struct LoopPassage {
  long linking = 0;     ///< linking number of the closed tip path with the loop
  double residual = 0;  ///< distance of the Gauss integral from that integer
  int crossings = 0;    ///< signed crossings of the loop's spanning cone
  /// arc length along the tip path of the first crossing of the cone (NaN: none)
  Scalar first_crossing = std::numeric_limits<Scalar>::quiet_NaN();
  /// True when the path passes through the loop: linked, and the cone crossings agree.
  bool passes() const { return linking != 0 && crossings == linking; }
};

/// @brief Passage of the open tip `path` (3 x K, in order) through the closed `loop`
/// (3 x N): the linking number of close_tip_path(path) with the loop (Gauss integral,
/// abcm::linking_number), and the signed crossings of the open path with the cone from the
/// loop's mean to its edges (a spanning surface of the loop), positive along the loop's
/// right-hand normal.
template <class Scalar>
LoopPassage<Scalar> loop_passage(const Points3<Scalar>& path, const Points3<Scalar>& loop) {
  LoopPassage<Scalar> out;
  if (path.cols() < 2 || loop.cols() < 3 || !path.allFinite() || !loop.allFinite()) return out;
  const auto lk = linking_number(close_tip_path(path), loop);
  out.linking = lk.value;
  out.residual = lk.residual;
  const Vec3<Scalar> c = mean_point(loop);
  Scalar arc = Scalar(0);
  const Index n = loop.cols();
  for (Index k = 0; k + 1 < path.cols(); ++k) {
    const Vec3<Scalar> p = path.col(k), d = path.col(k + 1) - path.col(k);
    for (Index i = 0; i < n; ++i) {
      // segment p + t d, t in [0, 1), against the triangle (c, l_i, l_i+1) (Moller-Trumbore)
      const Vec3<Scalar> e1 = loop.col(i) - c, e2 = loop.col(i + 1 == n ? 0 : i + 1) - c;
      const Vec3<Scalar> h = d.cross(e2);
      const Scalar det = e1.dot(h);
      if (std::abs(det) < Scalar(1e-14)) continue;
      const Vec3<Scalar> s = p - c;
      const Scalar u = s.dot(h) / det;
      if (u < Scalar(0) || u > Scalar(1)) continue;
      const Vec3<Scalar> q = s.cross(e1);
      const Scalar v = d.dot(q) / det;
      if (v < Scalar(0) || u + v > Scalar(1)) continue;
      const Scalar t = e2.dot(q) / det;
      if (t < Scalar(0) || t >= Scalar(1)) continue;
      // the cone's orientation: e1 x e2 follows the loop's right-hand normal
      out.crossings += d.dot(e1.cross(e2)) > Scalar(0) ? 1 : -1;
      if (!(out.first_crossing == out.first_crossing)) out.first_crossing = arc + t * d.norm();
    }
    arc += d.norm();
  }
  return out;
}

/// @brief Verdict of the ground-truth dressing test.
template <class Scalar>
struct DressingVerdict {
  bool success = false;        ///< through b_0, then through b_T, garment not dragged
  std::string failure;         ///< empty on success, else why
  LoopPassage<Scalar> entry;   ///< passage through the true entry loop
  LoopPassage<Scalar> target;  ///< passage through the true target loop
  Scalar drag = Scalar(0);     ///< garment displacement by rod contact (see judge_dressing)
};

/// @brief The ground-truth test: the tip path passes through the true `entry_loop`, then
/// through the true `target_loop` (first cone crossing earlier along the path), and the
/// garment displacement by rod contact `drag` (metres; DressingWorld::drag()) stays at or
/// below `drag_bound`. The loops are the true ones at the end of the motion.
template <class Scalar>
DressingVerdict<Scalar> judge_dressing(const Points3<Scalar>& path,
                                       const Points3<Scalar>& entry_loop,
                                       const Points3<Scalar>& target_loop, Scalar drag,
                                       Scalar drag_bound) {
  DressingVerdict<Scalar> v;
  v.entry = loop_passage(path, entry_loop);
  v.target = loop_passage(path, target_loop);
  v.drag = drag;
  if (!v.entry.passes())
    v.failure = "the rod did not pass through the entry opening";
  else if (!v.target.passes())
    v.failure = "the rod did not pass through the target opening";
  else if (!(v.entry.first_crossing < v.target.first_crossing))
    v.failure = "the rod passed the target opening before the entry opening";
  else if (!(drag <= drag_bound))
    v.failure = "the rod dragged the garment";
  v.success = v.failure.empty();
  return v;
}

}  // namespace abcm::sim
