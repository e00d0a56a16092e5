// SPDX-License-Identifier: BSD-3-Clause
/// @file tracker.hpp
/// @brief The per-frame tracking loop of Sec. VII for a whole Garment, from one or more
/// cameras: edges in the region of interest of every opening, reverse ICP, the Voronoi step,
/// on-off occlusion, visibility of every model point, and one constraint solve for the
/// openings, the skeleton and the grasps.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <memory>
#include <stdexcept>
#include <vector>

#include "../core/models/garment.hpp"
#include "cloud_traits.hpp"
#include "edges.hpp"
#include "input_check.hpp"
#include "registration.hpp"

namespace abcm::perception {

/// @brief A calibrated camera of a Tracker beyond the first (TrackerSettings::more_cameras).
template <class Scalar>
struct TrackerCamera {
  PinholeIntrinsics<Scalar> intrinsics;  ///< the camera
  /// Camera pose in the model frame: \f$ p_{model} = R\, p_{camera} + t \f$.
  Eigen::Matrix<Scalar, 3, 3> rotation = Eigen::Matrix<Scalar, 3, 3>::Identity();
  Vec3<Scalar> translation = Vec3<Scalar>::Zero();  ///< t of the camera pose
  EdgeDetectorSettings<Scalar> edges;  ///< edge detector (table plane in this camera's frame)
};

/// @brief Where a model point is relative to what a camera sees along its view ray
/// (Tracker::visibility(); the rule per case is in docs/tracking.md).
enum class PointVisibility : std::uint8_t {
  Unknown = 0,  ///< outside the image, behind the camera, or no depth at its pixel
  Visible = 1,  ///< on the observed surface (within `visibility_margin`)
  Hidden = 2,   ///< behind the observed surface: something nearer hides it
  Free = 3      ///< in front of the observed surface: the camera sees through it
};

/// @brief Settings of a Tracker. Lengths in metres. The camera fields (`intrinsics`,
/// `camera_rotation`, `camera_translation`, `edges`) are those of camera 0; more cameras
/// watching the same scene go in `more_cameras`.
template <class Scalar>
struct TrackerSettings {
  PinholeIntrinsics<Scalar> intrinsics;  ///< the camera
  /// Camera pose in the model frame: \f$ p_{model} = R\, p_{camera} + t \f$.
  Eigen::Matrix<Scalar, 3, 3> camera_rotation = Eigen::Matrix<Scalar, 3, 3>::Identity();
  Vec3<Scalar> camera_translation = Vec3<Scalar>::Zero();  ///< t of the camera pose
  EdgeDetectorSettings<Scalar> edges;  ///< edge detector (table plane in the camera frame)
  /// Cameras 1, 2, ...: track() with several frames fuses the edge evidence of all of them.
  std::vector<TrackerCamera<Scalar>> more_cameras;
  /// A model point within this distance (m) of the observed depth along its ray is Visible;
  /// farther behind it is Hidden, farther in front of it Free (PointVisibility).
  Scalar visibility_margin = Scalar(0.015);
  /// Hidden model points (behind the observed surface in every camera that has depth at
  /// their pixel) take no part in the Voronoi step: the edges around them belong to the
  /// surface in front. They follow by the constraints.
  bool hidden_points_ignore_edges = true;
  /// Edge pixels within this many pixels of a pixel of the foreign mask (the hand, the
  /// robot's arm) are ignored: they outline that object (-1: use them all).
  int foreign_edge_margin = 2;
  /// Edge points farther than this from every model point are ignored (m). Larger ranges
  /// let the ends of a flat opening be pulled along the outline of the cloth beyond it.
  Scalar range = Scalar(0.025);
  /// Reverse ICP. Its `max_distance` <= 0 means `range`; by default the rounds shrink the
  /// outlier distance from `range` to 1 cm (`final_max_distance`).
  IcpSettings<Scalar> icp = [] {
    IcpSettings<Scalar> s;
    s.max_distance = Scalar(0);
    s.final_max_distance = Scalar(0.01);
    return s;
  }();
  bool use_icp = true;  ///< run reverse ICP
  /// The ICP motion is kept only when it reduces the truncated RMS edge distance to at most
  /// this fraction of its value before (a motion that explains the edges only marginally
  /// better is mostly noise: on a garment lying still it walks the model away)...
  Scalar icp_min_improvement = Scalar(0.8);
  /// ...and rotates by at most this angle (radians) in one frame.
  Scalar icp_max_rotation = Scalar(EIGEN_PI);
  /// Free-space step (not in the paper; 0 = off): a model point without edge points in its
  /// Voronoi region that the camera sees through - every pixel within `free_space_window`
  /// of its projection has depth and shows a surface farther than the point by more than
  /// this (m) - cannot be on the garment, and moves along its view ray toward the nearest
  /// of those surfaces (by `free_space_gain` of the way). It is
  /// what brings an opening down when the garment falls: the fallen rim leaves no edges
  /// within `range` of the model, but the table is seen right through the model's points.
  Scalar free_space_margin = Scalar(0.02);
  Scalar free_space_gain = Scalar(0.5);  ///< fraction of the way to the surface, in (0, 1]
  int free_space_window = 2;             ///< half width (pixels) of the window checked
  bool use_voronoi = true;               ///< run the Voronoi step
  Scalar voronoi_gain = Scalar(0.5);     ///< Voronoi step gain in [0, 1]
  /// Voronoi shell (m; not in the paper; 0: the paper's centroid of the whole region): only
  /// the edge points of a model point's region within this distance of the nearest of them
  /// pull it (voronoi_step()'s `shell`). At the folds of a flat opening the region also holds
  /// the outline of the cloth running on into the garment, and its centroid walked the still
  /// legs of `dress` 3.2-5.1 mm into the garment (1.8-2.3 mm with 4 mm and the sub-pixel
  /// contours, docs/tracking.md).
  /// A thinner shell keeps a lifting layer's edges out of the region when the layer below it
  /// is nearer, and the waist of `dress` did not open in the model (2 mm, one seed of four).
  Scalar voronoi_shell = Scalar(0.004);
  /// Constant-velocity prediction: before the vision step every opening is shifted by the
  /// motion of its centre in the previous frame (times this factor; 0 = off). Off by
  /// default: with sensor noise it feeds every spurious motion of a still opening into the
  /// next frame, and on the simulated scenes it did not pay for that on moving ones.
  Scalar prediction = Scalar(0);
  /// Out of view (not in the paper; 0 = off): a camera gives no edge points to an opening of
  /// which fewer than this fraction of the points project into its image. Edges within
  /// `range` of a loop that runs out of the image belong to the cloth around it (the outline
  /// of a leg cut by the image border); reverse ICP slid the still, unseen legs of an
  /// adult-size pants 67 mm onto them (docs/tracking.md). Such an opening follows the
  /// constraints, as an occluded one does (OpeningDiagnostics::out_of_view).
  Scalar min_in_view_fraction = Scalar(0.5);
  int min_edge_points = 8;    ///< fewer edge points: the opening is not moved by vision
  int max_edge_points = 600;  ///< more: a regular subsample is used (bounds the cost)
  /// An object closer to the camera than a model point by more than this crosses its view ray.
  Scalar occlusion_margin = Scalar(0.05);
  /// The opening counts as occluded (not moved by vision) when at least this many of its
  /// points are occluded...
  int occlusion_min_points = 2;
  /// ...and at least this fraction of them (0: any `occlusion_min_points` suffice). Below it
  /// the opening is tracked with the points that are not hidden: a hand holding or lifting
  /// the rim hides part of it (those points are Hidden, see `hidden_points_ignore_edges`)
  /// without stopping the tracking of the rest.
  Scalar occlusion_min_fraction = Scalar(0.75);
  /// Grasp trust (not in the paper; 0 = off): an opening held by a grasp (Garment::grasp())
  /// is moved rigidly by the gripper, so reverse ICP is skipped for it, and the Voronoi step
  /// moves each of its points by only \f$ 1 - e^{-d^2 / (2 L^2)} \f$ of its pull, d the
  /// point's distance to the nearest held point, L this length (m): near the fingers the
  /// grasp and the constraints know better than edges that the hand hides or shares.
  Scalar grasp_trust_length = Scalar(0.15);
  /// Table support (not in the paper): before the solve, model points below the table plane of
  /// camera 0 (its `edges.table`, when `edges.use_table`) are put back onto it. Nothing of the
  /// garment is below the table; without it, edges pulling the top layer of a flat opening
  /// down push its bottom layer through the table.
  bool table_support = true;
  /// Resting points (not in the paper; 0 = off): model points within this height (m) of
  /// camera 0's table plane at the start of a frame, and not held, rest on the table. The
  /// vision step moves them only along the table, never up: cloth lying on the table leaves it
  /// when the cloth pulls it up (the constraint solve), not because the edges of a layer
  /// lifted above it are near. Without it, lifting the top layer of a flat opening lifts the
  /// hidden bottom layer with it and the opening's size S is underestimated. Off by default:
  /// it is what makes closed-loop dressing work (docs/tracking.md: the lifted waist 10.8 mm
  /// off instead of 54 mm with 5 mm), but on the scripted `dress` scene one seed of three lost
  /// the opening of the waist with it.
  Scalar table_contact = Scalar(0);
  /// Empty grasps (not in the paper; 0 = off): a grasp (Garment::grasp()) whose held points
  /// the cameras see through in this many consecutive frames holds nothing: the cloth has
  /// slipped out of the gripper. The tracker lets it go (Garment::release(), reported in
  /// FrameDiagnostics::released_grasps) before the vision step, so the free-space step brings
  /// the fallen rim down and the robot learns of the slip. A frame counts when at least half
  /// of the grasp's points show, in some camera, a surface farther than the point by more than
  /// `free_space_margin` at every pixel within `free_space_window` of their projection, and no
  /// camera sees any of them on the surface (within `visibility_margin`). A gripper that
  /// hides its points (a nearer surface) never counts: no evidence either way.
  int empty_grasp_frames = 0;
  SolverSettings<Scalar> solver = [] {
    SolverSettings<Scalar> s;
    s.iterations = 10;
    s.measure = false;
    return s;
  }();  ///< the constraint solve after the vision step (10 iterations)
};

/// @brief What the tracker did to one opening in one frame.
template <class Scalar>
struct OpeningDiagnostics {
  int edge_points = 0;      ///< edge points within range (used by ICP and Voronoi)
  int occluded_points = 0;  ///< model points whose view ray is crossed by another object
  bool occluded = false;    ///< the opening was not moved by vision (on-off occlusion)
  /// Every camera used has fewer than TrackerSettings::min_in_view_fraction of the opening's
  /// points in its image: no edge points, the opening follows the constraints.
  bool out_of_view = false;
  bool moved = false;                 ///< vision moved the opening
  Scalar icp_rms_before = Scalar(0);  ///< RMS edge-to-model distance before ICP (m)
  Scalar icp_rms_after = Scalar(0);   ///< ... after ICP (m; = before when rejected)
  bool icp_accepted = false;          ///< the ICP motion was kept
  int voronoi_moved = 0;              ///< model points moved by the Voronoi step
  int free_space_moved = 0;           ///< model points moved out of observed free space
  int visible_points = 0;             ///< model points on the observed surface (some camera)
  int hidden_points = 0;              ///< model points hidden behind it (every camera with depth)
  int held_points = 0;                ///< model points held by a grasp (Garment::grasp())
  /// Consecutive frames, this one included, in which the opening had fewer than
  /// `min_edge_points` edge points (occluded, out of view, or no edges seen).
  int frames_without_edges = 0;
};

/// @brief Per-frame diagnostics of a Tracker.
template <class Scalar>
struct FrameDiagnostics {
  std::vector<OpeningDiagnostics<Scalar>> openings;  ///< one per opening
  /// Grasps the tracker let go of in this frame: the cameras saw through their points
  /// (TrackerSettings::empty_grasp_frames). Empty in most frames.
  std::vector<int> released_grasps;
  std::size_t edge_pixels = 0;              ///< edge pixels found in all regions of interest
  int cameras = 1;                          ///< cameras whose frames were fused
  int occluded_openings = 0;                ///< openings not moved by vision
  Scalar constraint_violation = Scalar(0);  ///< largest violation after the solve
  double ms_edges = 0;                      ///< ms: input checks, projection and edge detection
  double ms_registration = 0;               ///< ms: reverse ICP, Voronoi and free-space steps
  double ms_solve = 0;                      ///< ms: the constraint solve
  double ms_total = 0;                      ///< ms: the whole frame
  /// What was wrong with the input and what the tracker did: TrackerFault bits, OR-ed over
  /// the cameras (docs/reliability.md).
  std::uint32_t faults = kFaultNone;
  int cameras_used = 0;    ///< cameras whose clouds were used (see kNoData, kCameraMoved)
  int frozen_frames = 0;   ///< consecutive frames, this one included, with kFrozenInput
  int frames_dropped = 0;  ///< frames missing before this one (Tracker::set_frame_number())
  /// Whether fault bit `f` is set.
  bool has(TrackerFault f) const { return (faults & std::uint32_t(f)) != 0; }
};

/// @brief One camera's data for Tracker::track(): its organized cloud (camera frame) and an
/// optional mask of other objects (see the single-camera track()).
template <class Cloud>
struct CameraFrame {
  const Cloud* cloud = nullptr;           ///< width x height organized cloud (required)
  const std::uint8_t* foreign = nullptr;  ///< optional width x height mask, non-zero = other object
  /// The mask's width when known (0 = not given: it is taken to be the cloud's). A mask of
  /// another size is ignored (kMaskIgnored).
  int foreign_width = 0;
  int foreign_height = 0;  ///< the mask's height when known (see foreign_width)
};

/// @brief Tracks every opening of a Garment (and, through its constraints, the skeleton) in
/// a stream of organized clouds from one or more calibrated cameras.
///
/// Per frame: predict (optional constant velocity); per camera and opening, project the
/// model into the image, classify each model point's visibility (PointVisibility) and decide
/// on-off occlusion (another object in front of a model point by more than
/// `occlusion_margin`); edges in each opening's region of interest, one pass per camera;
/// per opening, the edge points of all cameras within `range` of the model, reverse ICP and
/// the Voronoi step on the fused set, then the free-space step per camera; then one
/// constraint solve of the whole garment, grasps included (Garment::grasp()). After the
/// first frame of a given size no heap memory is allocated.
template <class Scalar_>
class Tracker {
 public:
  using Scalar = Scalar_;  ///< the model's scalar type

