// SPDX-License-Identifier: BSD-3-Clause
/// @file pa10.hpp
/// @brief The Mitsubishi PA-10 7-DOF arm of Sec. VIII-C, and the two-arm set-up.
#pragma once

#include "serial_chain.hpp"

namespace abcm::robot {

/// @brief Kinematic model of a Mitsubishi PA-10 (PA10-7C): 7 revolute joints
/// S1 S2 S3 E1 E2 W1 W2 in standard DH form, link lengths 0.317 m (base to
/// shoulder), 0.450 m (shoulder to elbow), 0.480 m (elbow to wrist), 0.070 m
/// (wrist to flange), and the manufacturer's nominal joint ranges
/// (+-177, +-91, +-174, +-137, +-255, +-165, +-255 degrees).
/// @param base world from the arm's base.
/// @param tool flange from tool centre point (e.g. the tip of a held rod).
template <class Scalar>
SerialChain<Scalar> pa10_arm(
    const typename SerialChain<Scalar>::Isometry& base = SerialChain<Scalar>::Isometry::Identity(),
    const typename SerialChain<Scalar>::Isometry& tool =
        SerialChain<Scalar>::Isometry::Identity()) {
  const Scalar deg = Scalar(EIGEN_PI) / Scalar(180);
  const Scalar h = Scalar(EIGEN_PI) / Scalar(2);
  auto joint = [&](Scalar alpha, Scalar d, Scalar limit_deg) {
    DhJoint<Scalar> j;
    j.alpha = alpha;
    j.d = d;
    j.min_angle = -limit_deg * deg;
    j.max_angle = limit_deg * deg;
    return j;
  };
  std::vector<DhJoint<Scalar>> joints{
      joint(-h, Scalar(0.317), Scalar(177)),       joint(h, Scalar(0), Scalar(91)),
      joint(-h, Scalar(0.450), Scalar(174)),       joint(h, Scalar(0), Scalar(137)),
      joint(-h, Scalar(0.480), Scalar(255)),       joint(h, Scalar(0), Scalar(165)),
      joint(Scalar(0), Scalar(0.070), Scalar(255))};
  return SerialChain<Scalar>(std::move(joints), base, tool);
}

/// @brief Tool transform of a straight rod of `length` held along the flange's z axis
/// (a gripper offset `grip_offset` from the flange): the rod tip becomes the tool
/// centre point, its axis the tool z axis (Sec. VIII-C: "the rod was considered as an
/// extension of the robot's kinematic chain").
template <class Scalar>
typename SerialChain<Scalar>::Isometry rod_tool(Scalar length, Scalar grip_offset = Scalar(0.1)) {
  typename SerialChain<Scalar>::Isometry T = SerialChain<Scalar>::Isometry::Identity();
  T.translation() = Vec3<Scalar>(Scalar(0), Scalar(0), grip_offset + length);
  return T;
}

/// @brief The bimanual set-up: two PA-10 arms, the left one grasping and lifting the
/// garment, the right one holding the rod.
template <class Scalar>
struct DualArm {
  SerialChain<Scalar> left;   ///< grasping arm
  SerialChain<Scalar> right;  ///< rod arm (tool = rod tip)

  /// Two arms mounted `spacing` apart along the world y axis at height `mount_height`
  /// behind a table at the world origin (x pointing from the robot to the table), the
  /// right arm holding a rod of `rod_length`.
  static DualArm side_by_side(Scalar spacing = Scalar(0.8), Scalar mount_height = Scalar(0.0),
                              Scalar base_x = Scalar(-0.55), Scalar rod_length = Scalar(0.35)) {
    using Iso = typename SerialChain<Scalar>::Isometry;
    Iso bl = Iso::Identity(), br = Iso::Identity();
    bl.translation() = Vec3<Scalar>(base_x, spacing / Scalar(2), mount_height);
    br.translation() = Vec3<Scalar>(base_x, -spacing / Scalar(2), mount_height);
    return DualArm{pa10_arm<Scalar>(bl), pa10_arm<Scalar>(br, rod_tool<Scalar>(rod_length))};
  }
};

}  // namespace abcm::robot
