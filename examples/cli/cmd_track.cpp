// SPDX-License-Identifier: BSD-3-Clause
/// @file cmd_track.cpp
/// @brief `abcm track`: tracks a garment's openings through a simulated scenario (initialised
/// from ground truth, measured against it) or through a recorded sequence of PCD files.
#include <abcm/io/pcd.hpp>
#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "args.hpp"
#include "command.hpp"
#include "track_session.hpp"

namespace {

const char* kUsage =
    "usage: abcm track --garment CATEGORY --scenario NAME [--seed S] [--frames N]\n"
    "                  [--occlusion FRACTION] [--config CONFIG] [--points N] [--no-noise]\n"
    "                  [--camera overhead|oblique | --cameras overhead,oblique]\n"
    "                  [--grasp known|unknown] [--grasp-carry METRES] [--no-hand]\n"
    "                  [--out metrics.json]\n"
    "       abcm track --clouds DIR --model model.json [--out result.json]\n"
    "CONFIG: constrained (default), unconstrained, no-entanglement, stretch,\n"
    "        stretch-no-entanglement. --occlusion f: in every 10 frames the first 10 f put an\n"
    "        occluder in front of the entry opening. --camera: the simulated Kinect, nearly\n"
    "        overhead (default) or 44 degrees from vertical like the real recordings.\n"
    "        --cameras: several simulated Kinects at once, their edges fused by the tracker.\n"
    "        --grasp known: the tracker is given the hand's pose (a robot's forward\n"
    "        kinematics) and holds the model at the grasp; unknown (default): a human hand.\n"
    "        --grasp-carry L: with a known grasp, the model's cloth near the fingers moves\n"
    "        with them, weighted exp(-d^2 / 2 L^2) (default 0: off).\n"
    "        --no-hand: do not render the hand and arm (rendered by default).\n"
    "        model.json: {\"category\", \"entry\",\n"
    "        \"center\": [x,y,z], \"openings\": [{\"name\", \"points\": [[x..],[y..],[z..]]}],\n"
    "        \"branches\": [[[x..],[y..],[z..]], ...], optional \"intrinsics\": {fx,fy,cx,cy}},\n"
    "        camera frame, metres.\n";

int track_clouds(const std::string& dir, const std::string& model_path, const std::string& out) {
  namespace fs = std::filesystem;
  using abcm::io::Json;
  const Json model = abcm::io::read_json(model_path);
  abcm::GarmentGeometry<double> g;
  const auto cat = abcm::garment_category_from_name(model.at("category").as_string());
  if (!cat) throw model.at("category").error("unknown garment category");
  g.category = *cat;
  g.entry = model.contains("entry") ? abcm::Index(model.at("entry").as_int()) : 0;
  g.center = abcm::io::json_to_matrix<double>(model.at("center"), 3, 1);
  for (const Json& o : model.at("openings").as_array())
    g.openings.push_back(
        {o.at("name").as_string(), abcm::io::json_to_matrix<double>(o.at("points"), 3, -1)});
  for (const Json& b : model.at("branches").as_array())
    g.branches.push_back(abcm::io::json_to_matrix<double>(b, 3, -1));
  abcm::Garment<double> garment(g);

  std::vector<fs::path> files;
  for (const auto& e : fs::directory_iterator(dir))
    if (e.path().extension() == ".pcd") files.push_back(e.path());
  std::sort(files.begin(), files.end());
  if (files.empty()) throw std::invalid_argument("no .pcd files in " + dir);

  abcm::perception::TrackerSettings<double> settings;
  bool have_k = false;
  if (model.contains("intrinsics")) {
    const Json& k = model.at("intrinsics");
    settings.intrinsics = {k.at("fx").as_number(), k.at("fy").as_number(), k.at("cx").as_number(),
                           k.at("cy").as_number()};
    have_k = true;
  }
  std::unique_ptr<abcm::perception::Tracker<double>> tracker;
  Json frames = Json::array();
  for (std::size_t f = 0; f < files.size(); ++f) {
    const auto cloud = abcm::io::read_pcd<double>(files[f].string());
    if (cloud.height <= 1) throw std::invalid_argument(files[f].string() + " is not organized");
    const auto view =
        abcm::perception::OrganizedCloud<double>::from_packed(cloud.xyz, cloud.width, cloud.height);
    if (!tracker) {
      if (!have_k) settings.intrinsics = abcm::perception::estimate_intrinsics(view);
      tracker = std::make_unique<abcm::perception::Tracker<double>>(settings);
    }
    const auto& d = tracker->track(garment, view);
    Json ops = Json::array();
    for (std::size_t k = 0; k < d.openings.size(); ++k) {
      const auto& o = d.openings[k];
      ops.push_back(Json::object(
          {{"name", garment.opening(abcm::Index(k)).name},
           {"edge_points", o.edge_points},
           {"occluded", o.occluded},
           {"icp_rms_mm", 1000 * o.icp_rms_after},
           {"s", abcm::relative_opening_size(garment.opening_points(abcm::Index(k)))},
           {"points", abcm::io::matrix_to_json(garment.opening_points(abcm::Index(k)))}}));
    }
    frames.push_back(Json::object({{"file", files[f].filename().string()},
                                   {"ms", d.ms_total},
                                   {"edge_pixels", double(d.edge_pixels)},
                                   {"constraint_violation", d.constraint_violation},
                                   {"openings", ops}}));
    std::printf("frame %zu/%zu %s: %zu edge pixels, %.2f ms\n", f + 1, files.size(),
                files[f].filename().string().c_str(), d.edge_pixels, d.ms_total);
  }
  if (!out.empty()) abcm::io::write_json(out, Json::object({{"frames", frames}}));
  return 0;
}

int run_track(const std::vector<std::string>& args) {
  abcm::cli::TrackOptions opt;
  std::string out, clouds, model;
  abcm::cli::ArgParser parser("abcm track", kUsage);
  parser.value("--garment", opt.category).value("--scenario", opt.scenario);
  parser.value("--seed", opt.seed).value("--frames", opt.frames);
  parser.value("--occlusion", opt.occlusion).value("--config", opt.config);
  parser.value("--points", opt.points).flag("--no-noise", opt.noise, false);
  std::string cameras;
  parser.value("--camera", opt.camera).value("--cameras", cameras).value("--grasp", opt.grasp);
  parser.flag("--no-hand", opt.show_hand, false).value("--grasp-carry", opt.grasp_carry);
  parser.value("--out", out).value("--clouds", clouds).value("--model", model);
  if (!parser.parse(args)) return 0;
  try {
    if (!clouds.empty() || !model.empty()) {
      abcm::cli::require(!clouds.empty() && !model.empty(), "--clouds and --model go together");
      return track_clouds(clouds, model, out);
    }
    if (!cameras.empty()) {
      abcm::cli::require(!parser.given("--camera"), "--camera or --cameras, not both");
      auto names = abcm::cli::camera_list(cameras);
      opt.camera = names.front();
      opt.more_cameras.assign(names.begin() + 1, names.end());
    }
    abcm::cli::require(parser.given("--garment") && parser.given("--scenario"),
                       "--garment and --scenario are required");
    abcm::cli::require(
        opt.frames >= 1 && opt.points >= 3 && opt.occlusion >= 0 && opt.occlusion < 1,
        "--frames >= 1, --points >= 3, --occlusion in [0, 1)");
    abcm::cli::require_one_of("--garment", opt.category, abcm::sim::garment_categories());
    abcm::cli::require_one_of("--scenario", opt.scenario, abcm::sim::scenario_names());
    abcm::cli::require_one_of("--grasp", opt.grasp, {"known", "unknown"});
    (void)abcm::cli::camera_from_name(opt.camera);  // validates --camera early
    abcm::cli::garment_parameters(opt.config);      // validates --config early
    std::vector<abcm::cli::FrameMetrics> metrics;
    std::vector<std::string> names;
    const auto summary = abcm::cli::run_tracking(
        opt, metrics,
        [&](const abcm::cli::FrameMetrics& fm, const abcm::Garment<double>& g,
            const abcm::sim::FrameTruth<double>&) {
          if (names.empty())
            for (const auto& o : g.openings())
              names.push_back(o.name);
          std::printf("frame %3d/%d  %.2f ms ", fm.frame, opt.frames, fm.ms);
          for (std::size_t k = 0; k < fm.openings.size(); ++k)
            std::printf(" %s %.1f mm S %.2f/%.2f%s", names[k].c_str(), fm.openings[k].error_mm,
                        fm.openings[k].s, fm.openings[k].s_true,
                        fm.openings[k].occluded ? " (occluded)" : "");
          std::printf("\n");
          std::fflush(stdout);
        });
    std::printf(
        "summary: boundary error %.2f mm mean, %.2f mm max; S error %.3f; lost %d; %.2f "
        "ms/frame; entangled %.3f",
        summary.error_mean, summary.error_max, summary.s_error_mean, summary.lost_openings,
        summary.ms_per_frame, summary.entangled_fraction);
    if (opt.occlusion > 0) std::printf("; recovery %d frames", summary.recovery_frames_max);
    std::printf("\n");
    for (std::size_t k = 0; k < names.size(); ++k)
      std::printf(
          "  %s: boundary error %.2f mm mean; edge coverage %.2f (rim within 1 cm of an "
          "edge)\n",
          names[k].c_str(), summary.opening_error_mean[k], summary.opening_coverage_mean[k]);
    std::printf("  observable opening-frames (coverage >= %.1f): %d, boundary error %.2f mm mean\n",
                abcm::cli::kObservableCoverage, summary.observable_samples,
                summary.observable_error_mean);
    if (!out.empty())
      abcm::io::write_json(out, abcm::cli::tracking_json(opt, metrics, summary, names));
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "abcm track: %s\n", e.what());
    return abcm::cli::exit_code(e);
  }
}

const abcm::cli::Registration reg("track",
                                  "track a garment's openings (simulated scenario or PCD files)",
                                  run_track);

}  // namespace
