// SPDX-License-Identifier: BSD-3-Clause
/// @file track_session.hpp
/// @brief Shared by `abcm track` and `abcm demo`: runs the perception Tracker through a
/// simulated scenario (initialised from ground truth) and measures it against the truth.
#pragma once

#include <abcm/abcm.hpp>
#include <abcm/core/geometry/writhe.hpp>
#include <abcm/io/json.hpp>
#include <abcm/perception.hpp>
#include <abcm/sim.hpp>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <functional>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "args.hpp"
#include "hand_grasp.hpp"

namespace abcm::cli {

/// @brief The simulated sensor named `name` ("oblique" or "overhead").
/// @throws UsageError for another name.
inline sim::Camera<double> camera_from_name(const std::string& name) {
  if (name == "oblique") return sim::Camera<double>::kinect_oblique();
  if (name == "overhead") return sim::Camera<double>::kinect_above_table();
  throw UsageError("unknown camera '" + name + "' (oblique, overhead)");
}

/// @brief `--cameras a,b,...`: the camera names of a comma-separated list (at least one).
/// @throws std::invalid_argument for an empty list or an unknown name.
inline std::vector<std::string> camera_list(const std::string& list) {
  std::vector<std::string> names;
  std::size_t start = 0;
  while (start <= list.size()) {
    const std::size_t end = std::min(list.find(',', start), list.size());
    names.push_back(list.substr(start, end - start));
    camera_from_name(names.back());  // validates
    start = end + 1;
  }
  return names;
}

/// Options of one simulated tracking run.
/// A grasp made from above, in the table frame (z up): the fingers pinch the layer facing them
/// (GraspSettings::facing). The robot's gripper and the simulated hand both take the cloth so.
inline GraspSettings<double> grasp_from_above() {
  GraspSettings<double> s;
  s.facing = Vec3<double>::UnitZ();
  return s;
}

struct TrackOptions {
  std::string category = "pants";      ///< garment category
  std::string scenario = "lift";       ///< scenario name
  std::uint64_t seed = 1;              ///< scenario seed
  int frames = 120;                    ///< frames to track (after frame 0)
  double occlusion = 0.0;              ///< fraction of frames with an occluder in front
  std::string config = "constrained";  ///< model configuration (see garment_parameters())
  int points = 32;                     ///< points per opening
  bool noise = true;                   ///< Kinect sensor noise
  /// Render the manipulating hand and arm (a real camera sees the hand; `--no-hand` for runs
  /// where occlusion is controlled by `occlusion` alone).
  bool show_hand = true;
  /// What the tracker knows of the grasp: "unknown" (a human hand: nothing) or "known" (the
  /// hand's pose each frame, as a robot's forward kinematics gives it: the model points at the
  /// grasp are held by a grasp constraint, Garment::grasp_near()).
  std::string grasp = "unknown";
  /// With `grasp` "known": how the model is held (Garment::grasp_near(); `--grasp-carry`
  /// sets its carry_length). The hand takes the cloth from above: it pinches the layer facing
  /// it (GraspSettings::facing, the table frame's z).
  GraspSettings<double> grasp_settings = grasp_from_above();
  /// The physics prior (sim::ClothPrior: a cloth of the garment's template, fitted to the
  /// model at frame 0, held where the hand holds, pulled toward the tracked model): "auto"
  /// (on when the template fits the model), "on" (the same; an error when it does not fit)
  /// or "off". `--cloth-prior`.
  std::string cloth_prior = "auto";
  /// With `grasp` "unknown" and the prior on: the hand is seen in camera 0's foreign-object
  /// mask (perception::HandEstimator) and holds the cloth prior and the model where it
  /// touches the cloth (SeenGrasp); `--no-seen-grasp` turns it off.
  bool seen_grasp = true;
  sim::ClothPriorSettings<double> cloth_prior_settings;  ///< its parameters
  /// Tell the tracker which pixels belong to other objects (the simulated hand and the
  /// injected occluder), so that only they occlude (see perception::Tracker::track()).
  bool use_mask = true;
  bool slip = false;  ///< `dress`: the grasp lets go (sim::ScenarioOptions::slip)
  /// The simulated sensor: "oblique" (sim::Camera::kinect_oblique(), the view of the real
  /// Kinect recordings) or "overhead" (sim::Camera::kinect_above_table()).
  std::string camera = "overhead";
  std::string size = "child";  ///< template size: "child" or "adult" (`--size`)
  std::string background =
      "black";                ///< table top: "black", "multicolor" or "wood" (`--background`)
  double resolution = 0.02;   ///< garment mesh edge length, m (`--resolution`)
  int slip_frame = 75;        ///< `dress` with `slip`: the frame the grasp lets go
  bool crossing_arm = false;  ///< an extra arm sweeps across the view (`--crossing-arm`)
  /// Several simulated sensors watching the same scene, fused by the tracker
  /// (`--cameras overhead,oblique`: comma-separated camera names; empty = `camera` alone).
  std::string cameras;
  /// Optional change of the tracker settings before the run.
  std::function<void(perception::TrackerSettings<double>&)> tune;
  /// Optional change of the garment model's parameters before the run.
  std::function<void(GarmentParameters<double>&)> tune_garment;
};

/// @brief The simulated world of a run (scenario options from the garment size, background,
/// mesh resolution, noise, hand, slip, crossing arm and camera of `opt`): `abcm sim` and
/// `abcm track` both build their scenario with it, so that the same options give the same
/// world, frame by frame (a recording of one can be evaluated with the other).
/// @throws std::invalid_argument for an unknown background or camera.
inline sim::ScenarioOptions<double> scenario_options(const TrackOptions& opt) {
  sim::ScenarioOptions<double> so;
  so.size = opt.size;
  if (opt.background == "black")
    so.background = sim::Background::Black;
  else if (opt.background == "multicolor")
    so.background = sim::Background::Multicolor;
  else if (opt.background == "wood")
    so.background = sim::Background::Wood;
  else
    throw std::invalid_argument("unknown background '" + opt.background +
                                "' (black, multicolor, wood)");
  so.mesh.resolution = opt.resolution;
  so.noise.enabled = opt.noise;
  so.show_hand = opt.show_hand;
  so.slip = opt.slip;
  so.slip_frame = opt.slip_frame;
  so.crossing_arm = opt.crossing_arm;
  so.camera = camera_from_name(opt.camera);
  if (!opt.cameras.empty()) {  // the first of the list is view 0, the others follow
    const std::vector<std::string> names = camera_list(opt.cameras);
    so.camera = camera_from_name(names.front());
    for (std::size_t v = 1; v < names.size(); ++v)
      so.extra_cameras.push_back(camera_from_name(names[v]));
  }
  return so;
}

/// @brief Garment parameters of a named configuration (Fig. 6): `constrained` (k_s = 0.5,
/// k_Pl = 0.85, d_Wr = 0.25, no stretching), `unconstrained` (no ABCM and no attachment
/// constraints: pure vision), `no-entanglement` (no planarity, no writhe), `stretch`
/// (constrained, 50 % stretching), `stretch-no-entanglement` (both).
inline GarmentParameters<double> garment_parameters(const std::string& config) {
  GarmentParameters<double> p;
  if (config == "constrained") {
  } else if (config == "unconstrained") {
    p.abcm = AbcmParameters<double>::unconstrained();
    p.attachment.use_connectedness = p.attachment.use_alignment = false;
  } else if (config == "no-entanglement") {
    p.abcm = AbcmParameters<double>::without_entanglement_constraints();
  } else if (config == "stretch") {
    p.abcm.stretch_tolerance = 0.5;
  } else if (config == "stretch-no-entanglement") {
    p.abcm = AbcmParameters<double>::without_entanglement_constraints();
    p.abcm.stretch_tolerance = 0.5;
  } else {
    throw UsageError("unknown --config '" + config +
                     "' (constrained, unconstrained, no-entanglement, stretch, "
                     "stretch-no-entanglement)");
  }
  return p;
}

/// @brief A Garment model from a geometry (any frame): every opening resampled to `points`
/// points, the smoothness `k_s` (Eq. 10) no stronger than the given shape allows (a flattened
/// opening has sharp ends that k_s = 0.5 would round out).
inline Garment<double> garment_from_geometry(GarmentGeometry<double> g,
                                             const GarmentParameters<double>& params, int points) {
  GarmentParameters<double> p = params;
  for (auto& o : g.openings) {
    o.loop = resample_closed(o.loop, points);
    const double full = double(points - 2) / double(points) * EIGEN_PI;
    const double min_angle = internal_angles(o.loop).minCoeff();
    p.abcm.smoothness = std::min(p.abcm.smoothness, 0.95 * min_angle / full);
  }
  return Garment<double>(g, p);
}

/// @brief The geometry of the simulator's ground truth of one frame (table frame): the true
/// loops, the skeleton's branches in opening order.
/// @throws std::invalid_argument for an unknown category or an opening without a branch.
inline GarmentGeometry<double> geometry_from_truth(const sim::FrameTruth<double>& truth) {
  GarmentGeometry<double> g;
  const auto category = garment_category_from_name(truth.category);
  if (!category) throw std::invalid_argument("unknown garment category '" + truth.category + "'");
  g.category = *category;
  g.center = truth.skeleton.center;
  for (std::size_t k = 0; k < truth.openings.size(); ++k) {
    const auto& o = truth.openings[k];
    g.openings.push_back({o.name, o.loop_table});
    if (o.entry) g.entry = Index(k);
    bool found = false;
    for (std::size_t b = 0; b < truth.skeleton.openings.size(); ++b)
      if (truth.skeleton.openings[b] == o.name) {
        g.branches.push_back(truth.skeleton.branches[b]);
        found = true;
      }
    if (!found) throw std::invalid_argument("no skeleton branch for opening '" + o.name + "'");
  }
  return g;
}

/// @brief A Garment model from the simulator's ground truth of one frame (table frame):
/// every opening resampled to `points` points (garment_from_geometry(geometry_from_truth())).
inline Garment<double> garment_from_truth(const sim::FrameTruth<double>& truth,
                                          const GarmentParameters<double>& params, int points) {
  return garment_from_geometry(geometry_from_truth(truth), params, points);
}

/// A tracker camera for the simulated camera (pose, intrinsics, table plane in its frame).
inline perception::TrackerCamera<double> tracker_camera(const sim::Camera<double>& cam) {
  perception::TrackerCamera<double> c;
  c.intrinsics = {cam.intrinsics.fx, cam.intrinsics.fy, cam.intrinsics.cx, cam.intrinsics.cy};
  c.rotation = cam.rotation;
  c.translation = cam.translation;
  c.edges.use_table = true;
  c.edges.table.normal = cam.rotation.transpose() * Vec3<double>::UnitZ();
  c.edges.table.point = cam.to_camera(Vec3<double>::Zero());
  c.edges.threads = 2;
  return c;
}

/// Tracker settings for the simulated camera (camera pose, intrinsics, table plane).
inline perception::TrackerSettings<double> tracker_settings(const sim::Camera<double>& cam) {
  const perception::TrackerCamera<double> c = tracker_camera(cam);
  perception::TrackerSettings<double> s;
  s.intrinsics = c.intrinsics;
  s.camera_rotation = c.rotation;
  s.camera_translation = c.translation;
  s.edges = c.edges;
  return s;
}

/// The foreign-object mask of a simulated frame: its hand and arm pixels (what a robot
/// knows from its own kinematics, or a skin-colour segmentation).
inline void hand_mask(const sim::Frame<double>& frame, std::vector<std::uint8_t>& mask) {
  mask.assign(std::size_t(frame.cloud.width * frame.cloud.height), 0);
  if (frame.label.data.size() == mask.size())
    for (std::size_t i = 0; i < mask.size(); ++i)
      mask[i] = frame.label.data[i] == sim::kLabelHand ? 1 : 0;
}

/// Metrics of one opening in one frame.
struct OpeningMetrics {
  double error_mm = 0;        ///< boundary error (mean of the two directed mean distances)
  double s = 0, s_true = 0;   ///< relative opening size (Eq. 26) of model and truth
  double writhe = 0;          ///< writhe of the model polygon
  bool occluded = false;      ///< not moved by vision this frame
  bool injected = false;      ///< an occluder was placed in front of it this frame
  int edge_points = 0;        ///< edge points used
  bool icp_accepted = false;  ///< the reverse ICP motion was kept
  int free_space_moved = 0;   ///< model points moved out of observed free space
  /// fraction of the true loop's vertices with a (full-frame) edge point within 1 cm
  double edge_coverage = 0;
};

/// Metrics of one frame.
struct FrameMetrics {
  int frame = 0;                         ///< frame index
  std::vector<OpeningMetrics> openings;  ///< per opening
  double ms = 0;                         ///< tracker time of this frame
  double violation = 0;                  ///< constraint violation after the solve
};

/// Summary of a run.
struct TrackSummary {
  double error_mean = 0, error_max = 0, s_error_mean = 0, ms_per_frame = 0;
  int lost_openings = 0;
  double entangled_fraction = 0;
  int recovery_frames_max = 0;
  int frames = 0;
  /// per opening: mean boundary error (mm) and mean edge coverage over all frames
  std::vector<double> opening_error_mean, opening_coverage_mean;
  /// mean boundary error (mm) over the opening-frames whose edge coverage is at least
  /// kObservableCoverage, and their number
  double observable_error_mean = 0;
  int observable_samples = 0;
  /// per opening: mean |S - S_true| and whether it was lost (mean boundary error over the
  /// last 10 frames above kLostErrorMm)
  std::vector<double> opening_s_error_mean;
  std::vector<char> opening_lost;
  int entry = -1;  ///< index of the entry opening b_0 (-1: unknown)
  /// The open decision on b_0 (Sec. VIII-C: proceed when S > kOpenS): the frames where the
  /// tracked S exceeds kOpenS, and the true S at each of them.
  std::vector<int> open_frames;
  std::vector<double> open_s_true;
};

/// The opening monitor's threshold: the entry opening counts as open when S > kOpenS.
constexpr double kOpenS = 0.5;
/// An opening is lost when its mean boundary error over the last 10 frames exceeds this (mm).
constexpr double kLostErrorMm = 20.0;

/// Edge coverage from which an opening-frame counts as observable in TrackSummary.
constexpr double kObservableCoverage = 0.8;
/// Radius of the edge coverage in the metrics (m).
constexpr double kCoverageRadius = 0.01;

/// @brief Recovery of one opening after injected occlusions: the most frames it needed, after
/// an occlusion ended, to get its boundary error back under `threshold_mm`.
///
/// An occlusion that ended and was not followed by an error under the threshold before the
/// next occlusion began or the run ended counts as kNeverRecovered frames; one still in
/// progress at the last frame had no chance to recover and is not counted.
class OcclusionRecovery {
 public:
  /// Recovery frames reported for an opening that never got back under the threshold.
  static constexpr int kNeverRecovered = 999;

