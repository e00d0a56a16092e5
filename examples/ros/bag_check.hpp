// SPDX-License-Identifier: BSD-3-Clause
/// @file bag_check.hpp
/// @brief The measurements of abcm_bag_check (docs/ros.md "Loopback test"): the tracked
/// openings a node published, matched by name against the true loops of the same stamp, and
/// the summary against `abcm track`'s metrics.json of the same frames.
#pragma once

#include <sensor_msgs/PointCloud2.h>
#include <visualization_msgs/MarkerArray.h>

#include <abcm/core/geometry/polygon.hpp>
#include <abcm/core/geometry/writhe.hpp>
#include <abcm/io/json.hpp>
#include <abcm/perception/metrics.hpp>
#include <algorithm>
#include <cmath>
#include <cstring>
#include <stdexcept>
#include <string>
#include <vector>

#include "markers.hpp"

namespace abcm::ros_node {

/// The boundary error (mm) and S of every opening of one frame, in the truth's order.
struct CheckedFrame {
  int frame = 0;                   ///< frame index in the bag (0 = its first frame)
  std::vector<std::string> names;  ///< opening names
  std::vector<double> error_mm;    ///< perception::boundary_error, mm
  std::vector<double> s, s_true;   ///< relative opening size (Eq. 26) of model and truth
  double latency_ms = 0;           ///< from publishing the cloud to receiving the openings
  double state_diff = 0;           ///< check_state() of the frame's state message
};

/// @brief Compares the opening markers of `tracked` with those of `truth` (same names, any
/// order): one CheckedFrame.
/// @throws std::invalid_argument when an opening of the truth has no tracked marker.
inline CheckedFrame check_frame(const visualization_msgs::MarkerArray& tracked,
                                const visualization_msgs::MarkerArray& truth, int frame) {
  CheckedFrame c;
  c.frame = frame;
  for (const auto& t : truth.markers) {
    if (t.ns != kOpeningsNs) continue;
    const visualization_msgs::Marker* m = nullptr;
    for (const auto& candidate : tracked.markers)
      if (candidate.ns == kOpeningsNs && candidate.text == t.text) m = &candidate;
    if (!m)
      throw std::invalid_argument("frame " + std::to_string(frame) + ": no tracked opening '" +
                                  t.text + "'");
    const Points3<double> P = loop_of(*m), T = loop_of(t);
    c.names.push_back(t.text);
    c.error_mm.push_back(1000.0 * perception::boundary_error(P, T));
    c.s.push_back(relative_opening_size(P));
    c.s_true.push_back(relative_opening_size(T));
  }
  return c;
}

/// @brief Checks a node's state message against its opening markers of the same stamp: one
/// state point per opening marker (point k = marker id k), the fields of init_state(), S and
/// writhe those of the marker's loop, the centre its mean, the flags 0 or 1. Returns the
/// largest difference of S, writhe and centre (m) found: float rounding, when all is well.
/// @throws std::invalid_argument for a state of another layout or size, or a flag not 0 / 1.
inline double check_state(const sensor_msgs::PointCloud2& state,
                          const visualization_msgs::MarkerArray& tracked) {
  std::size_t openings = 0;
  for (const auto& m : tracked.markers)
    openings += m.ns == kOpeningsNs ? 1 : 0;
  if (state.width != openings || state.height != 1 ||
      state.fields.size() != std::size_t(kStateValues))
    throw std::invalid_argument("state cloud of " + std::to_string(state.width) + " x " +
                                std::to_string(state.height) + " points for " +
                                std::to_string(openings) + " openings");
  for (int f = 3; f < kStateValues; ++f)
    if (state.fields[std::size_t(f)].name != kStateFields[f - 3])
      throw std::invalid_argument("state field " + std::to_string(f) + " is '" +
                                  state.fields[std::size_t(f)].name + "', expected '" +
                                  kStateFields[f - 3] + "'");
  double worst = 0;
  for (const auto& m : tracked.markers) {
    if (m.ns != kOpeningsNs) continue;
    const OpeningState st = state_of(state, std::size_t(m.id));
    const Points3<double> P = loop_of(m);
    worst =
        std::max({worst, std::abs(st.s - relative_opening_size(P)), std::abs(st.writhe - writhe(P)),
                  (st.centre - P.rowwise().mean()).cwiseAbs().maxCoeff()});
    float flags[2];
    std::memcpy(flags, state.data.data() + std::size_t(m.id) * state.point_step + 20, 8);
    for (float v : flags)
      if (v != 0.f && v != 1.f)
        throw std::invalid_argument("state flag (occluded, lost) of opening " +
                                    std::to_string(m.id) + " is " + std::to_string(v));
  }
  return worst;
}

/// Summary of a checked run.
struct CheckSummary {
  int frames = 0;             ///< frames checked
  double error_mean = 0;      ///< mean boundary error over all openings and frames, mm
  double s_error_mean = 0;    ///< mean |S - S_true|
  double reference_mean = 0;  ///< the reference's boundary_error_mm_mean (NaN: none)
  double max_frame_diff = 0;  ///< largest |error - reference error| of one opening-frame, mm
  double state_diff = 0;      ///< largest CheckedFrame::state_diff
};

/// @brief Summarises `frames`; with `reference` (an `abcm track --out metrics.json` of the same
/// scenario and frames: its frame f is bag frame f), the reference's mean and the largest
/// per-opening-frame difference.
/// @throws std::invalid_argument when a checked frame is not in the reference.
inline CheckSummary summarise_check(const std::vector<CheckedFrame>& frames,
                                    const io::Json* reference) {
  CheckSummary s;
  s.frames = int(frames.size());
  s.reference_mean = std::nan("");
  int samples = 0;
  for (const auto& f : frames) {
    s.state_diff = std::max(s.state_diff, f.state_diff);
    for (std::size_t k = 0; k < f.error_mm.size(); ++k) {
      s.error_mean += f.error_mm[k];
      s.s_error_mean += std::abs(f.s[k] - f.s_true[k]);
      ++samples;
    }
  }
  if (samples) {
    s.error_mean /= samples;
    s.s_error_mean /= samples;
  }
  if (!reference) return s;
  s.reference_mean = reference->at("summary").at("boundary_error_mm_mean").as_number();
  const io::Json& rf = reference->at("frames");
  for (const auto& f : frames) {
    const io::Json* match = nullptr;
    for (std::size_t i = 0; i < rf.size(); ++i)
      if (rf.at(i).at("frame").as_int() == f.frame) match = &rf.at(i);
    if (!match)
      throw std::invalid_argument("the reference has no frame " + std::to_string(f.frame));
    const io::Json& ops = match->at("openings");
    for (std::size_t k = 0; k < f.names.size(); ++k) {
      std::size_t j = 0;
      while (j < ops.size() && ops.at(j).at("name").as_string() != f.names[k])
        ++j;
      if (j == ops.size())
        throw std::invalid_argument("the reference's frame " + std::to_string(f.frame) +
                                    " has no opening '" + f.names[k] + "'");
      s.max_frame_diff =
          std::max(s.max_frame_diff,
                   std::abs(ops.at(j).at("boundary_error_mm").as_number() - f.error_mm[k]));
    }
  }
  return s;
}

}  // namespace abcm::ros_node
