// SPDX-License-Identifier: BSD-3-Clause
/// @file cmd_sim.cpp
/// @brief `abcm sim`: runs a simulated scenario and writes the sensor frames and ground truth.
///
/// Output (docs/simulation.md): DIR/camera.json, DIR/ground_truth.json and per frame
/// DIR/frame_NNNN/{color.png, depth.png (16-bit, millimetres), cloud.pcd}.
#include <abcm/io.hpp>
#include <abcm/sim.hpp>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <string>

#include "args.hpp"
#include "command.hpp"

namespace {

const char* kSimUsage =
    "usage: abcm sim --garment CATEGORY --scenario NAME --out DIR [options]\n"
    "  --garment     leg_warmer | pants | shorts | skirt | t_shirt | sweater | cap\n"
    "  --scenario    flat | lift | cap | dress\n"
    "  --out DIR     output folder (created)\n"
    "  --background  black | multicolor        (default black)\n"
    "  --seed S      random seed               (default 1)\n"
    "  --frames N    number of frames          (default 90)\n"
    "  --size        child | adult             (default child)\n"
    "  --resolution M  mesh edge length in m   (default 0.02)\n"
    "  --pcd         ascii | binary | binary_compressed (default binary)\n"
    "  --no-noise    exact depth and colour\n"
    "  --slip        dress: the grasp lets go (at --slip-frame, default 75)\n"
    "  --crossing-arm  an extra arm crosses the view\n"
    "writes DIR/camera.json, DIR/ground_truth.json, "
    "DIR/frame_NNNN/{color.png,depth.png,cloud.pcd}\n";

int run_sim(const std::vector<std::string>& args) {
  std::string garment, scenario, out, background = "black", size = "child", pcd = "binary";
  std::uint64_t seed = 1;
  int frames = 90;
  abcm::sim::ScenarioOptions<double> opt;
  try {
    abcm::cli::ArgParser parser("abcm sim", kSimUsage);
    parser.value("--garment", garment).value("--scenario", scenario).value("--out", out);
    parser.value("--background", background).value("--seed", seed).value("--frames", frames);
    parser.value("--size", size).value("--resolution", opt.mesh.resolution).value("--pcd", pcd);
    parser.flag("--no-noise", opt.noise.enabled, false).flag("--slip", opt.slip, true);
    parser.value("--slip-frame", opt.slip_frame).flag("--crossing-arm", opt.crossing_arm, true);
    if (!parser.parse(args)) return 0;
    abcm::cli::require(!garment.empty() && !scenario.empty() && !out.empty(),
                       "--garment, --scenario and --out are required");
    abcm::cli::require(frames >= 1, "--frames must be >= 1");
    abcm::cli::require_one_of("--garment", garment, abcm::sim::garment_categories());
    abcm::cli::require_one_of("--scenario", scenario, abcm::sim::scenario_names());
    abcm::cli::require_one_of("--size", size, {"child", "adult"});
    if (background == "black")
      opt.background = abcm::sim::Background::Black;
    else if (background == "multicolor")
      opt.background = abcm::sim::Background::Multicolor;
    else
      throw abcm::cli::UsageError("--background must be black or multicolor");
    abcm::io::PcdEncoding encoding = abcm::io::PcdEncoding::binary;
    if (pcd == "ascii")
      encoding = abcm::io::PcdEncoding::ascii;
    else if (pcd == "binary_compressed")
      encoding = abcm::io::PcdEncoding::binary_compressed;
    else if (pcd != "binary")
      throw abcm::cli::UsageError("--pcd must be ascii, binary or binary_compressed");
    opt.size = size;

    abcm::sim::Scenario<double> sim(garment, scenario, seed, opt);
    std::filesystem::create_directories(out);
    abcm::io::write_json(out + "/camera.json", abcm::sim::camera_to_json(sim.camera(), &opt.noise));
    abcm::io::Json truth = abcm::io::Json::object();
    truth.set("format", "abcm-sim-ground-truth");
    truth.set("format_version", abcm::sim::kTruthFormatVersion);
    truth.set("category", garment);
    truth.set("size", size);
    truth.set("scenario", scenario);
    truth.set("seed", static_cast<double>(seed));
    truth.set("background", background);
    truth.set("frame_rate", opt.frame_rate);
    truth.set("entry_opening", sim.garment_template().entry_opening);
    truth.set("frame_layout", "frame_%04d/{color.png,depth.png,cloud.pcd}");
    abcm::io::Json all = abcm::io::Json::array();
    abcm::sim::Frame<double> frame;
    for (int f = 0; f < frames; ++f) {
      if (f > 0) sim.advance();
      sim.render(frame);
      char name[32];
      std::snprintf(name, sizeof(name), "frame_%04d", f);
      const std::string dir = out + "/" + name;
      std::filesystem::create_directories(dir);
      abcm::io::write_png(dir + "/color.png", frame.color);
      abcm::io::write_depth_png(dir + "/depth.png", frame.depth);
      abcm::io::write_pcd(dir + "/cloud.pcd", frame.cloud, encoding);
      abcm::io::Json fj = abcm::sim::frame_truth_to_json(frame.truth);
      fj.set("directory", std::string(name));
      all.push_back(fj);
      std::printf("frame %4d/%d  t=%.3f s  %s%s", f + 1, frames, double(frame.time),
                  frame.truth.grasped ? "grasped" : "free", frame.truth.flat ? ", flat" : "");
      for (const auto& o : frame.truth.openings)
        std::printf("  S(%s)=%.3f", o.name.c_str(), double(o.opening_size));
      std::printf("  -> %s\n", dir.c_str());
      std::fflush(stdout);
    }
    truth.set("frames", all);
    abcm::io::write_json(out + "/ground_truth.json", truth, 1);
    std::printf("wrote %d frames, camera.json and ground_truth.json to %s\n", frames, out.c_str());
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "abcm sim: %s\n", e.what());
    if (garment.empty() || scenario.empty() || out.empty()) std::fputs(kSimUsage, stdout);
    return abcm::cli::exit_code(e);
  }
}

const abcm::cli::Registration reg("sim", "simulate a garment scenario: RGB-D frames + ground truth",
                                  run_sim);

}  // namespace
