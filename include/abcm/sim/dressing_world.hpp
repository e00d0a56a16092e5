// SPDX-License-Identifier: BSD-3-Clause
/// @file dressing_world.hpp
/// @brief The simulated world a dressing robot acts on: a garment on the table (scenario
/// "robot": no scripted hand), a parallel gripper that grasps the cloth particles between
/// its fingers at a commanded pose and lets go (or slips), and a rod that is a capsule
/// collider in the cloth solver. It records the rod tip's path and the garment's
/// displacement, for the ground-truth test of dressing_truth.hpp.
#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include "cloth.hpp"
#include "dressing_truth.hpp"
#include "hand.hpp"
#include "scenario.hpp"

namespace abcm::sim {

/// @brief Geometry of a parallel gripper's grasp (gripper frame: x = closing axis of the
/// fingers, z = approach direction, y = z x x; origin = the tool centre point).
template <class Scalar>
struct GripperSettings {
  Scalar half_opening = Scalar(0.03);  ///< fingers open +- this along x, metres
  Scalar half_width = Scalar(0.012);   ///< finger half width along y, metres
  Scalar reach = Scalar(0.012);        ///< the fingers reach this far along z past the TCP
  Scalar above = Scalar(0.01);         ///< and this far back (against z) from it
  /// A pinch from above takes the top layer: particles within this height of the highest
  /// particle between the fingers.
  Scalar layer = Scalar(0.003);
};

/// @brief Parameters of a DressingWorld.
template <class Scalar>
struct DressingWorldSettings {
  Scalar rod_radius = Scalar(0.025);  ///< the rod (a child's leg prosthesis), metres
  Scalar rod_length = Scalar(0.35);   ///< from the tip back to the hand holding it, metres
  /// The rod's last `taper_length` metres taper like a ski, from `tip_radius` at the tip to
  /// rod_radius, its lower side straight (so cloth in front of the tip rides up over it).
  Scalar taper_length = Scalar(0.08);
  Scalar tip_radius = Scalar(0.003);  ///< radius at the tip, metres
  int taper_pieces = 8;               ///< capsules approximating the taper
  GripperSettings<Scalar> gripper;    ///< the grasping hand
  /// Render the gripper (with its forearm) and the rod into the sensor images (kLabelHand).
  bool render_robot = true;
};

/// @brief A garment a robot dresses: the cloth, a gripper and a rod, rendered by the
/// simulated Kinect, with ground truth (everything in the table frame, z up).
///
/// The controller sets the gripper pose and the rod pose once per frame, closes and opens
/// the gripper, and calls advance(); the world never moves anything by itself.
template <class Scalar>
class DressingWorld {
 public:
  using Mat3 = Eigen::Matrix<Scalar, 3, 3>;  ///< a rotation (gripper and rod orientation)

  /// A `category` garment placed by `seed` (as the dress scenario: +-4 cm, +-0.25 rad).
  DressingWorld(const std::string& category, std::uint64_t seed,
                const ScenarioOptions<Scalar>& options = {},
                const DressingWorldSettings<Scalar>& settings = {})
      : settings_(settings), scenario_(category, "robot", seed, options) {
    start_ = scenario_.cloth().positions();
  }

  /// The scene (camera, template, mesh, ground truth).
  const Scenario<Scalar>& scenario() const { return scenario_; }
  /// The cloth.
  const Cloth<Scalar>& cloth() const { return scenario_.cloth(); }
  /// The settings.
  const DressingWorldSettings<Scalar>& settings() const { return settings_; }

  /// @brief The particles a gripper at `tcp` with orientation `rotation` (columns: closing
  /// axis, y, approach) would hold: those between the fingers, top layer only.
  std::vector<Index> particles_between_fingers(const Vec3<Scalar>& tcp,
                                               const Mat3& rotation) const {
    const auto& g = settings_.gripper;
    const Points3<Scalar>& x = cloth().positions();
    std::vector<Index> in;
    Scalar top = -std::numeric_limits<Scalar>::max();
    for (Index i = 0; i < x.cols(); ++i) {
      const Vec3<Scalar> d = rotation.transpose() * (x.col(i) - tcp);
      if (std::abs(d.x()) > g.half_opening || std::abs(d.y()) > g.half_width || d.z() > g.reach ||
          d.z() < -g.above)
        continue;
      in.push_back(i);
      top = std::max(top, x(2, i));
    }
    std::vector<Index> held;
    for (Index i : in)
      if (x(2, i) >= top - g.layer) held.push_back(i);
    return held;
  }

