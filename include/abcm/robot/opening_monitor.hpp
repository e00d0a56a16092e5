// SPDX-License-Identifier: BSD-3-Clause
/// @file opening_monitor.hpp
/// @brief Watches the relative opening size S (Eq. 26) of the entry opening while
/// it is lifted, and detects a failed grasp (Sec. VIII-C, Fig. 8).
#pragma once

#include <cmath>
#include <stdexcept>

#include "../core/config.hpp"

namespace abcm::robot {

/// State of the entry opening as seen by OpeningMonitor.
enum class OpeningState {
  Closed,  ///< S has not yet exceeded the open threshold
  Open,    ///< S > open threshold: the rod may be inserted
  Failed   ///< S dropped after being open (or never opened in time): grasp again
};

/// @brief Parameters of OpeningMonitor.
template <class Scalar>
struct OpeningMonitorSettings {
  /// S above which the opening is wide enough to proceed (the paper: 0.5).
  Scalar open_threshold = Scalar(0.5);
  /// Once open, S below this value counts as a drop (hysteresis below the threshold).
  Scalar drop_threshold = Scalar(0.35);
  /// Consecutive frames S must stay above / below a threshold before the state changes
  /// (rejects single noisy frames).
  int confirm_frames = 3;
  /// Frames after reset() within which the opening must open; 0 = wait forever.
  int open_timeout_frames = 0;
  /// While not yet open: S below its peak since reset() by more than this (for
  /// `confirm_frames`) is a failure too, a garment that slipped during the lift; 0 = off.
  Scalar peak_drop = Scalar(0);
};

/// @brief Tracks S frame by frame and reports Closed -> Open -> (Failed).
///
/// A failure is a sustained drop of S after the opening was open (the garment slipped
/// out of the hand, Fig. 8), optionally a sustained fall of S from its peak before it
/// opened (`peak_drop`), or the opening not opening within the timeout. After a
/// failure the caller grasps again and calls reset().
template <class Scalar>
class OpeningMonitor {
 public:
  /// A monitor with the given settings, in state Closed.
  explicit OpeningMonitor(const OpeningMonitorSettings<Scalar>& settings = {}) : s_(settings) {
    if (!(s_.drop_threshold <= s_.open_threshold) || s_.confirm_frames < 1 ||
        s_.open_timeout_frames < 0)
      throw std::invalid_argument(
          "abcm::robot::OpeningMonitor: need drop <= open threshold, confirm_frames >= 1");
    if (!(s_.peak_drop >= Scalar(0)))
      throw std::invalid_argument("abcm::robot::OpeningMonitor: need peak_drop >= 0");
  }

  /// @brief Feeds the opening size of the next frame; returns the new state. A non-finite
  /// value (the opening was not measured) leaves the state and counters unchanged.
  OpeningState update(Scalar opening_size) {
    using std::isfinite;
    if (!isfinite(opening_size)) return state_;
    ++frames_;
    if (opening_size > peak_) peak_ = opening_size;
    switch (state_) {
      case OpeningState::Closed:
        above_ = opening_size > s_.open_threshold ? above_ + 1 : 0;
        below_ = s_.peak_drop > Scalar(0) && opening_size < peak_ - s_.peak_drop ? below_ + 1 : 0;
        if (below_ >= s_.confirm_frames) {
          state_ = OpeningState::Failed;
        } else if (above_ >= s_.confirm_frames) {
          state_ = OpeningState::Open;
          below_ = 0;
        } else if (s_.open_timeout_frames > 0 && frames_ >= s_.open_timeout_frames) {
          state_ = OpeningState::Failed;
        }
        break;
      case OpeningState::Open:
        below_ = opening_size < s_.drop_threshold ? below_ + 1 : 0;
        if (below_ >= s_.confirm_frames) state_ = OpeningState::Failed;
        break;
      case OpeningState::Failed:
        break;
    }
    return state_;
  }

  /// Starts over (after a new grasp): state Closed, counters and peak cleared.
  void reset() {
    state_ = OpeningState::Closed;
    above_ = below_ = frames_ = 0;
    peak_ = Scalar(0);
  }

  /// Current state.
  OpeningState state() const { return state_; }
  /// Largest S seen since the last reset().
  Scalar peak() const { return peak_; }
  /// Frames fed since the last reset().
  int frames() const { return frames_; }
  /// The settings.
  const OpeningMonitorSettings<Scalar>& settings() const { return s_; }

 private:
  OpeningMonitorSettings<Scalar> s_;
  OpeningState state_ = OpeningState::Closed;
  int above_ = 0, below_ = 0, frames_ = 0;
  Scalar peak_ = Scalar(0);
};

}  // namespace abcm::robot