  /// @throws std::invalid_argument for bad settings.
  explicit Tracker(const TrackerSettings<Scalar>& settings = {}) { set_settings(settings); }

  /// Replaces the settings. @throws std::invalid_argument for bad values.
  void set_settings(const TrackerSettings<Scalar>& s) {
    bool cameras_ok = true;
    for (const auto& c : s.more_cameras)
      cameras_ok = cameras_ok && c.intrinsics.fx > Scalar(0) && c.intrinsics.fy > Scalar(0) &&
                   c.rotation.allFinite() && c.translation.allFinite();
    if (!(s.range > Scalar(0)) || !(s.voronoi_gain >= Scalar(0) && s.voronoi_gain <= Scalar(1)) ||
        s.min_edge_points < 1 || s.max_edge_points < s.min_edge_points ||
        !(s.prediction >= Scalar(0) && s.prediction <= Scalar(1)) ||
        !(s.icp_min_improvement > Scalar(0)) || !(s.icp_max_rotation >= Scalar(0)) ||
        !(s.occlusion_margin > Scalar(0)) || s.occlusion_min_points < 1 ||
        s.empty_grasp_frames < 0 || !(s.free_space_margin >= Scalar(0)) ||
        !(s.grasp_trust_length >= Scalar(0)) || !(s.table_contact >= Scalar(0)) ||
        !(s.voronoi_shell >= Scalar(0)) ||
        !(s.min_in_view_fraction >= Scalar(0) && s.min_in_view_fraction <= Scalar(1)) ||
        !(s.free_space_gain > Scalar(0) && s.free_space_gain <= Scalar(1)) ||
        s.free_space_window < 0 || s.free_space_window > 16 || !(s.visibility_margin > Scalar(0)) ||
        s.foreign_edge_margin > 16 ||
        !(s.occlusion_min_fraction >= Scalar(0) && s.occlusion_min_fraction <= Scalar(1)) ||
        !(s.intrinsics.fx > Scalar(0)) || !(s.intrinsics.fy > Scalar(0)) ||
        !s.camera_rotation.allFinite() || !s.camera_translation.allFinite() || !cameras_ok)
      throw std::invalid_argument("abcm::perception::Tracker: bad settings");
    settings_ = s;
    cameras_.clear();
    cameras_.push_back(
        TrackerCamera<Scalar>{s.intrinsics, s.camera_rotation, s.camera_translation, s.edges});
    for (const auto& c : s.more_cameras)
      cameras_.push_back(c);
    views_.resize(cameras_.size());
    for (std::size_t c = 0; c < cameras_.size(); ++c) {
      if (!views_[c].detector)
        views_[c].detector = std::make_unique<EdgeDetector<Scalar>>(cameras_[c].edges);
      else
        views_[c].detector->set_settings(cameras_[c].edges);
    }
    edge_buffer_.resize(3, s.max_edge_points);
    voronoi_.owner.resize(std::size_t(s.max_edge_points));  // the shell's per-edge buffers
    voronoi_.distance.resize(std::size_t(s.max_edge_points));
    empty_runs_.reserve(4);  // grasp ids: no allocation per frame for up to four
    diag_.released_grasps.reserve(4);
  }
  /// The settings.
  const TrackerSettings<Scalar>& settings() const { return settings_; }
  /// Number of cameras (1 + TrackerSettings::more_cameras.size()).
  std::size_t camera_count() const { return cameras_.size(); }
  /// The edge detector of camera `c` (its buffers show the last frame's regions of interest).
  const EdgeDetector<Scalar>& edge_detector(std::size_t c = 0) const {
    return *views_.at(c).detector;
  }
  /// Forgets the motion history and the input history (previous frame, table reference,
  /// frame number, counters, the empty-grasp runs; call when the garment model is re-initialised).
  void reset() {
    velocity_.resize(3, 0);
    previous_.resize(3, 0);
    for (View& view : views_)
      view.check.reset();
    frozen_frames_ = 0;
    frame_number_ = next_frame_number_ = -1;
    no_edge_frames_.clear();
    for (auto& run : empty_runs_)  // empty grasps: counted afresh
      run.frames = 0;
  }
  /// @brief The sensor's number of the frame given to the next track() (optional): with it,
  /// frames missing in between are reported (kFramesDropped, FrameDiagnostics::frames_dropped).
  void set_frame_number(std::int64_t number) { next_frame_number_ = number; }
  /// Diagnostics of the last frame.
  const FrameDiagnostics<Scalar>& diagnostics() const { return diag_; }
  /// @brief Visibility of the points of opening `k` in the last frame, fused over the cameras
  /// (Visible if some camera sees the point on the surface; else Free if some camera sees
  /// through it; else Hidden if some camera has it behind the surface; else Unknown).
  const std::vector<PointVisibility>& visibility(std::size_t k) const { return visibility_.at(k); }

