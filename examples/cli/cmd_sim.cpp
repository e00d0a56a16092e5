// SPDX-License-Identifier: BSD-3-Clause
/// @file cmd_sim.cpp
/// @brief `abcm sim`: runs a simulated scenario and writes the sensor frames and ground truth.
///
/// Output (docs/simulation.md): DIR/camera.json, DIR/ground_truth.json and per frame
/// DIR/frame_NNNN/{color.png, depth.png (16-bit, millimetres), cloud.pcd, mask.png}. The world
/// options are those of `abcm track` (world_options.hpp): the same options, the same world.
/// `--rosbag out.bag` (when built with librosbag, ABCM_CLI_ROSBAG) writes the frames as a ROS1
/// bag too, or instead of the folder (sim_rosbag.hpp, docs/ros.md).
#include <cstdio>
#include <exception>
#include <memory>
#include <string>

#include "args.hpp"
#include "command.hpp"
#include "sim_recording.hpp"
#include "world_options.hpp"
#if ABCM_CLI_ROSBAG
#include "sim_rosbag.hpp"
#endif

namespace {

const char* kSimFooter =
    "writes DIR/camera.json, DIR/ground_truth.json, "
    "DIR/frame_NNNN/{color.png,depth.png,cloud.pcd,mask.png}\n"
    "(mask.png: 255 where the hand or an arm is, the tracker's foreign mask)\n";

/// What `abcm sim`'s options write to.
struct SimState {
  abcm::cli::TrackOptions opt;
  std::string out, rosbag, pcd = "binary";
  int frames = 90;
  SimState() {
    opt.category.clear();
    opt.scenario.clear();
  }
};

int run_sim(SimState& state) {
  abcm::cli::TrackOptions& opt = state.opt;
  const std::string &out = state.out, &rosbag = state.rosbag, &pcd = state.pcd;
  const int frames = state.frames;
  try {
    if (opt.category.empty() || opt.scenario.empty() || (out.empty() && rosbag.empty()))
      throw abcm::cli::UsageError("--garment, --scenario and --out or --rosbag are required");
#if !ABCM_CLI_ROSBAG
    if (!rosbag.empty())
      throw abcm::cli::UsageError(
          "--rosbag: this abcm was built without librosbag (Debian: librosbag-storage-dev, "
          "then re-run cmake)");
#endif
    abcm::cli::require(frames >= 1, "--frames must be >= 1");
    abcm::cli::check_world_options(opt);
    abcm::io::PcdEncoding encoding = abcm::io::PcdEncoding::binary;
    if (pcd == "ascii")
      encoding = abcm::io::PcdEncoding::ascii;
    else if (pcd == "binary_compressed")
      encoding = abcm::io::PcdEncoding::binary_compressed;
    else if (pcd != "binary")
      throw abcm::cli::UsageError("--pcd must be ascii, binary or binary_compressed");
    abcm::sim::Scenario<double> sim(opt.category, opt.scenario, opt.seed,
                                    abcm::cli::scenario_options(opt));
    std::unique_ptr<abcm::cli::RecordingWriter> folder;
    if (!out.empty())
      folder = std::make_unique<abcm::cli::RecordingWriter>(opt, sim, out, encoding);
#if ABCM_CLI_ROSBAG
    std::unique_ptr<abcm::cli::SimBagWriter> bag;
    if (!rosbag.empty()) bag = std::make_unique<abcm::cli::SimBagWriter>(rosbag, sim);
#endif
    abcm::cli::simulate_frames(sim, frames, [&](const abcm::sim::Frame<double>& frame) {
      const std::string dir = folder ? folder->write(frame) : std::string();
#if ABCM_CLI_ROSBAG
      if (bag) bag->write(frame);
#endif
      // the frame number of frame_NNNN and of `abcm track` (frame 0 is the first)
      std::printf("frame %4d (%d of %d)  t=%.3f s  %s%s", frame.index, frame.index + 1, frames,
                  double(frame.time), frame.truth.grasped ? "grasped" : "free",
                  frame.truth.flat ? ", flat" : "");
      for (const auto& o : frame.truth.openings)
        std::printf("  S(%s)=%.3f", o.name.c_str(), double(o.opening_size));
      std::printf("  -> %s\n", folder ? dir.c_str() : rosbag.c_str());
      std::fflush(stdout);
    });
    if (folder) {
      folder->finish();
      std::printf("wrote %d frames, camera.json and ground_truth.json to %s\n", frames,
                  out.c_str());
    }
#if ABCM_CLI_ROSBAG
    if (bag) {
      bag->close();
      std::printf("wrote %d frames to the bag %s\n", frames, rosbag.c_str());
    }
#endif
    return 0;
  } catch (const abcm::cli::UsageError&) {
    throw;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "abcm sim: %s\n", e.what());
    return abcm::cli::exit_code(e);
  }
}

abcm::cli::RunFn setup_sim(CLI::App& app) {
  auto state = std::make_shared<SimState>();
  abcm::cli::Options p(app);
  p.footer(kSimFooter);
  abcm::cli::declare_world_options(p, state->opt);
  p.value("--out", state->out, "output folder (created)");
  p.value("--rosbag", state->rosbag,
          "ROS1 bag of the frames: organized PointCloud2, CameraInfo, hand mask, true loops "
          "(MarkerArray), camera and hand tf (docs/ros.md)");
  p.value("--frames", state->frames, "number of frames, frame 0 included");
  p.value("--pcd", state->pcd, "ascii | binary | binary_compressed");
  return [state] { return run_sim(*state); };
}

const abcm::cli::Registration reg("sim", "simulate a garment scenario: RGB-D frames + ground truth",
                                  setup_sim);

}  // namespace
