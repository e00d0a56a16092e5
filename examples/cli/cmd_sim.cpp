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

const std::string kSimUsage =
    std::string(
        "usage: abcm sim --garment CATEGORY --scenario NAME --out DIR and/or --rosbag FILE "
        "[options]\n") +
    abcm::cli::world_options_usage() +
    "  --out DIR     output folder (created)\n"
    "  --rosbag FILE ROS1 bag of the frames: organized PointCloud2, CameraInfo, hand mask,\n"
    "                true loops (MarkerArray), camera and hand tf (docs/ros.md)\n"
    "  --frames N    number of frames, frame 0 included (default 90)\n"
    "  --pcd         ascii | binary | binary_compressed (default binary)\n"
    "writes DIR/camera.json, DIR/ground_truth.json, "
    "DIR/frame_NNNN/{color.png,depth.png,cloud.pcd,mask.png}\n"
    "(mask.png: 255 where the hand or an arm is, the tracker's foreign mask)\n";

int run_sim(const std::vector<std::string>& args) {
  abcm::cli::TrackOptions opt;
  opt.category.clear();
  opt.scenario.clear();
  std::string out, rosbag, pcd = "binary";
  int frames = 90;
  try {
    abcm::cli::ArgParser parser("abcm sim", kSimUsage);
    abcm::cli::declare_world_options(parser, opt);
    parser.value("--out", out).value("--frames", frames).value("--pcd", pcd);
    parser.value("--rosbag", rosbag);
    if (!parser.parse(args)) return 0;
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
    if (opt.category.empty() || opt.scenario.empty() || (out.empty() && rosbag.empty()))
      std::fputs(kSimUsage.c_str(), stdout);
    return abcm::cli::exit_code(e);
  }
}

const abcm::cli::Registration reg("sim", "simulate a garment scenario: RGB-D frames + ground truth",
                                  run_sim);

}  // namespace