  /// @brief One tracking step of `garment` with the organized cloud of camera 0.
  /// @param cloud camera-frame organized cloud (OrganizedCloud, DepthImageCloud, any type of
  ///        the cloud concept of cloud_traits.hpp), of float or double points whatever
  ///        `Scalar` is.
  /// @param foreign optional width x height mask (row-major, non-zero = another object, e.g.
  ///        the robot's own arm rendered from its kinematics, or a skin-colour segmentation).
  ///        With a mask, only masked pixels in front of a model point occlude it, so the
  ///        garment's own cloth never freezes an opening; without one, any surface in front
  ///        by more than `occlusion_margin` does.
  /// @param foreign_width, foreign_height the mask's size when known (0: the cloud's); a mask
  ///        of another size is ignored (kMaskIgnored).
  /// Faulty input (empty or all-missing clouds, a frozen sensor, intrinsics that do not fit,
  /// a moved camera) is reported in FrameDiagnostics::faults and survived, never thrown.
  /// @throws std::invalid_argument when the settings name more than one camera.
  template <class Cloud>
  const FrameDiagnostics<Scalar>& track(Garment<Scalar>& garment, const Cloud& cloud,
                                        const std::uint8_t* foreign = nullptr,
                                        int foreign_width = 0, int foreign_height = 0) {
    const CameraFrame<Cloud> frame{&cloud, foreign, foreign_width, foreign_height};
    return track(garment, &frame, 1);
  }

