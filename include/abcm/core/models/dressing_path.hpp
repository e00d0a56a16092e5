// SPDX-License-Identifier: BSD-3-Clause
/// @file dressing_path.hpp
/// @brief Dressing paths (Sec. II): from the entry opening b_0 through the skeleton's central
/// point to each target opening b_T, recomputed from a garment's current state.
#pragma once

#include <cmath>
#include <stdexcept>
#include <vector>

#include "../geometry/widest_point.hpp"
#include "garment.hpp"

namespace abcm {

/// @brief A path a limb (or the robot's rod tip) follows through a garment (Sec. II).
template <class Scalar>
struct DressingPath {
  Index entry = 0;  ///< index of the entry opening b_0
  /// Index of the target opening b_T, or -1 for the path to the central point of a garment
  /// with a single opening (a cap).
  Index target = -1;
  /// The polyline, 3 x M: the centre of b_0, the inner points of b_0's branch (towards the
  /// central point), the central point, the inner points of b_T's branch, the centre of b_T.
  /// Branch end points are left out: C5 (Eq. 21) keeps them on the opening centres.
  Points3<Scalar> points;
  /// Unit direction of travel at the start (into the garment through b_0): the first
  /// segment of non-zero length, else the unit normal of b_0, else zero.
  Vec3<Scalar> start_tangent = Vec3<Scalar>::Zero();
  /// Unit direction of travel at the end (out through b_T): the last segment of non-zero
  /// length, else minus the unit normal of b_T, else zero. The rod of Sec. VIII-C is aligned
  /// with it.
  Vec3<Scalar> end_tangent = Vec3<Scalar>::Zero();

  /// Length of the polyline.
  Scalar length() const {
    Scalar l(0);
    for (Index i = 0; i + 1 < points.cols(); ++i)
      l += (points.col(i + 1) - points.col(i)).norm();
    return l;
  }
};

namespace detail {
// DressingPath::start_tangent of `path` from its points (see there).
template <class Scalar>
void set_start_tangent(DressingPath<Scalar>& path, const Garment<Scalar>& garment) {
  path.start_tangent.setZero();
  for (Index i = 0; i + 1 < path.points.cols(); ++i) {
    const Vec3<Scalar> d = path.points.col(i + 1) - path.points.col(i);
    if (d.squaredNorm() > tiny_squared_norm<Scalar>()) {
      path.start_tangent = d.normalized();
      break;
    }
  }
  if (path.start_tangent.isZero()) path.start_tangent = garment.opening_normal(path.entry);
}
}  // namespace detail

/// @brief The dressing path of `garment` from b_0 to opening `target` (or, with
/// `target` = -1, to the central point), from the current positions.
/// @throws std::invalid_argument if `target` is b_0 itself or out of range.
template <class Scalar>
DressingPath<Scalar> dressing_path(const Garment<Scalar>& garment, Index target) {
  const Index entry = garment.entry_index();
  if (target == entry || target < -1 || target >= garment.opening_count())
    throw std::invalid_argument("abcm::dressing_path: target must be another opening, or -1");
  const Skeleton& sk = garment.skeleton();
  const auto& x = garment.store().positions();
  std::vector<Vec3<Scalar>> pts;
  pts.push_back(garment.opening_center(entry));
  for (Index k = sk.path_size(entry) - 2; k >= 1; --k)
    pts.push_back(x.col(sk.path_particle(entry, k)));
  pts.push_back(x.col(sk.center));
  if (target >= 0) {
    for (Index k = 1; k + 1 < sk.path_size(target); ++k)
      pts.push_back(x.col(sk.path_particle(target, k)));
    pts.push_back(garment.opening_center(target));
  }
  DressingPath<Scalar> path;
  path.entry = entry;
  path.target = target;
  path.points.resize(3, static_cast<Index>(pts.size()));
  for (std::size_t i = 0; i < pts.size(); ++i)
    path.points.col(static_cast<Index>(i)) = pts[i];
  const Index m = path.points.cols();
  detail::set_start_tangent(path, garment);
  for (Index i = m - 1; i >= 1; --i) {
    const Vec3<Scalar> d = path.points.col(i) - path.points.col(i - 1);
    if (d.squaredNorm() > detail::tiny_squared_norm<Scalar>()) {
      path.end_tangent = d.normalized();
      break;
    }
  }
  if (path.end_tangent.isZero() && target >= 0) path.end_tangent = -garment.opening_normal(target);
  return path;
}

/// @brief `path` (of `garment`) made to start where b_0 is widest (widest_point()) instead of
/// at its centre, its start tangent recomputed; unchanged when b_0 has no point inside (a
/// flat, closed opening). A limb or a rod through b_0 then has the most room on every side:
/// the centre of an opening lifted from a flat layer lies a quarter of the way up it, and a
/// rod of 2.5 cm radius through it grazes the layer on the table.
template <class Scalar>
void start_at_widest_point(DressingPath<Scalar>& path, const Garment<Scalar>& garment) {
  const WidestPoint<Scalar> w = widest_point(garment.opening_points(path.entry));
  if (!(w.clearance > Scalar(0)) || path.points.cols() < 1) return;
  path.points.col(0) = w.point;
  detail::set_start_tangent(path, garment);
}

/// @brief The dressing paths of `garment` from the current state: one per target opening
/// b_T (every opening but b_0, in opening order), or, for a garment with a single opening,
/// the one path from b_0 to the central point.
template <class Scalar>
std::vector<DressingPath<Scalar>> dressing_paths(const Garment<Scalar>& garment) {
  std::vector<DressingPath<Scalar>> paths;
  for (Index t : garment.target_indices())
    paths.push_back(dressing_path(garment, t));
  if (paths.empty()) paths.push_back(dressing_path(garment, Index(-1)));
  return paths;
}

}  // namespace abcm
