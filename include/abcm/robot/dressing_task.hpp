// SPDX-License-Identifier: BSD-3-Clause
/// @file dressing_task.hpp
/// @brief The dressing-assistance task of Sec. VIII-C as a state machine: grasp
/// behind the entry opening, lift until S > 0.5, slide the rod along the dressing
/// path, and grasp again when the opening monitor detects a failed grasp.
#pragma once

#include <stdexcept>

#include "opening_monitor.hpp"

namespace abcm::robot {

/// Phase of the dressing task.
enum class DressingPhase {
  Grasp,   ///< find the grasp pose (grasp heuristic) and close the hand
  Lift,    ///< lift the garment until the entry opening is open
  Insert,  ///< slide the rod along the dressing path while the opening stays open
  Done,    ///< the rod tip reached the target opening
  Aborted  ///< too many failed grasps
};

/// Readable name of a phase.
inline const char* dressing_phase_name(DressingPhase p) {
  switch (p) {
    case DressingPhase::Grasp:
      return "grasp";
    case DressingPhase::Lift:
      return "lift";
    case DressingPhase::Insert:
      return "insert";
    case DressingPhase::Done:
      return "done";
    case DressingPhase::Aborted:
      return "aborted";
  }
  return "?";
}

/// @brief What the robot reports to the task each control cycle.
template <class Scalar>
struct DressingObservation {
  Scalar opening_size = Scalar(0);  ///< S of b_0 (Eq. 26) from the tracker
  /// The hand holds the garment: the grasp closed on cloth, and nothing (a force sensor, the
  /// tracker's empty-grasp test, TrackerSettings::empty_grasp_frames) says it has let go. False
  /// in Lift or Insert is a failure, like a collapse of S.
  bool grasped = false;
  bool rod_at_target = false;  ///< the rod tip has reached the end of the path
};

/// @brief Sequencing of Sec. VIII-C with failure detection (Fig. 8).
///
/// Grasp -> Lift (while the OpeningMonitor reports Closed) -> Insert (once Open) ->
/// Done. A Failed monitor state in Lift or Insert (the garment slipped), or a hand that no
/// longer holds the garment there (DressingObservation::grasped false), sends the task back to
/// Grasp, up to `max_grasps` grasps in total.
template <class Scalar>
class DressingTask {
 public:
  /// A task that allows `max_grasps` grasp attempts, monitoring S with `monitor`.
  explicit DressingTask(int max_grasps = 3, const OpeningMonitorSettings<Scalar>& monitor = {})
      : max_grasps_(max_grasps), monitor_(monitor) {
    if (max_grasps < 1) throw std::invalid_argument("abcm::robot::DressingTask: max_grasps >= 1");
  }

  /// @brief Advances the task by one control cycle; returns the phase to act in now.
  DressingPhase update(const DressingObservation<Scalar>& obs) {
    switch (phase_) {
      case DressingPhase::Grasp:
        if (obs.grasped) {
          ++grasps_;
          monitor_.reset();
          phase_ = DressingPhase::Lift;
        }
        break;
      case DressingPhase::Lift:
      case DressingPhase::Insert: {
        const OpeningState s = monitor_.update(obs.opening_size);
        if (s == OpeningState::Failed || !obs.grasped) {
          ++failures_;
          phase_ = grasps_ >= max_grasps_ ? DressingPhase::Aborted : DressingPhase::Grasp;
        } else if (phase_ == DressingPhase::Lift && s == OpeningState::Open) {
          phase_ = DressingPhase::Insert;
        } else if (phase_ == DressingPhase::Insert && obs.rod_at_target) {
          phase_ = DressingPhase::Done;
        }
        break;
      }
      case DressingPhase::Done:
      case DressingPhase::Aborted:
        break;
    }
    return phase_;
  }

  /// Current phase.
  DressingPhase phase() const { return phase_; }
  /// Grasps executed so far.
  int grasps() const { return grasps_; }
  /// Failed grasps detected so far.
  int failures() const { return failures_; }
  /// The opening monitor.
  const OpeningMonitor<Scalar>& monitor() const { return monitor_; }

 private:
  int max_grasps_;
  OpeningMonitor<Scalar> monitor_;
  DressingPhase phase_ = DressingPhase::Grasp;
  int grasps_ = 0;
  int failures_ = 0;
};

}  // namespace abcm::robot