  /// @brief One tracking step of `garment` with one frame per camera (`frames[c]` from camera
  /// c of the settings), fusing their edge evidence.
  /// @throws std::invalid_argument when `count` differs from camera_count() or a cloud is null.
  template <class Cloud>
  const FrameDiagnostics<Scalar>& track(Garment<Scalar>& garment, const CameraFrame<Cloud>* frames,
                                        std::size_t count) {
    static_assert(check_cloud<Cloud>());
    if (count != cameras_.size())
      throw std::invalid_argument("abcm::perception::Tracker::track: one frame per camera needed");
    for (std::size_t c = 0; c < count; ++c)
      if (!frames[c].cloud)
        throw std::invalid_argument("abcm::perception::Tracker::track: null cloud");
    using clock = std::chrono::steady_clock;
    const auto t0 = clock::now();
    prepare(garment);
    find_resting(garment);
    check_inputs(garment, frames, count);
    predict(garment);
    for (std::size_t c = 0; c < count; ++c)
      if (views_[c].usable) project_model(garment, c, *frames[c].cloud, views_[c].mask);
    fuse_occlusion_and_visibility(garment);
    release_empty_grasps(garment, frames, count);
    for (std::size_t c = 0; c < count; ++c) {
      View& view = views_[c];
      if (!view.usable) continue;
      view.detector->detect(*frames[c].cloud, view.intrinsics, view.rects.data(),
                            view.rects.size());
      diag_.edge_pixels += view.detector->edge_count();
    }
    const auto t1 = clock::now();
    for (std::size_t k = 0; k < diag_.openings.size(); ++k)
      if (!diag_.openings[k].occluded) register_and_deform(garment, k, frames, count);
    const auto t2 = clock::now();
    solve(garment);
    check_result(garment);
    const auto t3 = clock::now();
    const auto ms = [](auto a, auto b) {
      return std::chrono::duration<double, std::milli>(b - a).count();
    };
    diag_.ms_edges = ms(t0, t1);
    diag_.ms_registration = ms(t1, t2);
    diag_.ms_solve = ms(t2, t3);
    diag_.ms_total = ms(t0, t3);
    return diag_;
  }

 private:
  // Per camera: its edge detector, and per opening its region of interest, whether it is
  // occluded and each point's visibility.
  struct View {
    std::unique_ptr<EdgeDetector<Scalar>> detector;
    InputCheck<Scalar> check;              // this camera's input history
    bool usable = true;                    // this frame's cloud is used
    const std::uint8_t* mask = nullptr;    // this frame's foreign mask (null: none or ignored)
    PinholeIntrinsics<Scalar> intrinsics;  // this frame's (fitted on kIntrinsicsMismatch)
    std::vector<PixelRect> rects;
    std::vector<char> occluded;
    std::vector<int> occluded_points;
    std::vector<char> out_of_view;  // fewer than min_in_view_fraction of the points in the image
    std::vector<std::vector<PointVisibility>> visibility;
  };

  // Sizes the per-frame buffers for `garment` (allocates only when the garment changes).
  void prepare(const Garment<Scalar>& garment) {
    const std::size_t n_open = std::size_t(garment.opening_count());
    diag_.openings.assign(n_open, OpeningDiagnostics<Scalar>{});
    diag_.edge_pixels = 0;
    diag_.occluded_openings = 0;
    diag_.cameras = int(cameras_.size());
    const auto size_all = [&](std::vector<std::vector<PointVisibility>>& v) {
      v.resize(n_open);
      for (std::size_t k = 0; k < n_open; ++k)
        v[k].assign(std::size_t(garment.opening(Index(k)).component.count),
                    PointVisibility::Unknown);
    };
    size_all(visibility_);
    for (View& view : views_) {
      view.rects.assign(n_open, PixelRect{});
      view.occluded.assign(n_open, 0);
      view.occluded_points.assign(n_open, 0);
      view.out_of_view.assign(n_open, 0);
      size_all(view.visibility);
    }
    if (velocity_.cols() != Index(n_open)) {
      velocity_ = Points3<Scalar>::Zero(3, Index(n_open));
      previous_ = Points3<Scalar>::Zero(3, Index(n_open));
      for (std::size_t k = 0; k < n_open; ++k)
        previous_.col(Index(k)) = garment.opening_center(Index(k));
    }
  }

  // Every camera's input (InputCheck): used or not, with which intrinsics and mask; the
  // frame number; the faults into diag_. Keeps the garment's positions for check_result().
  template <class Cloud>
  void check_inputs(const Garment<Scalar>& garment, const CameraFrame<Cloud>* frames,
                    std::size_t count) {
    snapshot_ = garment.store().positions();
    diag_.faults = kFaultNone;
    diag_.cameras_used = 0;
    bool frozen = count > 0;
    for (std::size_t c = 0; c < count; ++c) {
      View& view = views_[c];
      const CameraFrame<Cloud>& f = frames[c];
      const EdgeDetectorSettings<Scalar>& edges = cameras_[c].edges;
      const InputStatus<Scalar> st = view.check.check(*f.cloud, cameras_[c].intrinsics,
                                                      edges.use_table ? &edges.table : nullptr);
      view.usable = st.usable;
      view.intrinsics = st.intrinsics;
      diag_.faults |= st.faults;
      diag_.cameras_used += st.usable ? 1 : 0;
      frozen = frozen && (st.faults & kFrozenInput) != 0;
      const bool sized = f.foreign_width != 0 || f.foreign_height != 0;
      const bool fits = !sized || (Index(f.foreign_width) == cloud_width(*f.cloud) &&
                                   Index(f.foreign_height) == cloud_height(*f.cloud));
      view.mask = fits ? f.foreign : nullptr;
      if (f.foreign && !fits) diag_.faults |= kMaskIgnored;
    }
    frozen_frames_ = frozen ? frozen_frames_ + 1 : 0;
    diag_.frozen_frames = frozen_frames_;
    diag_.frames_dropped = 0;
    if (next_frame_number_ >= 0) {
      if (frame_number_ >= 0 && next_frame_number_ > frame_number_ + 1) {
        diag_.frames_dropped = int(std::min<std::int64_t>(next_frame_number_ - frame_number_ - 1,
                                                          std::numeric_limits<int>::max()));
        diag_.faults |= kFramesDropped;
      }
      frame_number_ = next_frame_number_;
      next_frame_number_ = -1;
    }
  }

