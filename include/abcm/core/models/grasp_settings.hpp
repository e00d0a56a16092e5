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
  /// The side the fingers come from (model frame, any length; zero = not known): for a grasp
  /// made from above, the table's normal. A flat opening lies in two layers a few millimetres
  /// apart, and the model's noise decides which of them is nearer to the grasp point; the
  /// fingers pinch the layer facing them. With `facing` known, Garment::grasp_near() takes
  /// the nearest point of the layer facing the fingers: the one the opening runs through in
  /// the direction \f$ d \times u \f$, u = `facing`, d the direction into the garment (the
  /// opening's skeleton branch, end point to inner point; the convention of C6, Eq. 24), so
  /// that the lifted opening's normal points into the garment. A grasp of the other layer
  /// opens the model inside out, against C6 (measured in docs/robot.md).
  Vec3<Scalar> facing = Vec3<Scalar>::Zero();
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
