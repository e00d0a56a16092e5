// SPDX-License-Identifier: BSD-3-Clause
/// @file hand_grasp.hpp
/// @brief The cloth prior beside the tracker in `abcm track` (simulated runs and recordings):
/// held at a known grasp, or at the hand seen in the foreign-object mask (when a hand holds
/// the cloth, and where: perception::HandEstimator, sim::ClothPrior).
#pragma once

#include <abcm/core/models/garment.hpp>
#include <abcm/perception/hand_estimate.hpp>
#include <abcm/sim/cloth_prior.hpp>
#include <cstdio>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace abcm::cli {

/// @brief A grasp seen, not told: the hand's estimated grasp point (HandEstimator) takes hold
/// of the cloth once it has been within `contact` of the cloth prior's cloth for
/// `contact_frames` frames, and lets go after `lost_frames` frames without a hand.
class SeenGrasp {
 public:
  double contact = 0.02;   ///< m, hand's grasp point to the nearest cloth vertex
  int contact_frames = 2;  ///< frames in contact before it holds
  int lost_frames = 3;     ///< frames without a hand before it lets go

  /// The grasp of this frame from the hand estimate `hand` and the cloth of `prior`.
  /// Returns true while held; `pose` is the hand's pose (translation: its grasp point).
  bool update(const perception::HandEstimate<double>& hand, const sim::ClothPrior<double>& prior,
              RigidMotion<double>& pose) {
    if (hand.found) {
      missing_ = 0;
      last_ = hand.grasp;
      if (!held_) {
        touching_ = prior.distance_to_cloth(hand.grasp) < contact ? touching_ + 1 : 0;
        held_ = touching_ >= contact_frames;
      }
    } else if (++missing_ >= lost_frames) {
      held_ = false;
      touching_ = 0;
    }
    pose = RigidMotion<double>{Eigen::Matrix3d::Identity(), last_};
    return held_;
  }
  /// True while held.
  bool held() const { return held_; }

 private:
  Vec3<double> last_ = Vec3<double>::Zero();
  int touching_ = 0, missing_ = 0;
  bool held_ = false;
};

/// @brief The model's grasp 0 follows a hand at `pose` while `held` (made at the hand's
/// grasp point when it takes hold, released when it lets go); the pose from anywhere
/// (kinematics, or the hand seen: SeenGrasp).
inline void follow_grasp(Garment<double>& garment, const RigidMotion<double>& pose, bool held,
                         const GraspSettings<double>& settings = {}) {
  if (held && !garment.holds(0)) garment.grasp_near(0, pose.translation, pose, settings);
  if (!held && garment.holds(0)) garment.release(0);
  if (garment.holds(0)) garment.set_grasp_pose(0, pose);
}

/// @brief The cloth prior of a run, fitted to `garment` (flat, table frame) from the shipped
/// template of its category: `mode` "off" gives none; "auto" tries the sizes in `sizes` and
/// keeps the best fit, none when no size fits (a warning on stderr says why); "on" the same,
/// but an error when none fits.
/// @throws std::invalid_argument for an unknown mode, and with "on" when no template fits.
inline std::optional<sim::ClothPrior<double>> fit_cloth_prior(
    const std::string& mode, const Garment<double>& garment, const std::vector<std::string>& sizes,
    const sim::ClothPriorSettings<double>& settings = {}) {
  if (mode != "auto" && mode != "on" && mode != "off")
    throw std::invalid_argument("unknown --cloth-prior '" + mode + "' (auto, on, off)");
  std::optional<sim::ClothPrior<double>> best;
  if (mode == "off") return best;
  std::string why;
  for (const auto& size : sizes)
    try {
      sim::ClothPrior<double> p(
          sim::load_shipped_template<double>(garment_category_name(garment.category()), size),
          garment, settings);
      if (!best || p.fit_error() < best->fit_error()) best.emplace(std::move(p));
    } catch (const std::exception& e) {
      why = e.what();
    }
  if (!best && mode == "on") throw std::invalid_argument(why);
  if (!best) std::fprintf(stderr, "warning: no cloth prior: %s\n", why.c_str());
  return best;
}

/// @brief One run's prior loop around the tracker: predict() before Tracker::track(),
/// correct() after it. Without a prior both do nothing.
class PriorLoop {
 public:
  /// `seen_grasp`: with no known pose, look for the hand in the mask (SeenGrasp).
  PriorLoop(std::optional<sim::ClothPrior<double>> prior, bool seen_grasp,
            const GraspSettings<double>& grasp = {})
      : prior_(std::move(prior)), seen_grasp_(seen_grasp), grasp_(grasp) {}

  /// True when there is a prior.
  bool active() const { return prior_.has_value(); }

  /// Predict with the gripper's known pose (the model's grasp is the caller's: it knows it).
  void predict_known(Garment<double>& garment, const RigidMotion<double>& pose, bool grasped) {
    if (!prior_) return;
    prior_->advance(pose, grasped);
    prior_->pull(garment);
  }

  /// @brief Predict with the hand seen in `mask` of `cloud` (camera -> model frame: `rotation`,
  /// `translation`): the prior and the model's grasp 0 follow it while it holds the cloth.
  template <class Cloud>
  void predict_seen(Garment<double>& garment, const Cloud& cloud, const std::uint8_t* mask,
                    const Eigen::Matrix3d& rotation, const Vec3<double>& translation) {
    if (!prior_) return;
    RigidMotion<double> pose;
    bool held = false;
    if (seen_grasp_) {
      const auto hand = hands_.estimate(cloud, mask, rotation, translation);
      held = seen_.update(hand, *prior_, pose);
      follow_grasp(garment, pose, held, grasp_);
    }
    prior_->advance(pose, held);
    prior_->pull(garment);
  }

  /// The cloth's rims toward what the tracker saw.
  void correct(const Garment<double>& garment) {
    if (prior_) prior_->correct(garment);
  }

 private:
  std::optional<sim::ClothPrior<double>> prior_;
  bool seen_grasp_ = true;
  GraspSettings<double> grasp_;
  perception::HandEstimator<double> hands_;
  SeenGrasp seen_;
};

}  // namespace abcm::cli