  // After the step: a non-finite model point puts the garment back as it was before the frame
  // (kModelRestored); the runs of frames without edges per opening, and kNoEdges.
  void check_result(Garment<Scalar>& garment) {
    if (!garment.store().positions().allFinite()) {
      garment.store().positions() = snapshot_;
      diag_.faults |= kModelRestored;
      diag_.constraint_violation = garment.max_violation();
      velocity_.setZero();
      for (Index k = 0; k < previous_.cols(); ++k)
        previous_.col(k) = garment.opening_center(k);
    }
    const std::size_t n = diag_.openings.size();
    if (no_edge_frames_.size() != n) no_edge_frames_.assign(n, 0);
    bool any_edges = false;
    for (std::size_t k = 0; k < n; ++k) {
      OpeningDiagnostics<Scalar>& od = diag_.openings[k];
      const bool edges = od.edge_points >= settings_.min_edge_points;
      no_edge_frames_[k] = edges ? 0 : no_edge_frames_[k] + 1;
      od.frames_without_edges = no_edge_frames_[k];
      any_edges = any_edges || edges;
    }
    if (!any_edges && n > 0) diag_.faults |= kNoEdges;
  }

  // (u, v) rounded to the pixel (ui, vi), when that lies at least r pixels inside a W x H
  // image (far-away projections are rejected before rounding, which would overflow).
  static bool pixel_in_image(Scalar u, Scalar v, int W, int H, int r, int& ui, int& vi) {
    if (!(std::abs(u) < Scalar(1e7) && std::abs(v) < Scalar(1e7))) return false;
    ui = int(std::lround(u));
    vi = int(std::lround(v));
    return ui - r >= 0 && vi - r >= 0 && ui + r < W && vi + r < H;
  }

  // 0. constant-velocity prediction
  void predict(Garment<Scalar>& garment) const {
    if (!(settings_.prediction > Scalar(0))) return;
    for (Index k = 0; k < garment.opening_count(); ++k) {
      auto P = garment.opening(k).component.points(garment.store());
      P.colwise() += settings_.prediction * velocity_.col(k);
    }
  }

  // 1. camera c: each opening's region of interest, on-off occlusion, point visibility
  template <class Cloud>
  void project_model(const Garment<Scalar>& garment, std::size_t c, const Cloud& cloud,
                     const std::uint8_t* foreign) {
    View& view = views_[c];
    const auto& K = view.intrinsics;
    const int W = int(cloud_width(cloud)), H = int(cloud_height(cloud));
    for (std::size_t k = 0; k < view.rects.size(); ++k) {
      const auto P = garment.opening(Index(k)).component.points(garment.store());
      Scalar umin = std::numeric_limits<Scalar>::infinity(), vmin = umin, umax = -umin,
             vmax = -umin, zmin = umin;
      int in_front = 0, in_image = 0;
      for (Index i = 0; i < P.cols(); ++i) {
        const Vec3<Scalar> pc = to_camera(c, P.col(i));
        Scalar u, v;
        if (!K.project(pc, u, v)) continue;
        umin = std::min(umin, u);
        umax = std::max(umax, u);
        vmin = std::min(vmin, v);
        vmax = std::max(vmax, v);
        zmin = std::min(zmin, pc(2));
        int ui, vi;
        if (!pixel_in_image(u, v, W, H, 0, ui, vi)) continue;
        ++in_image;
        Scalar zo = Scalar(CloudTraits<Cloud>::point(cloud, ui, vi)(2));
        if (!(std::abs(zo) < kMaxDepth)) zo = std::numeric_limits<Scalar>::quiet_NaN();  // no depth
        if (zo > Scalar(0)) {  // NaN (no depth) leaves the point Unknown
          view.visibility[k][std::size_t(i)] =
              zo < pc(2) - settings_.visibility_margin   ? PointVisibility::Hidden
              : zo > pc(2) + settings_.visibility_margin ? PointVisibility::Free
                                                         : PointVisibility::Visible;
        }
        if (foreign && !foreign[std::size_t(vi) * std::size_t(W) + std::size_t(ui)]) continue;
        if (zo > Scalar(0) && zo < pc(2) - settings_.occlusion_margin) ++in_front;
      }
      view.occluded_points[k] = in_front;
      view.occluded[k] = in_front >= settings_.occlusion_min_points &&
                         Scalar(in_front) >= settings_.occlusion_min_fraction * Scalar(P.cols());
      view.out_of_view[k] = Scalar(in_image) < settings_.min_in_view_fraction * Scalar(P.cols());
      PixelRect r{};
      if (!view.occluded[k] && !view.out_of_view[k] &&
          zmin < std::numeric_limits<Scalar>::infinity()) {
        const Scalar margin = settings_.range * K.fx / zmin + Scalar(2);
        r.x0 = int(std::max(Scalar(0), std::floor(umin - margin)));
        r.y0 = int(std::max(Scalar(0), std::floor(vmin - margin)));
        r.x1 = int(std::min(Scalar(W), std::ceil(umax + margin) + Scalar(1)));
        r.y1 = int(std::min(Scalar(H), std::ceil(vmax + margin) + Scalar(1)));
        if (r.empty()) r = PixelRect{};
      }
      view.rects[k] = r;
    }
  }

