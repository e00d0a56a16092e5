// SPDX-License-Identifier: BSD-3-Clause
/// @file track_recording.hpp
/// @brief `abcm track --clouds`: tracks a recorded sequence of organized clouds (an `abcm sim`
/// recording or a folder of PCD files) from a model file, with the camera from camera.json or
/// the table plane estimated from the first cloud, optional hand masks, and optionally
/// measures the tracked loops against the recording's ground truth with the metrics of the
/// simulated run (measure_opening(), summarise_tracking()).
#pragma once

#include <abcm/core/geometry/plane_fit.hpp>
#include <abcm/io/pcd.hpp>
#include <abcm/io/png.hpp>
#include <abcm/sim/truth_io.hpp>
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "track_session.hpp"

namespace abcm::cli {

/// One frame of a recording on disk.
struct RecordedFrame {
  int index = 0;      ///< frame index (NNNN of frame_NNNN, or the position in name order)
  std::string cloud;  ///< organized PCD file
  std::string mask;   ///< hand mask PNG (empty: none)
};

/// @brief The frames of a recording: `DIR/frame_NNNN/cloud.pcd` (the `abcm sim` layout, mask
/// `mask.png` beside the cloud) or, without such folders, `DIR/NAME.pcd` in name order (mask
/// `DIR/NAME_mask.png`). @throws std::invalid_argument when there is none.
inline std::vector<RecordedFrame> list_recording(const std::string& dir) {
  namespace fs = std::filesystem;
  if (!fs::is_directory(dir)) throw std::invalid_argument("--clouds: no folder " + dir);
  std::vector<RecordedFrame> frames;
  std::vector<fs::path> pcds, folders;
  for (const auto& e : fs::directory_iterator(dir)) {
    const std::string name = e.path().filename().string();
    if (e.is_directory() && name.size() == 10 && name.rfind("frame_", 0) == 0 &&
        std::all_of(name.begin() + 6, name.end(), [](char c) { return c >= '0' && c <= '9'; }) &&
        fs::exists(e.path() / "cloud.pcd"))
      folders.push_back(e.path());
    else if (e.is_regular_file() && e.path().extension() == ".pcd")
      pcds.push_back(e.path());
  }
  std::sort(folders.begin(), folders.end());
  std::sort(pcds.begin(), pcds.end());
  for (const auto& f : folders) {
    RecordedFrame r;
    r.index = std::stoi(f.filename().string().substr(6));
    r.cloud = (f / "cloud.pcd").string();
    if (fs::exists(f / "mask.png")) r.mask = (f / "mask.png").string();
    frames.push_back(r);
  }
  if (frames.empty())
    for (std::size_t i = 0; i < pcds.size(); ++i) {
      RecordedFrame r;
      r.index = int(i);
      r.cloud = pcds[i].string();
      const fs::path m = pcds[i].parent_path() / (pcds[i].stem().string() + "_mask.png");
      if (fs::exists(m)) r.mask = m.string();
      frames.push_back(r);
    }
  if (frames.empty())
    throw std::invalid_argument("--clouds: no frame_NNNN/cloud.pcd and no .pcd files in " + dir);
  return frames;
}

/// @brief A garment model read from a model file, in the frame it was given in.
struct ModelFile {
  GarmentGeometry<double> geometry;  ///< openings, skeleton
  bool table_frame = false;          ///< true: table frame (needs a camera pose); false: camera
  int truth_frame = -1;  ///< a recording's ground truth: the frame it describes (else -1)
  std::optional<perception::PinholeIntrinsics<double>> intrinsics;  ///< given in the file
  std::string size;  ///< the template size when the file names it ("child", "adult"), else empty
};

/// @brief Reads a model file: the model.json format (docs/file-formats.md), the output of
/// `abcm init --depth ... --out result.json`, or an `abcm sim` ground_truth.json (its frame 0).
/// @throws io::IoError (file, position, reason) for a malformed file.
inline ModelFile read_model_file(const std::string& path) {
  const io::Json j = io::read_json(path);
  ModelFile m;
  GarmentGeometry<double>& g = m.geometry;
  if (j.contains("size") && j.at("size").is_string()) m.size = j.at("size").as_string();
  if (j.contains("format") && j.at("format").as_string() == "abcm-sim-ground-truth") {
    const auto truth = sim::read_ground_truth<double>(path);
    g = geometry_from_truth(truth.frames.front());
    m.table_frame = true;
    m.truth_frame = truth.frames.front().frame;
    return m;
  }
  const auto cat = garment_category_from_name(j.at("category").as_string());
  if (!cat) throw j.at("category").error("unknown garment category");
  g.category = *cat;
  const io::Json& openings = j.at("openings");
  if (j.contains("metric")) {  // abcm init output: camera frame
    if (!j.at("metric").as_bool())
      throw j.at("metric").error(
          "a colour-only initialisation has no 3D openings: run abcm init with --depth and "
          "--intrinsics");
    const io::Json& sk = j.at("skeleton");
    g.center = io::json_to_matrix<double>(sk.at("center_camera"), 3, 1);
    const io::Json& branches = sk.at("branches_camera");
    for (std::size_t k = 0; k < openings.size(); ++k) {
      const io::Json& o = openings.at(k);
      g.openings.push_back(
          {o.at("name").as_string(), io::json_to_matrix<double>(o.at("boundary_camera"), 3, -1)});
      if (o.contains("entry") && o.at("entry").as_bool()) g.entry = Index(k);
      g.branches.push_back(io::json_to_matrix<double>(branches.at(k), 3, -1));
    }
  } else {
    g.entry = j.contains("entry") ? Index(j.at("entry").as_int()) : 0;
    g.center = io::json_to_matrix<double>(j.at("center"), 3, 1);
    for (const io::Json& o : openings.as_array())
      g.openings.push_back(
          {o.at("name").as_string(), io::json_to_matrix<double>(o.at("points"), 3, -1)});
    for (const io::Json& b : j.at("branches").as_array())
      g.branches.push_back(io::json_to_matrix<double>(b, 3, -1));
    if (j.contains("frame")) {
      const std::string f = j.at("frame").as_string();
      if (f != "camera" && f != "table") throw j.at("frame").error("\"frame\": camera or table");
      m.table_frame = f == "table";
    }
  }
  if (g.openings.empty()) throw openings.error("no openings");
  if (g.branches.size() != g.openings.size())
    throw j.error("one skeleton branch per opening expected");
  if (g.entry < 0 || g.entry >= Index(g.openings.size())) throw j.error("entry out of range");
  for (std::size_t k = 0; k < g.openings.size(); ++k)
    if (g.openings[k].loop.cols() < 3 || !g.openings[k].loop.allFinite())
      throw openings.at(k).error("an opening needs 3 or more finite points");
  if (j.contains("intrinsics")) {
    const io::Json& k = j.at("intrinsics");
    m.intrinsics =
        perception::PinholeIntrinsics<double>{k.at("fx").as_number(), k.at("fy").as_number(),
                                              k.at("cx").as_number(), k.at("cy").as_number()};
  }
  return m;
}

/// @brief A geometry moved by the rigid transform x -> R x + t.
inline GarmentGeometry<double> transformed(GarmentGeometry<double> g, const Eigen::Matrix3d& R,
                                           const Eigen::Vector3d& t) {
  for (auto& o : g.openings)
    o.loop = (R * o.loop).colwise() + t;
  for (auto& b : g.branches)
    b = (R * b).colwise() + t;
  g.center = R * g.center + t;
  return g;
}

/// Options of a recorded tracking run (`abcm track --clouds`).
struct RecordingOptions {
  std::string clouds;  ///< the recording's folder (list_recording())
  std::string model;   ///< model file (read_model_file())
  /// camera.json (intrinsics, camera pose, table): empty = `clouds`/camera.json when present,
  /// otherwise the table plane is estimated from the first cloud (robust_plane_fit())
  std::string camera;
  std::string truth;  ///< ground truth (file or the folder holding ground_truth.json); empty: none
  std::string config = "constrained";  ///< model configuration (garment_parameters())
  int points = 32;                     ///< points per opening
  bool use_masks = true;               ///< give the tracker the recording's hand masks
  /// The cloth prior (TrackOptions::cloth_prior; the template of the model's category, the
  /// child or adult size that fits better), held at the hand seen in the masks.
  std::string cloth_prior = "auto";
  bool seen_grasp = true;             ///< look for the hand in the masks (TrackOptions::seen_grasp)
  RobustPlaneSettings<double> plane;  ///< the table plane estimate without camera.json
  /// Optional change of the tracker settings before the run.
  std::function<void(perception::TrackerSettings<double>&)> tune;
};

/// What a recorded run produced.
struct RecordingResult {
  io::Json output;                    ///< the tracked loops of every frame (result.json)
  std::vector<std::string> names;     ///< opening names
  bool evaluated = false;             ///< `truth` was given: metrics and summary are set
  std::vector<FrameMetrics> metrics;  ///< per tracked frame, against the ground truth
  TrackSummary summary;               ///< their summary
  bool camera_from_file = false;      ///< the camera came from camera.json
  Plane<double> table;                ///< the table plane used (camera frame)
};

/// Called after each frame with the frame, the number of frames of the recording, the
/// tracker's diagnostics, the frame's metrics (nullptr without ground truth) and the opening
/// names.
using RecordedFrameCallback = std::function<void(
    const RecordedFrame&, std::size_t of, const perception::FrameDiagnostics<double>&,
    const FrameMetrics* metrics, const std::vector<std::string>& names)>;

/// @brief Tracks a recording (see the file comment). A model from the recording's ground
/// truth describes frame 0: tracking starts at the next frame, as in the simulated run. With
/// camera.json the model and the exported `points` are in the table frame and the metrics are
/// computed there, as in the simulated run; without it, in the table frame of the estimated
/// plane (z along its normal, origin at its inliers' mean) and against the truth's camera-frame
/// loops. `points_camera` are always in the camera frame.
/// @throws std::invalid_argument, io::IoError for missing or malformed input.
inline RecordingResult run_recording(const RecordingOptions& opt,
                                     const RecordedFrameCallback& on_frame = {}) {
  namespace fs = std::filesystem;
  using io::Json;
  RecordingResult res;
  const std::vector<RecordedFrame> frames = list_recording(opt.clouds);
  const ModelFile model = read_model_file(opt.model);
  std::string camera_path = opt.camera;
  if (camera_path.empty() && fs::exists(fs::path(opt.clouds) / "camera.json"))
    camera_path = (fs::path(opt.clouds) / "camera.json").string();
  auto load = [](const RecordedFrame& f) {
    auto cloud = io::read_pcd<double>(f.cloud);
    if (cloud.height <= 1) throw io::IoError(f.cloud, "not an organized cloud (height 1)");
    return cloud;
  };
  const io::PointCloud<double> first = load(frames.front());
  sim::Camera<double> cam;
  if (!camera_path.empty()) {
    cam = sim::read_camera_json<double>(camera_path);
    res.camera_from_file = true;
    if (Index(cam.intrinsics.width) != Index(first.width) ||
        Index(cam.intrinsics.height) != Index(first.height))
      throw io::IoError(frames.front().cloud, "the cloud's size differs from " + camera_path);
  } else {
    perception::PinholeIntrinsics<double> k =
        model.intrinsics
            ? *model.intrinsics
            : perception::estimate_intrinsics(perception::OrganizedCloud<double>::from_packed(
                  first.xyz, first.width, first.height));
    cam.intrinsics = {k.fx, k.fy, k.cx, k.cy, int(first.width), int(first.height)};
    const RobustPlane<double> fit = robust_plane_fit(first.xyz, opt.plane);
    if (!fit.found || fit.inliers < fit.points / 10)
      throw io::IoError(frames.front().cloud,
                        "no table plane found (give the recording's camera.json)");
    table_frame_from_plane(fit.plane, cam.rotation, cam.translation);
  }
  if (model.table_frame && !res.camera_from_file)
    throw std::invalid_argument(opt.model + ": a table-frame model needs the camera.json");
  const GarmentGeometry<double> geometry =
      model.table_frame ? model.geometry
                        : transformed(model.geometry, cam.rotation, cam.translation);
  Garment<double> garment =
      garment_from_geometry(geometry, garment_parameters(opt.config), opt.points);
  for (const auto& o : garment.openings())
    res.names.push_back(o.name);
  auto settings = tracker_settings(cam);
  if (opt.tune) opt.tune(settings);
  res.table = settings.edges.table;
  perception::Tracker<double> tracker(settings);
  // the model file's template size, else the one that fits better
  const std::vector<std::string> sizes = model.size.empty()
                                             ? std::vector<std::string>{"child", "adult"}
                                             : std::vector<std::string>{model.size};
  PriorLoop prior(fit_cloth_prior(opt.cloth_prior, garment, sizes), opt.seen_grasp,
                  grasp_from_above());  // a hand takes the cloth from above, as in abcm track

  // the ground truth, its openings matched by name
  std::optional<sim::RecordingTruth<double>> truth;
  std::vector<std::size_t> match;
  if (!opt.truth.empty()) {
    const fs::path tp = fs::is_directory(opt.truth) ? fs::path(opt.truth) / "ground_truth.json"
                                                    : fs::path(opt.truth);
    truth = sim::read_ground_truth<double>(tp.string());
    const auto& t0 = truth->frames.front();
    for (const auto& name : res.names) {
      std::size_t k = 0;
      while (k < t0.openings.size() && t0.openings[k].name != name)
        ++k;
      if (k == t0.openings.size())
        throw std::invalid_argument(tp.string() + ": no opening named '" + name + "'");
      match.push_back(k);
    }
    res.evaluated = true;
  }
  perception::EdgeDetector<double> observer(settings.edges);
  Points3<double> observed;
  std::vector<std::uint8_t> mask;

  Json out_frames = Json::array();
  for (const RecordedFrame& rf : frames) {
    if (model.truth_frame >= 0 && rf.index <= model.truth_frame) continue;
    const io::PointCloud<double> cloud = rf.cloud == frames.front().cloud ? first : load(rf);
    if (cloud.width != first.width || cloud.height != first.height)
      throw io::IoError(rf.cloud, "the cloud's size differs from the first frame's");
    const auto view =
        perception::OrganizedCloud<double>::from_packed(cloud.xyz, cloud.width, cloud.height);
    const std::uint8_t* foreign = nullptr;
    if (opt.use_masks && !rf.mask.empty()) {
      const io::Image8 m = io::read_png8(rf.mask, 1);
      if (m.width != Index(cloud.width) || m.height != Index(cloud.height))
        throw io::IoError(rf.mask, "mask size differs from the cloud's");
      mask.assign(m.data.size(), 0);
      for (std::size_t i = 0; i < mask.size(); ++i)
        mask[i] = m.data[i] != 0 ? 1 : 0;
      foreign = mask.data();
    }
    prior.predict_seen(garment, view, foreign, cam.rotation, cam.translation);
    const auto& d = tracker.track(garment, view, foreign);
    prior.correct(garment);
    Json ops = Json::array();
    for (std::size_t k = 0; k < d.openings.size(); ++k) {
      const auto& o = d.openings[k];
      const Points3<double> P = garment.opening_points(Index(k));
      ops.push_back(Json::object({{"name", res.names[k]},
                                  {"edge_points", o.edge_points},
                                  {"occluded", o.occluded},
                                  {"icp_rms_mm", 1000 * o.icp_rms_after},
                                  {"s", relative_opening_size(P)},
                                  {"points", io::matrix_to_json(P)},
                                  {"points_camera", io::matrix_to_json(cam.points_to_camera(P))}}));
    }
    out_frames.push_back(Json::object({{"frame", rf.index},
                                       {"file", rf.cloud},
                                       {"ms", d.ms_total},
                                       {"edge_pixels", double(d.edge_pixels)},
                                       {"constraint_violation", d.constraint_violation},
                                       {"openings", ops}}));
    FrameMetrics fm;
    if (truth) {
      const sim::FrameTruth<double>* t = truth->find(rf.index);
      if (!t)
        throw std::invalid_argument("the ground truth has no frame " + std::to_string(rf.index));
      // the metrics of the simulated run: table frame when the camera pose is known, else
      // the camera frame (the estimated table frame is not the truth's)
      const bool in_table = res.camera_from_file;
      observer.detect(view, settings.intrinsics);
      observed.resize(3, Index(observer.edge_count()));
      for (std::size_t e = 0; e < observer.edge_count(); ++e) {
        const Vec3<double> p = observer.point(observer.edges()[e]);
        observed.col(Index(e)) = in_table ? cam.to_table(p) : p;
      }
      fm.frame = rf.index;
      fm.ms = d.ms_total;
      fm.violation = d.constraint_violation;
      for (std::size_t k = 0; k < d.openings.size(); ++k) {
        const auto& to = t->openings.at(match[k]);
        const Points3<double> P = garment.opening_points(Index(k));
        fm.openings.push_back(in_table ? measure_opening(P, to.loop_table, d.openings[k], observed)
                                       : measure_opening(cam.points_to_camera(P), to.loop_camera,
                                                         d.openings[k], observed));
      }
      res.metrics.push_back(fm);
    }
    if (on_frame) on_frame(rf, frames.size(), d, truth ? &fm : nullptr, res.names);
  }
  if (out_frames.size() == 0) throw std::invalid_argument("no frame after the model's frame");
  res.output = Json::object(
      {{"clouds", opt.clouds},
       {"model", opt.model},
       {"camera", camera_path.empty() ? Json("estimated table plane") : Json(camera_path)},
       {"model_frame", res.camera_from_file ? "table (camera.json)" : "table (estimated plane)"},
       {"camera_to_table", Json::object({{"rotation", io::matrix_to_json(cam.rotation)},
                                         {"translation", io::matrix_to_json(cam.translation)}})},
       {"table_plane_camera", io::matrix_to_json(cam.table_plane_in_camera())},
       {"frames", out_frames}});
  if (truth) {
    res.summary = summarise_tracking(res.metrics, int(model.geometry.entry));
    res.output.set("evaluation",
                   Json::object({{"truth", opt.truth},
                                 {"frames", metrics_frames_json(res.metrics, res.names)},
                                 {"summary", summary_json(res.summary, res.names, false)}}));
  }
  return res;
}

}  // namespace abcm::cli
