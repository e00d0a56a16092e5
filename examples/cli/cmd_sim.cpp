// SPDX-License-Identifier: BSD-3-Clause
/// @file cmd_sim.cpp
/// @brief `abcm sim`: runs a simulated scenario and writes the sensor frames and ground truth.
///
/// Output (docs/simulation.md): DIR/camera.json, DIR/ground_truth.json and per frame
/// DIR/frame_NNNN/{color.png, depth.png (16-bit, millimetres), cloud.pcd, mask.png}. The world
/// options are those of `abcm track` (world_options.hpp): the same options, the same world.
#include <cstdio>
#include <exception>
#include <string>

#include "args.hpp"
#include "command.hpp"
#include "sim_recording.hpp"
#include "world_options.hpp"

namespace {

const std::string kSimUsage =
    std::string("usage: abcm sim --garment CATEGORY --scenario NAME --out DIR [options]\n") +
    abcm::cli::world_options_usage() +
    "  --out DIR     output folder (created)\n"
    "  --frames N    number of frames, frame 0 included (default 90)\n"
    "  --pcd         ascii | binary | binary_compressed (default binary)\n"
    "writes DIR/camera.json, DIR/ground_truth.json, "
    "DIR/frame_NNNN/{color.png,depth.png,cloud.pcd,mask.png}\n"
    "(mask.png: 255 where the hand or an arm is, the tracker's foreign mask)\n";

int run_sim(const std::vector<std::string>& args) {
  abcm::cli::TrackOptions opt;
  opt.category.clear();
  opt.scenario.clear();
  std::string out, pcd = "binary";
  int frames = 90;
  try {
    abcm::cli::ArgParser parser("abcm sim", kSimUsage);
    abcm::cli::declare_world_options(parser, opt);
    parser.value("--out", out).value("--frames", frames).value("--pcd", pcd);
    if (!parser.parse(args)) return 0;
    if (opt.category.empty() || opt.scenario.empty() || out.empty())
      throw abcm::cli::UsageError("--garment, --scenario and --out are required");
    abcm::cli::require(frames >= 1, "--frames must be >= 1");
    abcm::cli::check_world_options(opt);
    abcm::io::PcdEncoding encoding = abcm::io::PcdEncoding::binary;
    if (pcd == "ascii")
      encoding = abcm::io::PcdEncoding::ascii;
    else if (pcd == "binary_compressed")
      encoding = abcm::io::PcdEncoding::binary_compressed;
    else if (pcd != "binary")
      throw abcm::cli::UsageError("--pcd must be ascii, binary or binary_compressed");
    abcm::cli::write_sim_recording(
        opt, frames, out, encoding,
        [&](const abcm::sim::Frame<double>& frame, const std::string& dir) {
          // the frame number of frame_NNNN and of `abcm track` (frame 0 is the first)
          std::printf("frame %4d (%d of %d)  t=%.3f s  %s%s", frame.index, frame.index + 1, frames,
                      double(frame.time), frame.truth.grasped ? "grasped" : "free",
                      frame.truth.flat ? ", flat" : "");
          for (const auto& o : frame.truth.openings)
            std::printf("  S(%s)=%.3f", o.name.c_str(), double(o.opening_size));
          std::printf("  -> %s\n", dir.c_str());
          std::fflush(stdout);
        });
    std::printf("wrote %d frames, camera.json and ground_truth.json to %s\n", frames, out.c_str());
    return 0;
  } catch (const abcm::cli::UsageError&) {
    throw;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "abcm sim: %s\n", e.what());
    if (opt.category.empty() || opt.scenario.empty() || out.empty())
      std::fputs(kSimUsage.c_str(), stdout);
    return abcm::cli::exit_code(e);
  }
}

const abcm::cli::Registration reg("sim", "simulate a garment scenario: RGB-D frames + ground truth",
                                  run_sim);

}  // namespace