  // An opening is occluded when every camera finds it occluded; a point's visibility is
  // the most informative of the cameras' (Visible, then Free, then Hidden).
  void fuse_occlusion_and_visibility(const Garment<Scalar>& garment) {
    for (std::size_t k = 0; k < diag_.openings.size(); ++k) {
      OpeningDiagnostics<Scalar>& od = diag_.openings[k];
      od.occluded = diag_.cameras_used > 0;  // by every camera used
      od.out_of_view = diag_.cameras_used > 0;
      for (const View& view : views_) {
        if (!view.usable) continue;
        od.occluded = od.occluded && view.occluded[k];
        od.out_of_view = od.out_of_view && view.out_of_view[k];
        od.occluded_points += view.occluded_points[k];
      }
      if (od.occluded) ++diag_.occluded_openings;
      const auto& bc = garment.opening(Index(k)).component;
      for (std::size_t i = 0; i < visibility_[k].size(); ++i) {
        PointVisibility best = PointVisibility::Unknown;
        for (const View& view : views_) {
          if (!view.usable) continue;
          const PointVisibility v = view.visibility[k][i];
          if (rank(v) > rank(best)) best = v;
        }
        visibility_[k][i] = best;
        od.visible_points += best == PointVisibility::Visible ? 1 : 0;
        od.hidden_points += best == PointVisibility::Hidden ? 1 : 0;
        od.held_points += garment.is_held(bc.first + Index(i)) ? 1 : 0;
      }
    }
  }
  static int rank(PointVisibility v) {
    switch (v) {
      case PointVisibility::Visible:
        return 3;
      case PointVisibility::Free:
        return 2;
      case PointVisibility::Hidden:
        return 1;
      case PointVisibility::Unknown:
        return 0;
    }
    return 0;
  }

  // 3. opening k: edge points of every camera in range, reverse ICP, Voronoi step, free space
  template <class Cloud>
  void register_and_deform(Garment<Scalar>& garment, std::size_t k,
                           const CameraFrame<Cloud>* frames, std::size_t count) {
    OpeningDiagnostics<Scalar>& od = diag_.openings[k];
    auto P = garment.opening(Index(k)).component.points(garment.store());
    const int m = gather_edges(P, k, frames);
    od.edge_points = m;
    bool voronoi_ran = false;
    const bool trust_grasp = od.held_points > 0 && settings_.grasp_trust_length > Scalar(0);
    if (m >= settings_.min_edge_points) {
      const auto E = edge_buffer_.leftCols(m);
      if (settings_.use_icp && !trust_grasp) register_rigidly(P, E, od);
      if (settings_.use_voronoi) {
        od.voronoi_moved = voronoi(P, E, k);
        if (trust_grasp) damp_near_grasp(garment, k, P);
        od.moved = od.moved || od.voronoi_moved > 0;
        voronoi_ran = true;
      }
      keep_resting_down(garment, k, P);
    }
    if (settings_.free_space_margin > Scalar(0))
      for (std::size_t c = 0; c < count; ++c) {
        if (!views_[c].usable) continue;
        // only points without edges of their own: an edge is positive evidence
        od.free_space_moved +=
            free_space_step(c, P, *frames[c].cloud, voronoi_ran ? voronoi_.counts.data() : nullptr);
      }
    od.moved = od.moved || od.free_space_moved > 0;
  }

  // The edge points of opening k within `range` of its points P, from every camera that does
  // not find it occluded, into edge_buffer_ (model frame; a regular subsample of at most
  // `max_edge_points`). Edge pixels on or next to another object (the camera's foreign mask,
  // `foreign_edge_margin` pixels around it) are that object's outline, not the garment's, and
  // are skipped. Returns their number.
  template <class DP, class Cloud>
  int gather_edges(const Eigen::MatrixBase<DP>& P, std::size_t k,
                   const CameraFrame<Cloud>* /* frames: their masks are views_[c].mask */) {
    const Scalar range2 = settings_.range * settings_.range;
    const auto usable = [&](std::size_t c, std::int32_t pixel) {
      const std::uint8_t* mask = views_[c].mask;
      if (!mask || settings_.foreign_edge_margin < 0) return true;
      const int W = int(views_[c].detector->width()), H = int(views_[c].detector->height());
      const int x = int(pixel % W), y = int(pixel / W), r = settings_.foreign_edge_margin;
      for (int yy = std::max(0, y - r); yy <= std::min(H - 1, y + r); ++yy)
        for (int xx = std::max(0, x - r); xx <= std::min(W - 1, x + r); ++xx)
          if (mask[std::size_t(yy) * std::size_t(W) + std::size_t(xx)]) return false;
      return true;
    };
    // one test per edge pixel: those in range, (camera, pixel) in accepted_, then a regular
    // subsample of them (stride) to at most max_edge_points
    std::size_t pixels = 0;  // at most one edge per pixel: sized once per image size
    for (const View& view : views_)
      pixels += std::size_t(view.detector->width()) * std::size_t(view.detector->height());
    if (accepted_.size() < pixels) accepted_.resize(pixels);
    // the model's bounding box grown by `range`: most edges out of range fail on it
    const Vec3<Scalar> lo = P.rowwise().minCoeff().array() - settings_.range,
                       hi = P.rowwise().maxCoeff().array() + settings_.range;
    std::size_t in_range = 0;
    for (std::size_t c = 0; c < views_.size(); ++c) {
      if (!views_[c].usable || views_[c].occluded[k]) continue;
      const EdgeDetector<Scalar>& det = *views_[c].detector;
      const std::int32_t* px = det.edges(k);
      for (std::size_t e = 0, n = det.edge_count(k); e < n; ++e)
        if (usable(c, px[e]) && in_range_of(c, P, lo, hi, px[e], range2))
          accepted_[in_range++] = AcceptedEdge{std::uint32_t(c), px[e]};
    }
    const std::size_t cap = std::size_t(settings_.max_edge_points);
    const std::size_t stride = in_range > cap ? (in_range + cap - 1) / cap : 1;
    int m = 0;
    for (std::size_t a = 0; a < in_range && m < settings_.max_edge_points; a += stride) {
      const AcceptedEdge& ae = accepted_[a];
      edge_buffer_.col(m++) = to_model(ae.camera, views_[ae.camera].detector->edge_point(ae.pixel));
    }
    return m;
  }

  // Reverse ICP of P onto the edges E; the motion is kept only when it explains the edges
  // clearly better (edges of several structures, a partly visible rim: the Voronoi step
  // alone follows them).
  template <class DP, class DE>
  void register_rigidly(Eigen::MatrixBase<DP>& P, const Eigen::MatrixBase<DE>& E,
                        OpeningDiagnostics<Scalar>& od) {
    IcpSettings<Scalar> icp = settings_.icp;
    if (!(icp.max_distance > Scalar(0))) icp.max_distance = settings_.range;
    if (backup_.cols() < P.cols()) backup_.resize(3, P.cols());
    backup_.leftCols(P.cols()) = P;
    const IcpResult<Scalar> res = reverse_icp<Scalar>(P, E, icp);
    od.icp_rms_before = res.rms_before;
    od.icp_rms_after = res.rms_after;
    const Scalar angle = Eigen::AngleAxis<Scalar>(res.rotation).angle();
    const bool accept = res.moved &&
                        res.rms_after <= settings_.icp_min_improvement * res.rms_before &&
                        angle <= settings_.icp_max_rotation;
    if (!accept) {
      P = backup_.leftCols(P.cols());
      od.icp_rms_after = od.icp_rms_before;
    }
    od.icp_accepted = accept;
    od.moved = od.moved || accept;
  }

