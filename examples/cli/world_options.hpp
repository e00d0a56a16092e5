// SPDX-License-Identifier: BSD-3-Clause
/// @file world_options.hpp
/// @brief The command-line options of a simulated world, declared once for `abcm sim` and
/// `abcm track`: the same options on both give the same world (scenario_options()).
#pragma once

#include <string>

#include "args.hpp"
#include "track_session.hpp"

namespace abcm::cli {

/// The usage lines of declare_world_options().
inline const char* world_options_usage() {
  return "  --garment     leg_warmer | pants | shorts | skirt | t_shirt | sweater | cap\n"
         "  --scenario    flat | lift | cap | dress\n"
         "  --seed S      random seed                       (default 1)\n"
         "  --size        child | adult                     (default child)\n"
         "  --camera      overhead | oblique                (default overhead)\n"
         "  --background  black | multicolor                (default black)\n"
         "  --resolution M  mesh edge length in m           (default 0.02)\n"
         "  --no-noise    exact depth and colour\n"
         "  --hand, --no-hand  render the manipulating hand and arm or not\n"
         "  --slip        dress: the grasp lets go (at --slip-frame, default 75)\n"
         "  --crossing-arm  an extra arm crosses the view\n";
}

/// @brief Declares the world options (world_options_usage()) on `p`, stored in `opt`.
inline void declare_world_options(ArgParser& p, TrackOptions& opt) {
  p.value("--garment", opt.category).value("--scenario", opt.scenario).value("--seed", opt.seed);
  p.value("--size", opt.size).value("--camera", opt.camera).value("--background", opt.background);
  p.value("--resolution", opt.resolution).flag("--no-noise", opt.noise, false);
  p.flag("--hand", opt.show_hand, true).flag("--no-hand", opt.show_hand, false);
  p.flag("--slip", opt.slip, true).value("--slip-frame", opt.slip_frame);
  p.flag("--crossing-arm", opt.crossing_arm, true);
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
