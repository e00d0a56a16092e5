// SPDX-License-Identifier: BSD-3-Clause
/// @file grasp.hpp
/// @brief The grasp heuristic of Sec. VIII-C: the highest point in a region behind
/// the entry opening, with an approach vector and a hand orientation (Fig. 7, 1a).
#pragma once

#include <cmath>
#include <limits>
#include <optional>
#include <stdexcept>

#include "../core/geometry/polygon.hpp"

namespace abcm::robot {

/// @brief Shape of the region behind an opening in which the grasp point is sought.
template <class Scalar>
struct GraspRegion {
  Scalar min_depth = Scalar(0.02);  ///< start of the region behind the opening centre (m)
  Scalar max_depth = Scalar(0.10);  ///< end of the region behind the opening centre (m)
  /// Half width of the region across the garment, as a fraction of the opening's width.
  Scalar half_width_fraction = Scalar(0.35);
  /// Points within this height of the highest one count as equally high (m): of them the one
  /// nearest to the middle of the region's front edge (depth `min_depth`, centred across the
  /// opening) is chosen, so on a garment lying flat (all points about equally high, sensor
  /// noise deciding the highest) the grasp is centred behind the opening. 0: the highest.
  Scalar height_tolerance = Scalar(0);
};

/// @brief A grasp pose for a hand above the table.
template <class Scalar>
struct GraspPose {
  Vec3<Scalar> position;      ///< grasp point (a measured surface point)
  Vec3<Scalar> approach;      ///< unit approach direction of the hand (towards the point)
  Vec3<Scalar> closing_axis;  ///< unit direction in which the fingers close (the hand orientation)
  Scalar height = Scalar(0);  ///< height of the point above the table (m)
  /// Rotation with columns (closing_axis, approach x closing_axis, approach): the hand frame.
  Eigen::Matrix<Scalar, 3, 3> rotation() const {
    Eigen::Matrix<Scalar, 3, 3> R;
    R.col(0) = closing_axis;
    R.col(1) = approach.cross(closing_axis);
    R.col(2) = approach;
    return R;
  }
};

/// @brief Finds the grasp point for lifting an opening (Sec. VIII-C, step 1).
///
/// "Behind" is the direction from the opening's centre into the garment
/// (`inward`, e.g. towards the skeleton's central point), projected onto the table
/// plane. Among the surface points in the rectangle from `min_depth` to `max_depth`
/// behind the opening and within the half width across it, the highest above the
/// table is chosen (with `height_tolerance`: of the points that high within the tolerance,
/// the one nearest to the middle of the rectangle's front edge). The hand approaches from above
/// (minus the table normal) and closes along the inward direction, pinching the fabric across the
/// opening's rim.
/// @param points 3 x M measured surface points (NaN columns are skipped).
/// @param opening 3 x N points of the opening (its loop).
/// @param inward direction from the opening into the garment.
/// @param table_normal unit normal of the table, pointing up; `table_offset` is
///        \f$ n^T x \f$ of table points.
/// @return the grasp, or nothing when no point lies in the region or the input is degenerate.
template <class DerivedP, class DerivedO, class Scalar = ScalarOf<DerivedP>>
std::optional<GraspPose<Scalar>> find_grasp(const Eigen::MatrixBase<DerivedP>& points,
                                            const Eigen::MatrixBase<DerivedO>& opening,
                                            const Vec3<Scalar>& inward,
                                            const Vec3<Scalar>& table_normal, Scalar table_offset,
                                            const GraspRegion<Scalar>& region = {}) {
  if (points.rows() != 3 || opening.rows() != 3 || opening.cols() < 3)
    throw std::invalid_argument("abcm::robot::find_grasp: 3 x M points and a 3 x N opening");
  if (!opening.allFinite() || !inward.allFinite() || !table_normal.allFinite()) return std::nullopt;
  const Scalar nn = table_normal.norm();
  if (!(nn > Scalar(0))) return std::nullopt;
  const Vec3<Scalar> up = table_normal / nn;
  Vec3<Scalar> behind = inward - up * up.dot(inward);
  if (!(behind.squaredNorm() > detail::tiny_squared_norm<Scalar>())) return std::nullopt;
  behind.normalize();
  const Vec3<Scalar> across = up.cross(behind);
  const Vec3<Scalar> c = mean_point(opening);
  const auto rel = (opening.colwise() - c).eval();
  const Scalar width =
      (across.transpose() * rel).maxCoeff() - (across.transpose() * rel).minCoeff();
  const Scalar half = region.half_width_fraction * width;
  using std::abs;
  auto in_region = [&](const Vec3<Scalar>& d) {
    const Scalar depth = behind.dot(d);
    return depth >= region.min_depth && depth <= region.max_depth && abs(across.dot(d)) <= half;
  };
  // pass 1: the highest point; pass 2 (with a tolerance): the nearest to the front middle of
  // those at most `height_tolerance` lower
  std::optional<GraspPose<Scalar>> best;
  for (Index i = 0; i < points.cols(); ++i) {
    const Vec3<Scalar> p = points.col(i);
    if (!p.allFinite() || !in_region(p - c)) continue;
    const Scalar h = up.dot(p) - table_offset / nn;
    if (!best || h > best->height) best = GraspPose<Scalar>{p, -up, behind, h};
  }
  if (!best || !(region.height_tolerance > Scalar(0))) return best;
  const Scalar top = best->height;
  const Vec3<Scalar> front = c + region.min_depth * behind;
  Scalar nearest = std::numeric_limits<Scalar>::infinity();
  for (Index i = 0; i < points.cols(); ++i) {
    const Vec3<Scalar> p = points.col(i);
    if (!p.allFinite() || !in_region(p - c)) continue;
    const Scalar h = up.dot(p) - table_offset / nn;
    if (h < top - region.height_tolerance) continue;
    const Vec3<Scalar> e = p - front;
    const Scalar dist = (e - up * up.dot(e)).squaredNorm();
    if (dist < nearest) {
      nearest = dist;
      best = GraspPose<Scalar>{p, -up, behind, h};
    }
  }
  return best;
}

}  // namespace abcm::robot