  // The Voronoi step of opening k (backup_ keeps the points before it); Hidden points keep
  // their place when `hidden_points_ignore_edges` (their regions' edges belong to the surface
  // in front).
  template <class DP, class DE>
  int voronoi(Eigen::MatrixBase<DP>& P, const Eigen::MatrixBase<DE>& E, std::size_t k) {
    const bool keep_hidden = settings_.hidden_points_ignore_edges;
    if (backup_.cols() < P.cols()) backup_.resize(3, P.cols());
    backup_.leftCols(P.cols()) = P;
    int moved = int(voronoi_step<Scalar>(P, E, settings_.voronoi_gain, voronoi_, settings_.range,
                                         settings_.voronoi_shell));
    if (keep_hidden)
      for (Index i = 0; i < P.cols(); ++i)
        if (visibility_[k][std::size_t(i)] == PointVisibility::Hidden &&
            voronoi_.counts[std::size_t(i)] > 0) {
          P.col(i) = backup_.col(i);
          --moved;
        }
    return moved;
  }

  // Grasp trust: the Voronoi motion of opening k's points P (from backup_) scaled by
  // 1 - exp(-d^2 / 2L^2), d the distance (before the step) to the nearest held point.
  template <class DP>
  void damp_near_grasp(const Garment<Scalar>& garment, std::size_t k, Eigen::MatrixBase<DP>& P) {
    const Index first = garment.opening(Index(k)).component.first, n = P.cols();
    const Scalar L = settings_.grasp_trust_length;
    if (held_d2_.size() < n) held_d2_.resize(n);
    auto d2 = held_d2_.head(n);
    d2.setConstant(std::numeric_limits<Scalar>::infinity());
    for (Index j = 0; j < n; ++j)  // each held point once (is_held() scans the grasps)
      if (garment.is_held(first + j))
        for (Index i = 0; i < n; ++i)
          d2(i) = std::min(d2(i), (backup_.col(i) - backup_.col(j)).squaredNorm());
    for (Index i = 0; i < n; ++i) {
      const Scalar keep = std::exp(-d2(i) / (Scalar(2) * L * L));
      P.col(i) -= keep * (P.col(i) - backup_.col(i));
    }
  }

  // Resting points in the vision step: the motion by ICP and Voronoi (from snapshot_, the
  // positions before the frame) of opening k's points P that rest on the table keeps only its
  // part along the table (see `table_contact`).
  template <class DP>
  void keep_resting_down(const Garment<Scalar>& garment, std::size_t k, Eigen::MatrixBase<DP>& P) {
    Vec3<Scalar> n, p0;
    if (!(settings_.table_contact > Scalar(0)) || !table_plane(n, p0)) return;
    const Index first = garment.opening(Index(k)).component.first;
    for (Index i = 0; i < P.cols(); ++i) {
      if (!resting_[std::size_t(first + i)]) continue;
      const Scalar up = n.dot(P.col(i) - snapshot_.col(first + i));
      if (up > Scalar(0)) P.col(i) -= up * n;
    }
  }

  // What camera c sees at model point p: a surface farther than it by more than
  // `free_space_margin` at every pixel within `free_space_window` of its projection (Through,
  // `nearest` the nearest of them), a surface within `visibility_margin` of it at its pixel
  // (On), or neither (Other).
  enum class Sight { Through, On, Other };
  template <class Cloud>
  Sight sight(std::size_t c, const Vec3<Scalar>& pc, const Cloud& cloud, Scalar* nearest) const {
    const auto& K = views_[c].intrinsics;
    const int W = int(cloud_width(cloud)), H = int(cloud_height(cloud)),
              r = settings_.free_space_window;
    Scalar u, v;
    int ui, vi;
    if (!K.project(pc, u, v) || !pixel_in_image(u, v, W, H, r, ui, vi)) return Sight::Other;
    Scalar zmin = std::numeric_limits<Scalar>::infinity();
    bool through = true;
    for (int y = vi - r; y <= vi + r && through; ++y)
      for (int x = ui - r; x <= ui + r; ++x) {
        const Scalar z = Scalar(CloudTraits<Cloud>::point(cloud, x, y)(2));
        // any missing or nearer pixel vetoes: NaN (no depth), a depth beyond kMaxDepth (Inf,
        // garbage)
        if (!(z > pc(2) + settings_.free_space_margin) || !(z < kMaxDepth)) {
          through = false;
          break;
        }
        zmin = std::min(zmin, z);
      }
    if (through) {
      if (nearest) *nearest = zmin;
      return Sight::Through;
    }
    const Scalar zc = Scalar(CloudTraits<Cloud>::point(cloud, ui, vi)(2));
    return std::abs(zc - pc(2)) <= settings_.visibility_margin ? Sight::On : Sight::Other;
  }

  // Empty grasps: counts, per grasp id, the consecutive frames in which the cameras see
  // through its points, and lets go of those at `empty_grasp_frames` (released_grasps).
  template <class Cloud>
  void release_empty_grasps(Garment<Scalar>& garment, const CameraFrame<Cloud>* frames,
                            std::size_t count) {
    diag_.released_grasps.clear();
    if (settings_.empty_grasp_frames <= 0) return;
    for (auto& run : empty_runs_)
      run.held = run.through = run.seen = 0;
    const auto& x = garment.store().positions();
    for (const auto& g : garment.solver().template constraints<GraspConstraint<Scalar>>()) {
      EmptyRun* run = nullptr;
      for (auto& r : empty_runs_)
        if (r.id == g.grasp_id) run = &r;
      if (!run) {
        empty_runs_.push_back(EmptyRun{g.grasp_id, 0, 0, 0, 0});
        run = &empty_runs_.back();
      }
      ++run->held;
      bool through = false, seen = false;
      for (std::size_t c = 0; c < count; ++c) {
        if (!views_[c].usable) continue;
        const Sight v = sight(c, to_camera(c, x.col(g.particle_index)), *frames[c].cloud, nullptr);
        through = through || v == Sight::Through;
        seen = seen || v == Sight::On;
      }
      run->through += through ? 1 : 0;
      run->seen += seen ? 1 : 0;
    }
    for (auto& run : empty_runs_) {
      const bool empty = run.held > 0 && run.seen == 0 && 2 * run.through >= run.held;
      run.frames = empty ? run.frames + 1 : 0;
      if (run.frames >= settings_.empty_grasp_frames) {
        garment.release(run.id);
        diag_.released_grasps.push_back(run.id);
        run.frames = 0;
      }
    }
  }

