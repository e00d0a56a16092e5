// SPDX-License-Identifier: BSD-3-Clause
/// @file truth_io.hpp
/// @brief JSON documents of the simulated camera (camera.json) and of the per-frame ground
/// truth (ground_truth.json); the layout is described in docs/simulation.md.
#pragma once

#include <string>

#include "../io/json.hpp"
#include "camera.hpp"
#include "scenario.hpp"

namespace abcm::sim {

/// Version of the camera.json and ground_truth.json layouts.
inline constexpr int kTruthFormatVersion = 1;

/// @brief camera.json: intrinsics, camera pose (camera to table) and the table plane.
template <class Scalar>
io::Json camera_to_json(const Camera<Scalar>& cam, const KinectNoise<Scalar>* noise = nullptr) {
  const auto& k = cam.intrinsics;
  io::Json j = io::Json::object();
  j.set("format", "abcm-sim-camera");
  j.set("format_version", kTruthFormatVersion);
  j.set("intrinsics", io::Json::object({{"width", k.width},
                                        {"height", k.height},
                                        {"fx", double(k.fx)},
                                        {"fy", double(k.fy)},
                                        {"cx", double(k.cx)},
                                        {"cy", double(k.cy)}}));
  j.set("camera_to_table",
        io::Json::object({{"rotation", io::matrix_to_json(cam.rotation)},
                          {"translation", io::matrix_to_json(cam.translation)}}));
  const auto plane = cam.table_plane_in_camera();
  j.set("table_plane_camera", io::matrix_to_json(plane));
  j.set("table_plane_table", io::Json::array({0.0, 0.0, 1.0, 0.0}));
  j.set("depth_png_unit_m", 0.001);
  if (noise) {
    j.set("noise", io::Json::object(
                       {{"enabled", noise->enabled},
                        {"model", "Nguyen et al. 2012 axial; Khoshelham & Elberink 2012 disparity"},
                        {"sigma_base", double(noise->sigma_base)},
                        {"sigma_quadratic", double(noise->sigma_quadratic)},
                        {"sigma_offset", double(noise->sigma_offset)},
                        {"quantize", noise->quantize},
                        {"focal_ir", double(noise->focal_ir)},
                        {"baseline", double(noise->baseline)},
                        {"disparity_step", double(noise->disparity_step)}}));
  }
  return j;
}

namespace detail {
/// A 2 x N or 3 x N matrix as rows of numbers, also for N = 1 (io::matrix_to_json writes a
/// single column as a flat array).
template <class Derived>
io::Json rows_to_json(const Eigen::MatrixBase<Derived>& m) {
  io::Json rows = io::Json::array();
  for (Index r = 0; r < m.rows(); ++r) {
    io::Json row = io::Json::array();
    for (Index c = 0; c < m.cols(); ++c)
      row.push_back(double(m(r, c)));
    rows.push_back(row);
  }
  return rows;
}
}  // namespace detail

/// @brief The ground truth of one frame as a JSON object (see docs/simulation.md).
template <class Scalar>
io::Json frame_truth_to_json(const FrameTruth<Scalar>& gt) {
  io::Json j = io::Json::object();
  j.set("frame", gt.frame);
  j.set("time", double(gt.time));
  j.set("flat", gt.flat);
  j.set("grasped", gt.grasped);
  j.set("hand_table", io::matrix_to_json(gt.hand));
  io::Json openings = io::Json::array();
  for (const auto& o : gt.openings) {
    io::Json oj = io::Json::object();
    oj.set("name", o.name);
    oj.set("entry", o.entry);
    oj.set("opening_size", double(o.opening_size));
    oj.set("loop_camera", detail::rows_to_json(o.loop_camera));
    oj.set("loop_table", detail::rows_to_json(o.loop_table));
    if (o.loop_image.allFinite()) oj.set("loop_image", detail::rows_to_json(o.loop_image));
    io::Json vis = io::Json::array();
    for (char v : o.visible)
      vis.push_back(bool(v));
    oj.set("visible", vis);
    if (o.segment_valid && o.image_segment[0].allFinite() && o.image_segment[1].allFinite())
      oj.set("image_segment", io::Json::array({io::matrix_to_json(o.image_segment[0]),
                                               io::matrix_to_json(o.image_segment[1])}));
    else
      oj.set("image_segment", nullptr);
    openings.push_back(oj);
  }
  j.set("openings", openings);
  io::Json branches = io::Json::array();
  for (std::size_t b = 0; b < gt.skeleton.branches.size(); ++b)
    branches.push_back(
        io::Json::object({{"opening", gt.skeleton.openings[b]},
                          {"points_table", detail::rows_to_json(gt.skeleton.branches[b])}}));
  j.set("skeleton", io::Json::object({{"center_table", io::matrix_to_json(gt.skeleton.center)},
                                      {"branches", branches}}));
  return j;
}

}  // namespace abcm::sim
