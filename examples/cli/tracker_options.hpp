// SPDX-License-Identifier: BSD-3-Clause
/// @file tracker_options.hpp
/// @brief `abcm track`'s `--tracker-*` options: the tracker's settings
/// (perception::TrackerSettings) on the command line or in a settings file
/// (settings_file.hpp). An option not given leaves the library's default.
#pragma once

#include <abcm/perception/tracker.hpp>
#include <functional>
#include <string>
#include <vector>

#include "args.hpp"

namespace abcm::cli {

/// The changes of the tracker settings given on the command line, applied in order.
using TrackerEdits = std::vector<std::function<void(perception::TrackerSettings<double>&)>>;

namespace detail {

/// Declares `--tracker-<name> VALUE` for the settings member `field` (a number, or a bool
/// written true|false), checked against [lo, hi] for numbers; `--help` shows the default.
template <class T>
void tracker_option(Options& p, TrackerEdits& edits, const std::string& name,
                    T perception::TrackerSettings<double>::*field, const std::string& help,
                    double lo = 0, double hi = 0) {
  const std::string option = "--tracker-" + name;
  const perception::TrackerSettings<double> defaults;
  std::string shown;
  if constexpr (std::is_same_v<T, bool>)
    shown = defaults.*field ? "true" : "false";
  else
    shown = Options::format_number(defaults.*field);
  p.value(
      option,
      [&edits, option, field, lo, hi](const std::string& text) {
        T v{};
        if constexpr (std::is_same_v<T, bool>) {
          require_one_of(option, text, {"true", "false"});
          v = text == "true";
        } else {
          v = parse_number<T>(option, text);
          require(double(v) >= lo && double(v) <= hi, option + " must be in [" +
                                                          Options::format_number(lo) + ", " +
                                                          Options::format_number(hi) + "]");
        }
        edits.push_back([field, v](perception::TrackerSettings<double>& s) { s.*field = v; });
      },
      help,
      std::is_same_v<T, bool> ? "BOOL"
      : std::is_integral_v<T> ? "INT"
                              : "NUMBER");
  p.shown_default(option, shown).group(option, "Tracker settings");
}

}  // namespace detail

/// @brief Declares the `--tracker-*` options on `p`; given ones are appended to `edits`.
inline void declare_tracker_options(Options& p, TrackerEdits& edits) {
  using S = perception::TrackerSettings<double>;
  using detail::tracker_option;
  tracker_option(p, edits, "range", &S::range,
                 "edge points farther than this from every model point are ignored (m)", 1e-3, 1.0);
  tracker_option(p, edits, "visibility-margin", &S::visibility_margin,
                 "a model point this close (m) to the observed depth on its ray is visible", 0.0,
                 1.0);
  tracker_option(p, edits, "hidden-points-ignore-edges", &S::hidden_points_ignore_edges,
                 "hidden model points take no part in the Voronoi step");
  tracker_option(p, edits, "foreign-edge-margin", &S::foreign_edge_margin,
                 "ignore edge pixels this close (pixels) to the hand mask (-1: use all)", -1, 100);
  tracker_option(p, edits, "icp", &S::use_icp, "run the reverse ICP step");
  tracker_option(p, edits, "icp-min-improvement", &S::icp_min_improvement,
                 "keep an ICP motion only if it brings the RMS edge distance to this fraction", 0.0,
                 1.0);
  tracker_option(p, edits, "icp-max-rotation", &S::icp_max_rotation,
                 "largest ICP rotation in one frame (rad)", 0.0, 3.1416);
  tracker_option(p, edits, "voronoi", &S::use_voronoi, "run the Voronoi step");
  tracker_option(p, edits, "voronoi-gain", &S::voronoi_gain, "Voronoi step gain", 0.0, 1.0);
  tracker_option(p, edits, "voronoi-shell", &S::voronoi_shell,
                 "only edge points this close (m) to a region's nearest one pull its model point "
                 "(0: the whole region)",
                 0.0, 1.0);
  tracker_option(p, edits, "free-space-margin", &S::free_space_margin,
                 "free-space step: seen-through margin (m; 0: off)", 0.0, 1.0);
  tracker_option(p, edits, "free-space-gain", &S::free_space_gain,
                 "free-space step: fraction of the way to the surface", 0.0, 1.0);
  tracker_option(p, edits, "free-space-window", &S::free_space_window,
                 "free-space step: half width of the window checked (pixels)", 0, 50);
  tracker_option(p, edits, "prediction", &S::prediction,
                 "constant-velocity prediction factor (0: off)", 0.0, 2.0);
  tracker_option(p, edits, "min-in-view", &S::min_in_view_fraction,
                 "a camera gives no edges to an opening with fewer than this fraction of its "
                 "points in its image (0: off)",
                 0.0, 1.0);
  tracker_option(p, edits, "min-edge-points", &S::min_edge_points,
                 "fewer edge points: the opening is not moved by vision", 0, 100000);
  tracker_option(p, edits, "max-edge-points", &S::max_edge_points,
                 "more edge points: a regular subsample is used", 1, 1000000);
  tracker_option(p, edits, "occlusion-margin", &S::occlusion_margin,
                 "an object this much closer (m) than a model point occludes it", 0.0, 1.0);
  tracker_option(p, edits, "occlusion-min-points", &S::occlusion_min_points,
                 "occluded opening: at least this many occluded points...", 0, 100000);
  tracker_option(p, edits, "occlusion-min-fraction", &S::occlusion_min_fraction,
                 "...and at least this fraction of its points", 0.0, 1.0);
  tracker_option(p, edits, "grasp-trust-length", &S::grasp_trust_length,
                 "grasp trust length near held points (m; 0: off)", 0.0, 10.0);
  tracker_option(p, edits, "table-support", &S::table_support,
                 "put model points below the table plane back onto it");
  tracker_option(p, edits, "table-contact", &S::table_contact,
                 "points this close (m) to the table rest on it: vision moves them only along it "
                 "(0: off)",
                 0.0, 1.0);
  tracker_option(p, edits, "empty-grasp-frames", &S::empty_grasp_frames,
                 "let go of a grasp whose points the camera sees through this many frames (0: off)",
                 0, 1000);
}

/// The edits as one TrackOptions::tune / RecordingOptions::tune function (empty: none).
inline std::function<void(perception::TrackerSettings<double>&)> tracker_tune(
    const TrackerEdits& edits) {
  if (edits.empty()) return {};
  return [edits](perception::TrackerSettings<double>& s) {
    for (const auto& edit : edits)
      edit(s);
  };
}

}  // namespace abcm::cli