  /// @brief Closes the gripper at the pose: the particles between the fingers follow it
  /// from now on. Returns false (and holds nothing) when there is no cloth between them.
  bool close_gripper(const Vec3<Scalar>& tcp, const Mat3& rotation) {
    move_gripper(tcp, rotation);
    const auto held = particles_between_fingers(tcp, rotation);
    cloth_mut().release();
    if (held.empty()) return false;
    cloth_mut().grasp(held, tcp);
    grasp_rotation_ = rotation;
    return true;
  }
  /// Moves the gripper (held particles keep their pose relative to it).
  void move_gripper(const Vec3<Scalar>& tcp, const Mat3& rotation) {
    gripper_ = tcp;
    gripper_rotation_ = rotation;
    gripper_seen_ = true;
    if (holding()) cloth_mut().set_hand(tcp, rotation * grasp_rotation_.transpose());
  }
  /// Opens the gripper, or the garment slips out of it: the particles are released.
  void open_gripper() { cloth_mut().release(); }
  /// True while the gripper holds cloth.
  bool holding() const { return !cloth().grasped().empty(); }
  /// The gripper position.
  const Vec3<Scalar>& gripper() const { return gripper_; }

  /// @brief Puts the rod's tip at `tip` with unit `axis` (tip direction). The rod is a
  /// capsule of rod_radius along the axis from rod_length behind the tip to taper_length
  /// behind it, then `taper_pieces` capsules whose radius shrinks to tip_radius at the tip
  /// with their lower side on the line of the rod's lower side (the side facing down): a
  /// tapered tip that slides between two layers of cloth lifts the upper one. While
  /// recording, the rod's front point joins the tip path: the centre of the taper's front end
  /// (`tip_radius` above the lower side at the tip), or `tip` without a taper.
  void set_rod(const Vec3<Scalar>& tip, const Vec3<Scalar>& axis) {
    rod_tip_ = tip;
    rod_axis_ = axis.normalized();
    rod_seen_ = true;
    const Scalar R = settings_.rod_radius, Lt = settings_.taper_length;
    const int k = std::max(0, settings_.taper_pieces);
    Vec3<Scalar> up = Vec3<Scalar>::UnitZ() - rod_axis_ * rod_axis_.z();
    up = up.norm() > Scalar(1e-6) ? Vec3<Scalar>(up.normalized())
                                  : Vec3<Scalar>(rod_axis_.unitOrthogonal());
    const Vec3<Scalar> bottom_tip = tip - R * up;  // the lower side's line at the tip
    colliders_.resize(std::size_t(1 + k));
    colliders_[0] = {Vec3<Scalar>(tip - (k > 0 ? Lt : Scalar(0)) * rod_axis_),
                     Vec3<Scalar>(tip - settings_.rod_length * rod_axis_), R};
    for (int i = 0; i < k; ++i) {
      // piece i spans [s0, s1] behind the tip; radius at its front end s0
      const Scalar s0 = Lt * Scalar(i) / Scalar(k), s1 = Lt * Scalar(i + 1) / Scalar(k);
      const Scalar r = settings_.tip_radius + (R - settings_.tip_radius) * s0 / Lt;
      const Vec3<Scalar> a = bottom_tip - s0 * rod_axis_ + r * up;
      const Vec3<Scalar> b = bottom_tip - s1 * rod_axis_ + r * up;
      colliders_[std::size_t(1 + i)] = {a, b, r};
    }
    cloth_mut().set_colliders(colliders_);
    front_ = k > 0 ? colliders_[1].a : tip;
    if (recording_) {
      tip_path_.conservativeResize(3, tip_path_.cols() + 1);
      tip_path_.col(tip_path_.cols() - 1) = front_;
    }
  }
  /// The rod tip (the point on the axis set by set_rod()).
  const Vec3<Scalar>& rod_tip() const { return rod_tip_; }
  /// The rod's front point (what the tip path records; see set_rod()).
  const Vec3<Scalar>& rod_front() const { return front_; }
  /// The rod axis (towards the tip).
  const Vec3<Scalar>& rod_axis() const { return rod_axis_; }

