// SPDX-License-Identifier: BSD-3-Clause
/// @file rod_trajectory.hpp
/// @brief The rod's path through the garment (Sec. VIII-C, step 2): waypoints of the
/// rod tip along a dressing path, and the joint trajectory of the arm holding the rod.
#pragma once

#include <stdexcept>
#include <vector>

#include "../core/models/dressing_path.hpp"
#include "inverse_kinematics.hpp"

namespace abcm::robot {

/// @brief One waypoint of the rod: tip position and unit rod axis (pointing forward).
template <class Scalar>
struct RodWaypoint {
  Vec3<Scalar> tip;   ///< rod tip
  Vec3<Scalar> axis;  ///< unit direction of the rod, from its held end to its tip
};

/// @brief Waypoints of the rod tip along `path`, spaced at most `step` apart, starting
/// `approach` metres in front of the entry opening (outside the garment).
///
/// The rod axis at each waypoint is the direction of the path segment the tip last
/// traversed ("aligned with the last segment of the trajectory"), so the rod body
/// trails along the path it came through; on the approach it is the entry tangent.
/// @throws std::invalid_argument for a path with fewer than 2 points, a zero-length
/// path, or a non-positive step.
template <class Scalar>
std::vector<RodWaypoint<Scalar>> rod_waypoints(const DressingPath<Scalar>& path, Scalar step,
                                               Scalar approach = Scalar(0.1)) {
  if (path.points.cols() < 2 || !(step > Scalar(0)) || !(path.length() > Scalar(0)) ||
      !path.points.allFinite())
    throw std::invalid_argument(
        "abcm::robot::rod_waypoints: need a finite path of non-zero length");
  std::vector<RodWaypoint<Scalar>> out;
  Vec3<Scalar> axis = path.start_tangent.squaredNorm() > Scalar(0)
                          ? Vec3<Scalar>(path.start_tangent)
                          : Vec3<Scalar>((path.points.col(1) - path.points.col(0)).normalized());
  const Vec3<Scalar> start = path.points.col(0);
  if (approach > Scalar(0)) out.push_back({Vec3<Scalar>(start - approach * axis), axis});
  out.push_back({start, axis});
  for (Index i = 0; i + 1 < path.points.cols(); ++i) {
    const Vec3<Scalar> a = path.points.col(i), b = path.points.col(i + 1);
    const Scalar len = (b - a).norm();
    if (!(len > Scalar(1e-9))) continue;
    axis = (b - a) / len;
    using std::ceil;
    const int pieces = static_cast<int>(ceil(len / step));
    for (int k = 1; k <= pieces; ++k)
      out.push_back({Vec3<Scalar>(a + (b - a) * (Scalar(k) / Scalar(pieces))), axis});
  }
  return out;
}

/// @brief World pose of the table frame that lays `path` out in front of the rod arm of
/// DualArm::side_by_side() (Sec. VIII-C set-up): the table plane stays horizontal, the
/// path's horizontal start-to-end direction becomes the world +x axis (away from the
/// robot, which stands at the waist side of the table), and the path start (the entry
/// opening's centre) goes to `entry` in x and y; table heights are kept, shifted by
/// `entry.z()`.
///
/// The default `entry` (0.10, 0, 0.25) m puts the waist midway between the two arms,
/// 0.65 m in front of their bases and 0.25 m above them. A rod tip at 0.55 to 1.3 m in
/// front of the right arm's base then has the flange (0.45 m behind the tip for the
/// default rod_tool()) between the inner bound set by the elbow limit and the arm's reach.
template <class Scalar>
typename SerialChain<Scalar>::Isometry table_pose_for_path(
    const DressingPath<Scalar>& path,
    const Vec3<Scalar>& entry = Vec3<Scalar>(Scalar(0.10), Scalar(0), Scalar(0.25))) {
  using Iso = typename SerialChain<Scalar>::Isometry;
  if (path.points.cols() < 1 || !path.points.allFinite() || !entry.allFinite())
    throw std::invalid_argument("abcm::robot::table_pose_for_path: need a finite path");
  Vec3<Scalar> d = path.points.col(path.points.cols() - 1) - path.points.col(0);
  d.z() = Scalar(0);
  if (!(d.norm() > Scalar(1e-6))) d = Vec3<Scalar>::UnitX();
  d.normalize();
  Iso T = Iso::Identity();
  T.linear().row(0) = d.transpose();
  T.linear().row(1) = Vec3<Scalar>::UnitZ().cross(d).transpose();
  T.linear().row(2) = Vec3<Scalar>::UnitZ().transpose();
  const Vec3<Scalar> start = T.linear() * path.points.col(0);
  T.translation() = entry - Vec3<Scalar>(start.x(), start.y(), Scalar(0));
  return T;
}

/// @brief Joint trajectory of the rod-holding arm through `waypoints` (tool centre point =
/// rod tip, IkMode::PositionAndAxis), each IK warm-started from the previous solution.
template <class Scalar>
struct RodPlan {
  std::vector<VecX<Scalar>> joints;       ///< one joint vector per waypoint
  std::vector<bool> reached;              ///< whether the IK converged at each waypoint
  Scalar max_position_error = Scalar(0);  ///< worst tip error over the plan (m)
  Scalar max_axis_error = Scalar(0);      ///< worst rod axis error over the plan (rad)
  /// True when every waypoint was reached.
  bool complete() const {
    for (bool r : reached)
      if (!r) return false;
    return !reached.empty();
  }
};

/// @brief Plans the arm motion that slides the rod tip along `waypoints`.
template <class Scalar>
RodPlan<Scalar> plan_rod_motion(const SerialChain<Scalar>& arm,
                                const std::vector<RodWaypoint<Scalar>>& waypoints,
                                const VecX<Scalar>& q0, const IkSettings<Scalar>& settings = {}) {
  RodPlan<Scalar> plan;
  VecX<Scalar> q = q0;
  for (const auto& wp : waypoints) {
    IkTarget<Scalar> target;
    target.mode = IkMode::PositionAndAxis;
    target.position = wp.tip;
    target.axis = wp.axis;
    const IkResult<Scalar> r = solve_ik(arm, target, q, settings);
    q = r.q;
    plan.joints.push_back(r.q);
    plan.reached.push_back(r.converged);
    plan.max_position_error = std::max(plan.max_position_error, r.position_error);
    plan.max_axis_error = std::max(plan.max_axis_error, r.orientation_error);
  }
  return plan;
}

}  // namespace abcm::robot