  explicit OcclusionRecovery(double threshold_mm = 5.0) : threshold_(threshold_mm) {}

  /// One frame: was the occluder in front of the opening, and its boundary error.
  void update(int frame, bool occluded, double error_mm) {
    if (occluded) {
      in_occlusion_ = true;
      failed_ = failed_ || pending_;
      pending_ = false;
      return;
    }
    if (in_occlusion_) {
      in_occlusion_ = false;
      pending_ = true;
      ended_ = frame;
    }
    if (pending_ && error_mm < threshold_) {
      pending_ = false;
      worst_ = std::max(worst_, frame - ended_);
    }
  }
  /// The most recovery frames so far (kNeverRecovered if an ended occlusion never recovered).
  int worst() const { return pending_ || failed_ ? kNeverRecovered : worst_; }

 private:
  double threshold_;
  bool in_occlusion_ = false, pending_ = false, failed_ = false;
  int ended_ = 0, worst_ = 0;
};

/// @brief Occluder schedule of `--occlusion f`: in every block of 10 frames, the first
/// round(10 f) frames (from frame 10 on) are occluded.
inline bool occluded_frame(int frame, double fraction) {
  if (fraction <= 0 || frame < 10) return false;
  const int per_block = int(std::lround(10 * fraction));
  return frame % 10 < per_block;
}

/// @brief Places a flat occluder 0.25 m in front of the cloud over the image region of
/// opening `loop_image` (a hand crossing the view rays of the opening's points).
inline void inject_occluder(io::PointCloud<double>& cloud, std::vector<std::uint8_t>& mask,
                            const Eigen::Matrix<double, 2, Eigen::Dynamic>& loop_image,
                            const Points3<double>& loop_camera, const sim::Camera<double>& cam) {
  const double umin = loop_image.row(0).minCoeff() - 8, umax = loop_image.row(0).maxCoeff() + 8;
  const double vmin = loop_image.row(1).minCoeff() - 8, vmax = loop_image.row(1).maxCoeff() + 8;
  const double z = std::max(0.3, loop_camera.row(2).minCoeff() - 0.25);
  for (int v = std::max(0, int(vmin)); v < std::min(int(cloud.height), int(vmax) + 1); ++v)
    for (int u = std::max(0, int(umin)); u < std::min(int(cloud.width), int(umax) + 1); ++u) {
      const double x = (u - cam.intrinsics.cx) * z / cam.intrinsics.fx;
      const double y = (v - cam.intrinsics.cy) * z / cam.intrinsics.fy;
      cloud.xyz.col(Index(v) * cloud.width + u) << x, y, z;
      mask[std::size_t(Index(v) * cloud.width + u)] = 1;
    }
}

/// @brief `--grasp known`: the model's grasp follows the simulated hand (the pose a robot
/// knows of its own gripper). Grasp 0 is made at the hand's grasp point when the hand takes
/// hold, moved with the hand every frame, and released when the hand lets go.
inline void follow_known_grasp(Garment<double>& garment, const sim::FrameTruth<double>& truth,
                               const GraspSettings<double>& settings = {}) {
  follow_grasp(garment, {truth.hand_rotation, truth.hand}, truth.grasped, settings);
}

/// @brief The physics prior of a run (TrackOptions::cloth_prior), fitted to the model at
/// frame 0 from the template of the run's size (fit_cloth_prior()).
inline std::optional<sim::ClothPrior<double>> make_cloth_prior(const TrackOptions& opt,
                                                               const Garment<double>& garment) {
  return fit_cloth_prior(opt.cloth_prior, garment, {opt.size}, opt.cloth_prior_settings);
}

/// @brief The metrics of one opening in one frame: boundary error (perception::boundary_error,
/// mm), S of model and truth (Eq. 26), writhe, what the tracker did (`d`) and the edge
/// coverage of the true loop by `observed` edge points. `model`, `truth` and `observed` are in
/// one frame (any). The simulated and the recorded runs both measure with it.
template <class DM, class DT>
OpeningMetrics measure_opening(const Eigen::MatrixBase<DM>& model,
                               const Eigen::MatrixBase<DT>& truth,
                               const perception::OpeningDiagnostics<double>& d,
                               const Points3<double>& observed) {
  OpeningMetrics om;
  om.error_mm = 1000.0 * perception::boundary_error(model, truth);
  om.s = relative_opening_size(model);
  om.s_true = relative_opening_size(truth);
  om.writhe = writhe(model);
  om.occluded = d.occluded;
  om.edge_points = d.edge_points;
  om.icp_accepted = d.icp_accepted;
  om.free_space_moved = d.free_space_moved;
  om.edge_coverage = perception::edge_coverage(truth, observed, kCoverageRadius);
  return om;
}

/// @brief The summary of a run from its per-frame metrics (`entry`: index of b_0, -1 if
/// unknown). Means are over all frames; an opening is lost when its mean error over the last
/// 10 frames exceeds kLostErrorMm.
inline TrackSummary summarise_tracking(const std::vector<FrameMetrics>& metrics, int entry) {
  TrackSummary sum;
  const int frames = int(metrics.size());
  sum.frames = frames;
  sum.entry = entry;
  const std::size_t n_open = metrics.empty() ? 0 : metrics.front().openings.size();
  sum.opening_error_mean.assign(n_open, 0.0);
  sum.opening_coverage_mean.assign(n_open, 0.0);
  sum.opening_s_error_mean.assign(n_open, 0.0);
  sum.opening_lost.assign(n_open, 0);
  double observable_sum = 0, err_sum = 0, s_err_sum = 0, ms_sum = 0;
  int samples = 0, entangled = 0;
  std::vector<OcclusionRecovery> recovery(n_open);
  std::vector<double> tail_error(n_open, 0.0);
  std::vector<int> tail_count(n_open, 0);
  for (int i = 0; i < frames; ++i) {
    const FrameMetrics& fm = metrics[std::size_t(i)];
    if (fm.openings.size() != n_open)
      throw std::invalid_argument("summarise_tracking: frames with different opening counts");
    for (std::size_t k = 0; k < n_open; ++k) {
      const OpeningMetrics& om = fm.openings[k];
      sum.opening_error_mean[k] += om.error_mm / frames;
      sum.opening_coverage_mean[k] += om.edge_coverage / frames;
      sum.opening_s_error_mean[k] += std::abs(om.s - om.s_true) / frames;
      if (om.edge_coverage >= kObservableCoverage) {
        observable_sum += om.error_mm;
        ++sum.observable_samples;
      }
      err_sum += om.error_mm;
      s_err_sum += std::abs(om.s - om.s_true);
      sum.error_max = std::max(sum.error_max, om.error_mm);
      entangled += std::abs(om.writhe) > 0.5 ? 1 : 0;
      ++samples;
      recovery[k].update(fm.frame, om.injected, om.error_mm);
      if (i >= frames - 10) {
        tail_error[k] += om.error_mm;
        ++tail_count[k];
      }
      if (int(k) == entry && om.s > kOpenS) {
        sum.open_frames.push_back(fm.frame);
        sum.open_s_true.push_back(om.s_true);
      }
    }
    ms_sum += fm.ms;
  }
  for (std::size_t k = 0; k < n_open; ++k) {
    if (tail_count[k] > 0 && tail_error[k] / tail_count[k] > kLostErrorMm) {
      sum.opening_lost[k] = 1;
      ++sum.lost_openings;
    }
    sum.recovery_frames_max = std::max(sum.recovery_frames_max, recovery[k].worst());
  }
  sum.error_mean = samples ? err_sum / samples : 0;
  sum.s_error_mean = samples ? s_err_sum / samples : 0;
  sum.ms_per_frame = frames ? ms_sum / frames : 0;
  sum.entangled_fraction = samples ? double(entangled) / samples : 0;
  sum.observable_error_mean = sum.observable_samples ? observable_sum / sum.observable_samples : 0;
  return sum;
}

/// Called after each frame with the frame's metrics, the garment and the truth.
using FrameCallback = std::function<void(const FrameMetrics&, const Garment<double>&,
                                         const sim::FrameTruth<double>&)>;

/// @brief Runs a simulated tracking session and returns per-frame metrics and the summary.
inline TrackSummary run_tracking(const TrackOptions& opt, std::vector<FrameMetrics>& metrics,
                                 const FrameCallback& on_frame = {}) {
  sim::Scenario<double> scenario(opt.category, opt.scenario, opt.seed, scenario_options(opt));
  auto frame = scenario.render();
  GarmentParameters<double> params = garment_parameters(opt.config);
  if (opt.tune_garment) opt.tune_garment(params);
  auto garment = garment_from_truth(frame.truth, params, opt.points);
  auto settings = tracker_settings(scenario.camera());
  for (std::size_t v = 1; v < scenario.view_count(); ++v)
    settings.more_cameras.push_back(tracker_camera(scenario.camera(v)));
  if (opt.tune) opt.tune(settings);
  // views 1, 2, ...: their frames, clouds and masks
  std::vector<sim::Frame<double>> more_frames(scenario.view_count() - 1);
  std::vector<std::vector<std::uint8_t>> more_masks(more_frames.size());
  perception::Tracker<double> tracker(settings);
  // a full-frame detector with the tracker's settings measures how much of each true loop
  // the edges show, wherever the model is
  perception::EdgeDetector<double> observer(settings.edges);
  Points3<double> observed;
  const std::size_t n_open = frame.truth.openings.size();
  metrics.clear();
  int entry = -1;
  for (std::size_t k = 0; k < n_open; ++k)
    if (frame.truth.openings[k].entry) entry = int(k);
  std::vector<std::uint8_t> mask;
  const bool grasp_known = opt.grasp == "known";
  PriorLoop prior(make_cloth_prior(opt, garment), opt.seen_grasp, opt.grasp_settings);
  using Cloud = perception::OrganizedCloud<double>;
  for (int f = 1; f <= opt.frames; ++f) {
    frame = scenario.step();
    if (grasp_known) follow_known_grasp(garment, frame.truth, opt.grasp_settings);
    const bool occl = occluded_frame(f, opt.occlusion);
    // the occluder covers the entry opening (the one the robot's arm would cross)
    std::size_t target = 0;
    for (std::size_t k = 0; k < n_open; ++k)
      if (frame.truth.openings[k].entry) target = k;
    // what the robot knows of other objects: its own arm (the simulator's hand labels) and
    // the injected occluder
    hand_mask(frame, mask);
    // predict: the cloth prior follows the hand, the model's rims follow the cloth
    if (grasp_known) {
      prior.predict_known(garment, {frame.truth.hand_rotation, frame.truth.hand},
                          frame.truth.grasped);
    } else {  // the hand seen in camera 0's mask (before the injected occluder)
      const auto& cam = scenario.camera();
      prior.predict_seen(garment,
                         Cloud::from_packed(frame.cloud.xyz, frame.cloud.width, frame.cloud.height),
                         opt.use_mask ? mask.data() : nullptr, cam.rotation, cam.translation);
    }
    if (occl)  // in front of camera 0 only
      inject_occluder(frame.cloud, mask, frame.truth.openings[target].loop_image,
                      frame.truth.openings[target].loop_camera, scenario.camera());
    std::vector<Cloud> clouds{
        Cloud::from_packed(frame.cloud.xyz, frame.cloud.width, frame.cloud.height)};
    for (std::size_t v = 0; v < more_frames.size(); ++v) {
      scenario.render(more_frames[v], v + 1);
      hand_mask(more_frames[v], more_masks[v]);
      clouds.push_back(Cloud::from_packed(more_frames[v].cloud.xyz, more_frames[v].cloud.width,
                                          more_frames[v].cloud.height));
    }
    std::vector<perception::CameraFrame<Cloud>> views;
    for (std::size_t v = 0; v < clouds.size(); ++v)
      views.push_back({&clouds[v], !opt.use_mask ? nullptr
                                   : v == 0      ? mask.data()
                                                 : more_masks[v - 1].data()});
    const auto& cloud = clouds[0];
    const auto& d = tracker.track(garment, views.data(), views.size());
    prior.correct(garment);  // the cloth's rims toward what the tracker saw
    observer.detect(cloud, settings.intrinsics);
    observed.resize(3, Index(observer.edge_count()));
    for (std::size_t e = 0; e < observer.edge_count(); ++e)
      observed.col(Index(e)) = scenario.camera().to_table(observer.point(observer.edges()[e]));
    FrameMetrics fm;
    fm.frame = f;
    fm.ms = d.ms_total;
    fm.violation = d.constraint_violation;
    for (std::size_t k = 0; k < n_open; ++k) {
      OpeningMetrics om =
          measure_opening(garment.opening_points(Index(k)), frame.truth.openings[k].loop_table,
                          d.openings[k], observed);
      om.injected = occl && k == target;
      fm.openings.push_back(om);
    }
    metrics.push_back(fm);
    if (on_frame) on_frame(fm, garment, frame.truth);
  }
  return summarise_tracking(metrics, entry);
}

/// JSON of the per-frame metrics of a run (the `frames` of metrics.json).
inline io::Json metrics_frames_json(const std::vector<FrameMetrics>& metrics,
                                    const std::vector<std::string>& names) {
  io::Json frames = io::Json::array();
  for (const auto& fm : metrics) {
    io::Json ops = io::Json::array();
    for (std::size_t k = 0; k < fm.openings.size(); ++k) {
      const auto& o = fm.openings[k];
      ops.push_back(io::Json::object({{"name", k < names.size() ? names[k] : std::string()},
                                      {"boundary_error_mm", o.error_mm},
                                      {"s", o.s},
                                      {"s_true", o.s_true},
                                      {"writhe", o.writhe},
                                      {"occluded", o.occluded},
                                      {"occluder", o.injected},
                                      {"edge_points", o.edge_points},
                                      {"icp_accepted", o.icp_accepted},
                                      {"free_space_moved", o.free_space_moved},
                                      {"edge_coverage", o.edge_coverage}}));
    }
    frames.push_back(io::Json::object({{"frame", fm.frame},
                                       {"ms", fm.ms},
                                       {"constraint_violation", fm.violation},
                                       {"openings", ops}}));
  }
  return frames;
}

/// @brief The open decision on b_0 of a summary as JSON: the frames where the tracked S
/// exceeds kOpenS, the true S there, the first of them and the true S at it, the smallest
/// true S among them and how many have a true S below 0.45 (the task would insert the limb
/// into an opening that is not open).
inline io::Json open_decision_json(const TrackSummary& s) {
  io::Json frames = io::Json::array(), s_true = io::Json::array();
  double s_min = 1;
  int below = 0;
  for (std::size_t i = 0; i < s.open_frames.size(); ++i) {
    frames.push_back(s.open_frames[i]);
    s_true.push_back(s.open_s_true[i]);
    s_min = std::min(s_min, s.open_s_true[i]);
    below += s.open_s_true[i] < 0.45 ? 1 : 0;
  }
  io::Json j = io::Json::object({{"threshold", kOpenS}, {"frames", frames}, {"s_true", s_true}});
  j.set("first_frame", s.open_frames.empty() ? io::Json() : io::Json(s.open_frames.front()));
  j.set("s_true_at_first", s.open_s_true.empty() ? io::Json() : io::Json(s.open_s_true.front()));
  j.set("s_true_min", s.open_s_true.empty() ? io::Json() : io::Json(s_min));
  j.set("frames_true_s_below_0.45", below);
  return j;
}

/// JSON of a run's summary (the `summary` of metrics.json).
inline io::Json summary_json(const TrackSummary& s, const std::vector<std::string>& names,
                             bool with_recovery) {
  io::Json summary = io::Json::object({{"boundary_error_mm_mean", s.error_mean},
                                       {"boundary_error_mm_max", s.error_max},
                                       {"s_error_mean", s.s_error_mean},
                                       {"lost_openings", s.lost_openings},
                                       {"ms_per_frame", s.ms_per_frame},
                                       {"entangled_fraction", s.entangled_fraction},
                                       {"frames", s.frames}});
  io::Json per_opening = io::Json::array();
  for (std::size_t k = 0; k < s.opening_error_mean.size(); ++k) {
    io::Json o = io::Json::object({{"name", k < names.size() ? names[k] : std::string()},
                                   {"boundary_error_mm_mean", s.opening_error_mean[k]},
                                   {"edge_coverage_mean", s.opening_coverage_mean[k]}});
    if (k < s.opening_s_error_mean.size()) o.set("s_error_mean", s.opening_s_error_mean[k]);
    if (k < s.opening_lost.size()) o.set("lost", bool(s.opening_lost[k]));
    o.set("entry", int(k) == s.entry);
    if (int(k) == s.entry) o.set("open_decision", open_decision_json(s));
    per_opening.push_back(o);
  }
  summary.set("openings", per_opening);
  // the error where the camera shows the rim: at least kObservableCoverage of it within
  // kCoverageRadius of an edge point
  summary.set("boundary_error_mm_mean_observable", s.observable_error_mean);
  summary.set("observable_opening_frames", s.observable_samples);
  if (with_recovery) summary.set("recovery_frames_max", s.recovery_frames_max);
  return summary;
}

/// JSON of a run: options, per-frame metrics and the summary.
inline io::Json tracking_json(const TrackOptions& opt, const std::vector<FrameMetrics>& metrics,
                              const TrackSummary& s, const std::vector<std::string>& names) {
  const io::Json frames = metrics_frames_json(metrics, names);
  const io::Json summary = summary_json(s, names, opt.occlusion > 0);
  return io::Json::object({{"garment", opt.category},
                           {"size", opt.size},
                           {"scenario", opt.scenario},
                           {"seed", double(opt.seed)},
                           {"config", opt.config},
                           {"camera", opt.camera},
                           {"cameras", opt.cameras.empty() ? opt.camera : opt.cameras},
                           {"grasp", opt.grasp},
                           {"hand", opt.show_hand},
                           {"occlusion", opt.occlusion},
                           {"frames", frames},
                           {"summary", summary}});
}

}  // namespace abcm::cli
