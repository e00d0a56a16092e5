// SPDX-License-Identifier: BSD-3-Clause
/// @file sim_recording.hpp
/// @brief Writes a simulated recording (`abcm sim`): camera.json, ground_truth.json and per
/// frame colour, depth, organized cloud and the mask of the hand's pixels (docs/simulation.md).
#pragma once

#include <abcm/io.hpp>
#include <abcm/sim.hpp>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <string>

#include "track_session.hpp"

namespace abcm::cli {

/// @brief The hand mask of a frame: 8-bit gray, 255 where the simulator drew the hand or an
/// arm (sim::kLabelHand), 0 elsewhere: what a robot knows of its own arm (kinematics) or a
/// skin segmentation gives. `abcm track --clouds` reads it as the tracker's foreign mask.
inline io::Image8 hand_mask(const sim::LabelImage& label) {
  io::Image8 m(label.width, label.height, 1, 0);
  for (std::size_t i = 0; i < m.data.size(); ++i)
    m.data[i] = label.data[i * std::size_t(label.channels)] == sim::kLabelHand ? 255 : 0;
  return m;
}

/// Called after each written frame with the frame and its folder.
using RecordingCallback = std::function<void(const sim::Frame<double>&, const std::string&)>;

/// @brief Simulates `frames` frames (frame 0 and frames - 1 steps) of the world of `opt`
/// (scenario_options(): the world `abcm track` simulates with the same options) and writes
/// DIR/camera.json, DIR/ground_truth.json and DIR/frame_NNNN/{color.png, depth.png,
/// cloud.pcd, mask.png}.
inline void write_sim_recording(const TrackOptions& opt, int frames, const std::string& out,
                                io::PcdEncoding encoding = io::PcdEncoding::binary,
                                const RecordingCallback& on_frame = {}) {
  const sim::ScenarioOptions<double> so = scenario_options(opt);
  sim::Scenario<double> sim(opt.category, opt.scenario, opt.seed, so);
  std::filesystem::create_directories(out);
  io::write_json(out + "/camera.json", sim::camera_to_json(sim.camera(), &so.noise));
  io::Json truth = io::Json::object();
  truth.set("format", "abcm-sim-ground-truth");
  truth.set("format_version", sim::kTruthFormatVersion);
  truth.set("category", opt.category);
  truth.set("size", opt.size);
  truth.set("scenario", opt.scenario);
  truth.set("seed", static_cast<double>(opt.seed));
  truth.set("background", opt.background);
  truth.set("camera", opt.camera);
  truth.set("show_hand", opt.show_hand);
  truth.set("frame_rate", so.frame_rate);
  truth.set("entry_opening", sim.garment_template().entry_opening);
  truth.set("frame_layout", "frame_%04d/{color.png,depth.png,cloud.pcd,mask.png}");
  io::Json all = io::Json::array();
  sim::Frame<double> frame;
  for (int f = 0; f < frames; ++f) {
    if (f > 0) sim.advance();
    sim.render(frame);
    char name[32];
    std::snprintf(name, sizeof(name), "frame_%04d", f);
    const std::string dir = out + "/" + name;
    std::filesystem::create_directories(dir);
    io::write_png(dir + "/color.png", frame.color);
    io::write_depth_png(dir + "/depth.png", frame.depth);
    io::write_pcd(dir + "/cloud.pcd", frame.cloud, encoding);
    io::write_png(dir + "/mask.png", hand_mask(frame.label));
    io::Json fj = sim::frame_truth_to_json(frame.truth);
    fj.set("directory", std::string(name));
    all.push_back(fj);
    if (on_frame) on_frame(frame, dir);
  }
  truth.set("frames", all);
  io::write_json(out + "/ground_truth.json", truth, 1);
}

}  // namespace abcm::cli
