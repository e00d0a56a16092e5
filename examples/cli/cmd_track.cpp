// SPDX-License-Identifier: BSD-3-Clause
/// @file cmd_track.cpp
/// @brief `abcm track`: tracks a garment's openings through a simulated scenario (initialised
/// from ground truth, measured against it) or through a recorded sequence of organized clouds
/// (track_recording.hpp), optionally measured against the recording's ground truth.
#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <string>
#include <vector>

#include "args.hpp"
#include "command.hpp"
#include "track_recording.hpp"
#include "track_session.hpp"
#include "tracker_options.hpp"
#include "world_options.hpp"

namespace {

const char* kFooter =
    "abcm track --garment CATEGORY --scenario NAME [world options] ...: a simulated scenario,\n"
    "  initialised from and measured against its ground truth (--out metrics.json).\n"
    "abcm track --clouds DIR --model MODEL ...: a recording (--out result.json).\n"
    "--config CONFIG: constrained (default), unconstrained, no-entanglement, stretch,\n"
    "  stretch-no-entanglement.\n"
    "--clouds DIR: DIR/frame_NNNN/cloud.pcd (abcm sim, hand mask frame_NNNN/mask.png) or\n"
    "  DIR/*.pcd (mask NAME_mask.png). Camera intrinsics, pose and table plane from\n"
    "  --camera-json or DIR/camera.json; without one the table plane is estimated from the\n"
    "  first cloud. MODEL: model.json {\"category\", \"entry\", \"center\": [x,y,z],\n"
    "  \"openings\": [{\"name\", \"points\": [[x..],[y..],[z..]]}], \"branches\": [...],\n"
    "  optional \"frame\": \"camera\" (default) | \"table\", \"intrinsics\": {fx,fy,cx,cy}},\n"
    "  metres; or the output of abcm init --depth ... --out (camera frame); or an abcm sim\n"
    "  ground_truth.json (its frame 0, table frame; tracking starts at frame 1).\n"
    "--config-file FILE: these options from an INI or TOML file, one `key = value` a line,\n"
    "  the key an option without its dashes (frames = 60, tracker-range = 0.03, no-noise =\n"
    "  true), outside any section or under [track]; the command line wins\n"
    "  (docs/user-guide.md, \"Settings files\").\n";

/// Prints the summary of a run: overall, then per opening (item 6 of issue 11).
void print_summary(const abcm::cli::TrackSummary& summary, const std::vector<std::string>& names,
                   bool recovery) {
  std::printf(
      "summary: boundary error %.2f mm mean, %.2f mm max; S error %.3f; lost %d; %.2f "
      "ms/frame; entangled %.3f",
      summary.error_mean, summary.error_max, summary.s_error_mean, summary.lost_openings,
      summary.ms_per_frame, summary.entangled_fraction);
  if (recovery) std::printf("; recovery %d frames", summary.recovery_frames_max);
  std::printf("\n");
  for (std::size_t k = 0; k < names.size() && k < summary.opening_error_mean.size(); ++k) {
    std::printf(
        "  %s%s: boundary error %.2f mm mean; S error %.3f; %s; edge coverage %.2f (rim within "
        "1 cm of an edge)\n",
        names[k].c_str(), int(k) == summary.entry ? " (b_0)" : "", summary.opening_error_mean[k],
        summary.opening_s_error_mean[k], summary.opening_lost[k] ? "LOST" : "not lost",
        summary.opening_coverage_mean[k]);
    if (int(k) != summary.entry) continue;
    const auto& fr = summary.open_frames;
    const auto& st = summary.open_s_true;
    if (fr.empty()) {
      std::printf("    open decision (S > %.1f): never taken\n", abcm::cli::kOpenS);
      continue;
    }
    const int below = int(std::count_if(st.begin(), st.end(), [](double s) { return s < 0.45; }));
    std::printf(
        "    open decision (S > %.1f) in %zu frames, first at frame %d (true S %.3f); true S "
        "there %.3f-%.3f, %d frames with true S < 0.45\n",
        abcm::cli::kOpenS, fr.size(), fr.front(), st.front(),
        *std::min_element(st.begin(), st.end()), *std::max_element(st.begin(), st.end()), below);
    if (below == 0) continue;
    std::printf("    frames with true S < 0.45 (true S):");
    for (std::size_t i = 0; i < fr.size(); ++i)
      if (st[i] < 0.45) std::printf(" %d (%.2f)", fr[i], st[i]);
    std::printf("\n");
  }
  std::printf("  observable opening-frames (coverage >= %.1f): %d, boundary error %.2f mm mean\n",
              abcm::cli::kObservableCoverage, summary.observable_samples,
              summary.observable_error_mean);
}

/// Prints one frame's metrics.
void print_frame(const abcm::cli::FrameMetrics& fm, const std::vector<std::string>& names) {
  for (std::size_t k = 0; k < fm.openings.size(); ++k)
    std::printf(" %s %.1f mm S %.2f/%.2f%s", names[k].c_str(), fm.openings[k].error_mm,
                fm.openings[k].s, fm.openings[k].s_true,
                fm.openings[k].occluded ? " (occluded)" : "");
}

int track_clouds(const abcm::cli::RecordingOptions& ro, const std::string& out) {
  auto res = abcm::cli::run_recording(
      ro, [&](const abcm::cli::RecordedFrame& f, std::size_t n,
              const abcm::perception::FrameDiagnostics<double>& d,
              const abcm::cli::FrameMetrics* fm, const std::vector<std::string>& names) {
        std::printf("frame %d/%zu %s: %zu edge pixels, %.2f ms", f.index, n, f.cloud.c_str(),
                    d.edge_pixels, d.ms_total);
        if (fm) print_frame(*fm, names);
        std::printf("\n");
        std::fflush(stdout);
      });
  std::printf(
      "camera: %s; table plane (camera frame) n = (%.4f, %.4f, %.4f), %.4f m from the "
      "camera\n",
      res.camera_from_file ? "camera.json" : "estimated table plane", res.table.normal.x(),
      res.table.normal.y(), res.table.normal.z(), std::abs(res.table.normal.dot(res.table.point)));
  if (res.evaluated) print_summary(res.summary, res.names, false);
  if (!out.empty()) {
    abcm::io::write_json(out, res.output);
    std::printf("wrote %s\n", out.c_str());
  }
  return 0;
}

/// What `abcm track`'s options write to (alive from the declaration to the run).
struct TrackState {
  abcm::cli::TrackOptions opt;
  abcm::cli::RecordingOptions ro;
  std::string out;
  abcm::cli::TrackerEdits edits;  ///< --tracker-* options given
};

int run_track(TrackState& state, const abcm::cli::Options& parser) {
  abcm::cli::TrackOptions& opt = state.opt;
  abcm::cli::RecordingOptions& ro = state.ro;
  const std::string& out = state.out;
  try {
    abcm::cli::require(opt.points >= 3, "--points >= 3");
    abcm::cli::garment_parameters(opt.config);  // validates --config early
    opt.tune = ro.tune = abcm::cli::tracker_tune(state.edits);
    if (!ro.clouds.empty() || !ro.model.empty()) {
      abcm::cli::require(!ro.clouds.empty() && !ro.model.empty(),
                         "--clouds and --model go together");
      ro.config = opt.config;
      ro.points = opt.points;
      ro.cloth_prior = opt.cloth_prior;
      ro.seen_grasp = opt.seen_grasp;
      return track_clouds(ro, out);
    }
    abcm::cli::require(parser.given("--garment") && parser.given("--scenario"),
                       "--garment and --scenario are required");
    abcm::cli::require(opt.frames >= 1 && opt.occlusion >= 0 && opt.occlusion < 1,
                       "--frames >= 1, --occlusion in [0, 1)");
    abcm::cli::require(opt.cameras.empty() || !parser.given("--camera"),
                       "--camera or --cameras, not both");
    abcm::cli::require_one_of("--grasp", opt.grasp, {"known", "unknown"});
    abcm::cli::require(opt.grasp_settings.carry_length >= 0, "--grasp-carry >= 0");
    abcm::cli::require_one_of("--cloth-prior", opt.cloth_prior, {"auto", "on", "off"});
    abcm::cli::check_world_options(opt);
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
          print_frame(fm, names);
          std::printf("\n");
          std::fflush(stdout);
        });
    print_summary(summary, names, opt.occlusion > 0);
    if (!out.empty())
      abcm::io::write_json(out, abcm::cli::tracking_json(opt, metrics, summary, names));
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "abcm track: %s\n", e.what());
    return abcm::cli::exit_code(e);
  }
}