  // Camera 0's table plane in the model frame: unit normal `n` (up, toward the camera) and a
  // point `p0`. False when there is no usable table plane.
  bool table_plane(Vec3<Scalar>& n, Vec3<Scalar>& p0) const {
    const auto& table = cameras_[0].edges.table;
    if (!cameras_[0].edges.use_table) return false;
    n = cameras_[0].rotation * table.normal;
    const Scalar length = n.norm();
    if (!(length > Scalar(0)) || !table.point.allFinite()) return false;
    n /= length;
    p0 = to_model(0, table.point);
    if (n.dot(cameras_[0].translation - p0) < Scalar(0)) n = -n;  // up: toward the camera
    return true;
  }

  // Table support: every point of the garment below camera 0's table plane onto it.
  void support_on_table(Garment<Scalar>& garment) const {
    Vec3<Scalar> n, p0;
    if (!settings_.table_support || !table_plane(n, p0)) return;
    auto& x = garment.store().positions();
    for (Index i = 0; i < x.cols(); ++i) {
      const Scalar h = n.dot(x.col(i) - p0);
      if (h < Scalar(0)) x.col(i) -= h * n;
    }
  }

  // Resting points: which points are within `table_contact` of the table (resting_).
  void find_resting(const Garment<Scalar>& garment) {
    const auto& x = garment.store().positions();
    resting_.assign(std::size_t(x.cols()), 0);
    Vec3<Scalar> n, p0;
    if (!(settings_.table_contact > Scalar(0)) || !table_plane(n, p0)) return;
    for (Index i = 0; i < x.cols(); ++i)
      resting_[std::size_t(i)] =
          n.dot(x.col(i) - p0) <= settings_.table_contact && !garment.is_held(i);
  }

  // 4. the table support, then the constraint solve of the whole garment (openings, skeleton,
  // attachments, grasps): the solve, with its non-penetration and uncoiling, has the last word
  void solve(Garment<Scalar>& garment) {
    support_on_table(garment);
    const SolverStatistics<Scalar> stats = garment.solve(settings_.solver);
    diag_.constraint_violation = stats.max_violation_after;
    for (std::size_t k = 0; k < diag_.openings.size(); ++k) {
      const Vec3<Scalar> ctr = garment.opening_center(Index(k));
      // no vision, no motion estimate: an occluded opening is not extrapolated further
      velocity_.col(Index(k)) = diag_.openings[k].moved
                                    ? Vec3<Scalar>(ctr - previous_.col(Index(k)))
                                    : Vec3<Scalar>::Zero();
      previous_.col(Index(k)) = ctr;
    }
  }

  // Is edge pixel `pixel` of camera c within `range` of a model point (at its edge_point())?
  // [lo, hi]: the box of the points P grown by `range` (a quick rejection).
  template <class DP>
  bool in_range_of(std::size_t c, const Eigen::MatrixBase<DP>& P, const Vec3<Scalar>& lo,
                   const Vec3<Scalar>& hi, std::int32_t pixel, Scalar range2) const {
    const Vec3<Scalar> pc = views_[c].detector->edge_point(pixel);
    if (!pc.allFinite()) return false;
    const Vec3<Scalar> q = to_model(c, pc);
    if ((q.array() < lo.array()).any() || (q.array() > hi.array()).any()) return false;
    for (Index i = 0; i < P.cols(); ++i)  // any model point within range will do
      if ((P.col(i) - q).squaredNorm() <= range2) return true;
    return false;
  }

  // Model frame -> camera c's frame, and back (the camera poses of the settings).
  template <class DP>
  Vec3<Scalar> to_camera(std::size_t c, const Eigen::MatrixBase<DP>& p) const {
    return cameras_[c].rotation.transpose() * (Vec3<Scalar>(p) - cameras_[c].translation);
  }
  Vec3<Scalar> to_model(std::size_t c, const Vec3<Scalar>& pc) const {
    return cameras_[c].rotation * pc + cameras_[c].translation;
  }

  // The free-space step in camera c for the model points P (model frame) of one opening,
  // skipping the points with a non-zero `edge_counts` entry (when given); returns the number
  // moved.
  template <class DP, class Cloud>
  int free_space_step(std::size_t c, Eigen::MatrixBase<DP>& P, const Cloud& cloud,
                      const int* edge_counts) const {
    int moved = 0;
    for (Index i = 0; i < P.cols(); ++i) {
      if (edge_counts && edge_counts[i] > 0) continue;
      const Vec3<Scalar> pc = to_camera(c, P.col(i));
      Scalar nearest;
      if (sight(c, pc, cloud, &nearest) != Sight::Through) continue;
      const Scalar scale = Scalar(1) + settings_.free_space_gain * (nearest - pc(2)) / pc(2);
      P.col(i) = to_model(c, pc * scale);
      ++moved;
    }
    return moved;
  }

  static constexpr Scalar kMaxDepth = Scalar(InputCheck<Scalar>::kMaxDepth);
  TrackerSettings<Scalar> settings_;
  std::int64_t frame_number_ = -1, next_frame_number_ = -1;  // set_frame_number()
  int frozen_frames_ = 0;
  std::vector<int> no_edge_frames_;  // per opening: OpeningDiagnostics::frames_without_edges
  Points3<Scalar> snapshot_;         // the garment's positions before this frame
  std::vector<TrackerCamera<Scalar>> cameras_;  // camera 0 from the settings' fields, then more
  std::vector<View> views_;                     // one per camera
  std::vector<std::vector<PointVisibility>> visibility_;  // per opening and point, fused
  FrameDiagnostics<Scalar> diag_;
  Points3<Scalar> edge_buffer_, backup_;
  std::vector<char> resting_;  // per store point: it rests on the table (table_contact)
  struct AcceptedEdge {        // gather_edges(): an edge pixel in range, and its camera
    std::uint32_t camera;
    std::int32_t pixel;
  };
  std::vector<AcceptedEdge> accepted_;
  struct EmptyRun {  // release_empty_grasps(): one grasp id
    int id;
    int held, through, seen;  // its points this frame: all, seen through, seen on the surface
    int frames;               // consecutive frames seen through
  };
  std::vector<EmptyRun> empty_runs_;
  Eigen::Matrix<Scalar, Eigen::Dynamic, 1> held_d2_;  // damp_near_grasp(): squared distances
  Points3<Scalar> velocity_, previous_;               // per opening: centre motion and last centre
  VoronoiWorkspace<Scalar> voronoi_;
};

}  // namespace abcm::perception
