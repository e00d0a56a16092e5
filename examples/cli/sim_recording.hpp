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

/// @brief Writes a simulated recording frame by frame into DIR: DIR/camera.json when opened,
/// DIR/frame_NNNN/{color.png, depth.png, cloud.pcd, mask.png} per frame and
/// DIR/ground_truth.json at finish().
class RecordingWriter {
 public:
  /// @brief Creates `out` and writes camera.json for the scenario `sim` built from `opt`.
  RecordingWriter(const TrackOptions& opt, const sim::Scenario<double>& sim, std::string out,
                  io::PcdEncoding encoding = io::PcdEncoding::binary)
      : out_(std::move(out)), encoding_(encoding) {
    const sim::ScenarioOptions<double> so = scenario_options(opt);
    std::filesystem::create_directories(out_);
    io::write_json(out_ + "/camera.json", sim::camera_to_json(sim.camera(), &so.noise));
    truth_.set("format", "abcm-sim-ground-truth");
    truth_.set("format_version", sim::kTruthFormatVersion);
    truth_.set("category", opt.category);
    truth_.set("size", opt.size);
    truth_.set("scenario", opt.scenario);
    truth_.set("seed", static_cast<double>(opt.seed));
    truth_.set("background", opt.background);
    truth_.set("camera", opt.camera);
    truth_.set("show_hand", opt.show_hand);
    truth_.set("frame_rate", so.frame_rate);
    truth_.set("entry_opening", sim.garment_template().entry_opening);
    truth_.set("frame_layout", "frame_%04d/{color.png,depth.png,cloud.pcd,mask.png}");
  }

  /// @brief Writes one frame's files; returns its folder DIR/frame_NNNN.
  std::string write(const sim::Frame<double>& frame) {
    char name[32];
    std::snprintf(name, sizeof(name), "frame_%04d", frame.index);
    const std::string dir = out_ + "/" + name;
    std::filesystem::create_directories(dir);
    io::write_png(dir + "/color.png", frame.color);
    io::write_depth_png(dir + "/depth.png", frame.depth);
    io::write_pcd(dir + "/cloud.pcd", frame.cloud, encoding_);
    io::write_png(dir + "/mask.png", hand_mask(frame.label));
    io::Json fj = sim::frame_truth_to_json(frame.truth);
    fj.set("directory", std::string(name));
    frames_.push_back(fj);
    return dir;
  }

  /// Writes DIR/ground_truth.json with the frames written so far.
  void finish() {
    truth_.set("frames", frames_);
    io::write_json(out_ + "/ground_truth.json", truth_, 1);
  }

 private:
  std::string out_;
  io::PcdEncoding encoding_;
  io::Json truth_ = io::Json::object();
  io::Json frames_ = io::Json::array();
};

/// @brief Renders frame 0 of `sim` and `frames` - 1 steps after it, calling `on_frame` with
/// each (the frame is reused: copy what must outlive the call).
inline void simulate_frames(sim::Scenario<double>& sim, int frames,
                            const std::function<void(const sim::Frame<double>&)>& on_frame) {
  sim::Frame<double> frame;
  for (int f = 0; f < frames; ++f) {
    if (f > 0) sim.advance();
    sim.render(frame);
    on_frame(frame);
  }
}

/// @brief Simulates `frames` frames (frame 0 and frames - 1 steps) of the world of `opt`
/// (scenario_options(): the world `abcm track` simulates with the same options) and writes
/// them with a RecordingWriter into `out`.
inline void write_sim_recording(const TrackOptions& opt, int frames, const std::string& out,
                                io::PcdEncoding encoding = io::PcdEncoding::binary,
                                const RecordingCallback& on_frame = {}) {
  sim::Scenario<double> sim(opt.category, opt.scenario, opt.seed, scenario_options(opt));
  RecordingWriter writer(opt, sim, out, encoding);
  simulate_frames(sim, frames, [&](const sim::Frame<double>& frame) {
    const std::string dir = writer.write(frame);
    if (on_frame) on_frame(frame, dir);
  });
  writer.finish();
}

}  // namespace abcm::cli
