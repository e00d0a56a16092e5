// SPDX-License-Identifier: BSD-3-Clause
/// @file truth_io.hpp
/// @brief JSON documents of the simulated camera (camera.json) and of the per-frame ground
/// truth (ground_truth.json); the layout is described in docs/simulation.md.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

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

/// @brief A camera (intrinsics, pose) from a camera.json document (camera_to_json()).
/// @throws io::JsonError at the offending value for a missing member, a wrong type, a
/// non-positive focal length or image size, or a rotation that is not a rotation.
template <class Scalar>
Camera<Scalar> camera_from_json(const io::Json& j) {
  if (!j.contains("format") || j.at("format").as_string() != "abcm-sim-camera")
    throw j.error("not a camera document (\"format\": \"abcm-sim-camera\" expected)");
  Camera<Scalar> cam;
  const io::Json& k = j.at("intrinsics");
  cam.intrinsics.width = int(k.at("width").as_int());
  cam.intrinsics.height = int(k.at("height").as_int());
  cam.intrinsics.fx = Scalar(k.at("fx").as_number());
  cam.intrinsics.fy = Scalar(k.at("fy").as_number());
  cam.intrinsics.cx = Scalar(k.at("cx").as_number());
  cam.intrinsics.cy = Scalar(k.at("cy").as_number());
  if (!(cam.intrinsics.fx > Scalar(0) && cam.intrinsics.fy > Scalar(0)) ||
      cam.intrinsics.width < 1 || cam.intrinsics.height < 1)
    throw k.error("intrinsics need fx, fy > 0 and a positive image size");
  const io::Json& pose = j.at("camera_to_table");
  cam.rotation = io::json_to_matrix<Scalar>(pose.at("rotation"), 3, 3);
  cam.translation = io::json_to_matrix<Scalar>(pose.at("translation"), 3, 1);
  const Eigen::Matrix<Scalar, 3, 3> rtr = cam.rotation.transpose() * cam.rotation;
  if (!cam.rotation.allFinite() || !cam.translation.allFinite() ||
      !((rtr - Eigen::Matrix<Scalar, 3, 3>::Identity()).cwiseAbs().maxCoeff() < Scalar(1e-4)) ||
      !(cam.rotation.determinant() > Scalar(0)))
    throw pose.at("rotation").error("camera_to_table: not a finite rotation and translation");
  return cam;
}

/// @brief Reads camera.json (camera_from_json()). @throws io::IoError naming the file.
template <class Scalar>
Camera<Scalar> read_camera_json(const std::string& path) {
  return camera_from_json<Scalar>(io::read_json(path));
}

/// @brief The ground truth of one frame from its JSON object (frame_truth_to_json()): frame,
/// time, flat, grasped, hand, per opening name, entry, opening_size, loop_table, loop_camera
/// (loop_image and visible when present) and the skeleton. `category` is not in the object
/// (it is the document's): pass it.
/// @throws io::JsonError at the offending value.
template <class Scalar>
FrameTruth<Scalar> frame_truth_from_json(const io::Json& j, const std::string& category = {}) {
  FrameTruth<Scalar> gt;
  gt.frame = int(j.at("frame").as_int());
  gt.time = Scalar(j.at("time").as_number());
  gt.category = category;
  gt.flat = j.at("flat").as_bool();
  gt.grasped = j.at("grasped").as_bool();
  gt.hand = io::json_to_matrix<Scalar>(j.at("hand_table"), 3, 1);
  for (const io::Json& oj : j.at("openings").as_array()) {
    OpeningTruth<Scalar> o;
    o.name = oj.at("name").as_string();
    o.entry = oj.at("entry").as_bool();
    o.opening_size = Scalar(oj.at("opening_size").as_number());
    o.loop_table = io::json_to_matrix<Scalar>(oj.at("loop_table"), 3, -1);
    o.loop_camera = io::json_to_matrix<Scalar>(oj.at("loop_camera"), 3, o.loop_table.cols());
    if (o.loop_table.cols() < 3) throw oj.at("loop_table").error("a loop needs 3 points or more");
    if (oj.contains("loop_image"))
      o.loop_image = io::json_to_matrix<Scalar>(oj.at("loop_image"), 2, o.loop_table.cols());
    if (oj.contains("visible"))
      for (const io::Json& v : oj.at("visible").as_array())
        o.visible.push_back(v.as_bool() ? 1 : 0);
    gt.openings.push_back(std::move(o));
  }
  const io::Json& sk = j.at("skeleton");
  gt.skeleton.center = io::json_to_matrix<Scalar>(sk.at("center_table"), 3, 1);
  for (const io::Json& b : sk.at("branches").as_array()) {
    gt.skeleton.openings.push_back(b.at("opening").as_string());
    gt.skeleton.branches.push_back(io::json_to_matrix<Scalar>(b.at("points_table"), 3, -1));
  }
  return gt;
}

/// @brief A whole ground_truth.json: the run's description and every frame's truth.
template <class Scalar>
struct RecordingTruth {
  std::string category;                    ///< garment category
  std::string size;                        ///< template size
  std::string scenario;                    ///< scenario name
  std::uint64_t seed = 0;                  ///< scenario seed
  std::vector<FrameTruth<Scalar>> frames;  ///< in file order (frames[k].frame is its index)
  /// The truth of frame `frame`, or nullptr.
  const FrameTruth<Scalar>* find(int frame) const {
    for (const auto& f : frames)
      if (f.frame == frame) return &f;
    return nullptr;
  }
};

/// @brief Reads ground_truth.json (`"format": "abcm-sim-ground-truth"`).
/// @throws io::IoError naming the file, the position and the problem.
template <class Scalar>
RecordingTruth<Scalar> read_ground_truth(const std::string& path) {
  const io::Json j = io::read_json(path);
  if (!j.contains("format") || j.at("format").as_string() != "abcm-sim-ground-truth")
    throw j.error("not a ground truth document (\"format\": \"abcm-sim-ground-truth\" expected)");
  RecordingTruth<Scalar> r;
  r.category = j.at("category").as_string();
  r.size = j.contains("size") ? j.at("size").as_string() : std::string();
  r.scenario = j.contains("scenario") ? j.at("scenario").as_string() : std::string();
  r.seed = j.contains("seed") ? std::uint64_t(j.at("seed").as_int()) : 0;
  for (const io::Json& f : j.at("frames").as_array())
    r.frames.push_back(frame_truth_from_json<Scalar>(f, r.category));
  if (r.frames.empty()) throw j.at("frames").error("no frames");
  return r;
}

}  // namespace abcm::sim