abcm::cli::RunFn setup_track(CLI::App& app) {
  auto state = std::make_shared<TrackState>();
  abcm::cli::TrackOptions& opt = state->opt;
  abcm::cli::RecordingOptions& ro = state->ro;
  abcm::cli::Options p(app);
  p.footer(kFooter);
  p.pass_unknown_to_main();  // --config-file FILE is read by the main app (settings_file.hpp)
  abcm::cli::declare_world_options(p, opt);
  p.value("--frames", opt.frames, "frames tracked after frame 0");
  p.value("--occlusion", opt.occlusion,
          "in every 10 frames the first 10 f put an occluder in front of the entry opening");
  p.value("--config", opt.config, "the garment model's configuration (below)");
  p.value("--points", opt.points, "points per opening");
  p.value("--cameras", opt.cameras,
          "several simulated Kinects at once, e.g. overhead,oblique (instead of --camera), "
          "their edges fused by the tracker");
  p.value("--grasp", opt.grasp,
          "known: the tracker is given the hand's pose (a robot's forward kinematics) and "
          "holds the model at the grasp; unknown: a human hand");
  p.value("--grasp-carry", opt.grasp_settings.carry_length,
          "with a known grasp, the cloth near the fingers moves with them, weighted "
          "exp(-d^2 / 2 L^2) (m; 0: off)");
  p.value("--cloth-prior", opt.cloth_prior,
          "auto (on when the template fits the model), on, off: a cloth of the garment's "
          "template, fitted to the model, held where the hand holds, predicts the rims each "
          "frame and is pulled toward the tracked model");
  p.flag("--no-seen-grasp", opt.seen_grasp, false,
         "with the grasp unknown: do not look for the hand in the mask (no grasp at all)");
  p.value("--out", state->out, "metrics.json (simulated) or result.json (recording)");
  p.value("--clouds", ro.clouds, "a recording: folder of organized PCD clouds (below)");
  p.value("--model", ro.model, "a recording: the model to start from (below)");
  p.value("--camera-json", ro.camera, "a recording: camera.json (default DIR/camera.json)");
  p.value("--truth", ro.truth,
          "a recording: ground truth (folder or ground_truth.json) to measure against");
  p.flag("--no-masks", ro.use_masks, false, "a recording: ignore its hand masks");
  abcm::cli::declare_tracker_options(p, state->edits);
  return [state, p] { return run_track(*state, p); };
}

const abcm::cli::Registration reg("track",
                                  "track a garment's openings (simulated scenario or PCD files)",
                                  setup_track);

}  // namespace
