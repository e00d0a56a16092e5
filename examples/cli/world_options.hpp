// SPDX-License-Identifier: BSD-3-Clause
/// @file world_options.hpp
/// @brief The command-line options of a simulated world, declared once for `abcm sim` and
/// `abcm track`: the same options on both give the same world (scenario_options()).
#pragma once

#include <string>

#include "args.hpp"
#include "track_session.hpp"

namespace abcm::cli {

/// @brief Declares the world options on `p`, stored in `opt` (checked by check_world_options()).
inline void declare_world_options(Options& p, TrackOptions& opt) {
  p.value("--garment", opt.category,
          "leg_warmer | pants | shorts | skirt | t_shirt | sweater | cap (required)");
  p.value("--scenario", opt.scenario, "flat | lift | cap | dress (required)");
  p.value("--seed", opt.seed, "random seed");
  p.value("--size", opt.size, "child | adult");
  p.value("--camera", opt.camera, "overhead | oblique");
  p.value("--background", opt.background, "black | multicolor | wood (floor boards)");
  p.value("--resolution", opt.resolution, "mesh edge length in m");
  p.flag("--no-noise", opt.noise, false, "exact depth and colour");
  p.flag("--hand", opt.show_hand, true, "render the manipulating hand and arm");
  p.flag("--no-hand", opt.show_hand, false, "do not render the hand and arm");
  p.flag("--slip", opt.slip, true, "dress: the grasp lets go (at --slip-frame)");
  p.value("--slip-frame", opt.slip_frame, "dress with --slip: the frame the grasp lets go");
  p.flag("--crossing-arm", opt.crossing_arm, true, "an extra arm crosses the view");
  for (const char* name :
       {"--garment", "--scenario", "--seed", "--size", "--camera", "--background", "--resolution",
        "--no-noise", "--hand", "--no-hand", "--slip", "--slip-frame", "--crossing-arm"})
    p.group(name, "World (the same options as abcm sim/track: the same world)");
}

/// @brief Checks the world options (size, camera, background, resolution).
/// @throws UsageError naming the bad option.
inline void check_world_options(const TrackOptions& opt) {
  require_one_of("--garment", opt.category, sim::garment_categories());
  require_one_of("--scenario", opt.scenario, sim::scenario_names());
  require_one_of("--size", opt.size, {"child", "adult"});
  require(opt.resolution > 0.002 && opt.resolution < 0.2, "--resolution must be in (0.002, 0.2) m");
  require(opt.slip_frame >= 1, "--slip-frame must be >= 1");
  scenario_options(opt);  // camera and background
}

}  // namespace abcm::cli
