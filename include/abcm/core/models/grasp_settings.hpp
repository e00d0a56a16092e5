// SPDX-License-Identifier: BSD-3-Clause
/// @file grasp_settings.hpp
/// @brief How a Garment's grasp holds its points (Garment::grasp(), Garment::grasp_near()).
#pragma once

#include "../config.hpp"

namespace abcm {

/// @brief Settings of one grasp of a Garment (GraspConstraint per held point). Lengths in metres.
template <class Scalar>
struct GraspSettings {
  /// Boundary points within this distance of the grasp point are held rigidly
  /// (Garment::grasp_near(); about the fingers' width).
  Scalar radius = Scalar(0.015);
  /// When no boundary point is within `radius`, the nearest one within `reach` is tethered
  /// instead: it keeps its present offset in the gripper's frame, within `tether_slack`.
  Scalar reach = Scalar(0.08);
  /// How far a tethered point may move from its offset before it is pulled back (m). (A
  /// tether that only bounded the distance to the grasp point let the rim hang anywhere on
  /// that sphere: in closed-loop dressing the lifted waist then trailed the gripper by 4-5 cm.)
  Scalar tether_slack = Scalar(0.005);
  /// How far a held point may move from its target before it is pulled back (the slack
  /// radius of GraspConstraint; 0 = held rigidly).
  Scalar slack = Scalar(0);
  /// Strength c_s of the grasp constraints, in (0, 1].
  Scalar strength = Scalar(1);
  /// Carry (0 = off): when the gripper moves (Garment::set_grasp_pose()), every free point of
  /// an opening it holds moves with it by the weight \f$ e^{-d^2 / (2 L^2)} \f$ of its
  /// distance d to the nearest held point, L = `carry_length` (m): the cloth near the fingers
  /// goes where they go, the far end of the opening stays (a prediction the vision step and
  /// the constraints then correct).
  Scalar carry_length = Scalar(0);
};

}  // namespace abcm