  /// @brief Starts a new insertion: the tip path is cleared and recorded from now on, the
  /// contact counters reset, and the garment's reference pose for drag() taken.
  void begin_insertion() {
    recording_ = true;
    tip_path_.resize(3, 0);
    cloth_mut().reset_contacts();
    start_ = cloth().positions();
  }
  /// Stops recording the tip path.
  void end_insertion() { recording_ = false; }
  /// The rod tip's path since begin_insertion(), 3 x K.
  const Points3<Scalar>& tip_path() const { return tip_path_; }

  /// @brief Displacement of the garment since begin_insertion(): the horizontal movement of
  /// the mean of the particles that are not held by the gripper (the rod pushing or pulling
  /// the garment over the table; lifting the cloth around the rod does not count).
  Scalar drag() const {
    const Points3<Scalar>& x = cloth().positions();
    const auto& w = cloth().inverse_masses();
    Vec3<Scalar> d = Vec3<Scalar>::Zero();
    Index n = 0;
    for (Index i = 0; i < x.cols(); ++i)
      if (w[i] > Scalar(0)) {
        d += x.col(i) - start_.col(i);
        ++n;
      }
    if (n == 0) return Scalar(0);
    d /= Scalar(n);
    return std::hypot(d.x(), d.y());
  }

  /// Simulates one sensor frame with the current gripper and rod poses.
  void advance() { scenario_.advance(); }

  /// @brief Renders the current frame into `f`, reusing its storage; with `render_robot` the
  /// gripper and the rod are occluders labelled kLabelHand.
  void render(Frame<Scalar>& f) {
    occluders_.clear();
    if (gripper_seen_ && settings_.render_robot) {
      const Vec3<Scalar> up = -gripper_rotation_.col(2);
      occluders_.push_back(
          make_arm_mesh<Scalar>(gripper_, gripper_ + Scalar(0.4) * up, Scalar(0.02), Scalar(0.03)));
    }
    if (rod_seen_ && settings_.render_robot)
      occluders_.push_back(make_arm_mesh<Scalar>(
          Vec3<Scalar>(rod_tip_ - settings_.rod_radius * Vec3<Scalar>::UnitZ()),
          Vec3<Scalar>(rod_tip_ - settings_.rod_length * rod_axis_), settings_.rod_radius,
          settings_.rod_radius));
    scenario_.set_occluders(occluders_);
    scenario_.render(f);
  }

  /// The ground truth of the current state.
  FrameTruth<Scalar> ground_truth() const { return scenario_.ground_truth(); }

 private:
  Cloth<Scalar>& cloth_mut() { return scenario_.mutable_cloth(); }

  DressingWorldSettings<Scalar> settings_;
  Scenario<Scalar> scenario_;
  Points3<Scalar> start_, tip_path_ = Points3<Scalar>(3, 0);
  std::vector<CapsuleCollider<Scalar>> colliders_;
  std::vector<ArmMesh<Scalar>> occluders_;
  Vec3<Scalar> gripper_ = Vec3<Scalar>::Zero(), rod_tip_ = Vec3<Scalar>::Zero(),
               front_ = Vec3<Scalar>::Zero(), rod_axis_ = Vec3<Scalar>::UnitX();
  Mat3 gripper_rotation_ = Mat3::Identity(), grasp_rotation_ = Mat3::Identity();
  bool gripper_seen_ = false, rod_seen_ = false, recording_ = false;
};

}  // namespace abcm::sim
