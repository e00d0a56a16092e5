// SPDX-License-Identifier: BSD-3-Clause
/// @file tracker.hpp
/// @brief The per-frame tracking loop of Sec. VII for a whole Garment: edges in the region of
/// interest of every opening, reverse ICP, the Voronoi step, on-off occlusion, and one
/// constraint solve for the openings and the skeleton.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <chrono>
#include <cmath>
#include <stdexcept>
#include <vector>

#include "../core/models/garment.hpp"
#include "edges.hpp"
#include "registration.hpp"

namespace abcm::perception {

/// @brief Settings of a Tracker. Lengths in metres.
template <class Scalar>
struct TrackerSettings {
  PinholeIntrinsics<Scalar> intrinsics;  ///< the camera
  /// Camera pose in the model frame: \f$ p_{model} = R\, p_{camera} + t \f$.
  Eigen::Matrix<Scalar, 3, 3> camera_rotation = Eigen::Matrix<Scalar, 3, 3>::Identity();
  Vec3<Scalar> camera_translation = Vec3<Scalar>::Zero();  ///< t of the camera pose
  EdgeDetectorSettings<Scalar> edges;  ///< edge detector (table plane in the camera frame)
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
  /// Constant-velocity prediction: before the vision step every opening is shifted by the
  /// motion of its centre in the previous frame (times this factor; 0 = off). Off by
  /// default: with sensor noise it feeds every spurious motion of a still opening into the
  /// next frame, and on the simulated scenes it did not pay for that on moving ones.
  Scalar prediction = Scalar(0);
  int min_edge_points = 8;    ///< fewer edge points: the opening is not moved by vision
  int max_edge_points = 600;  ///< more: a regular subsample is used (bounds the cost)
  /// An object closer to the camera than a model point by more than this crosses its view ray.
  Scalar occlusion_margin = Scalar(0.05);
  /// The opening counts as occluded (not moved by vision) when at least this many of its
  /// points are occluded...
  int occlusion_min_points = 2;
  /// ...and at least this fraction of them (0: any `occlusion_min_points` suffice; a hand
  /// holding the rim hides a few points without stopping the tracking of the rest).
  Scalar occlusion_min_fraction = Scalar(0.25);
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
  int edge_points = 0;                ///< edge points within range (used by ICP and Voronoi)
  int occluded_points = 0;            ///< model points whose view ray is crossed by another object
  bool occluded = false;              ///< the opening was not moved by vision (on-off occlusion)
  bool moved = false;                 ///< vision moved the opening
  Scalar icp_rms_before = Scalar(0);  ///< RMS edge-to-model distance before ICP (m)
  Scalar icp_rms_after = Scalar(0);   ///< ... after ICP (m; = before when rejected)
  bool icp_accepted = false;          ///< the ICP motion was kept
  int voronoi_moved = 0;              ///< model points moved by the Voronoi step
  int free_space_moved = 0;           ///< model points moved out of observed free space
};

/// @brief Per-frame diagnostics of a Tracker.
template <class Scalar>
struct FrameDiagnostics {
  std::vector<OpeningDiagnostics<Scalar>> openings;  ///< one per opening
  std::size_t edge_pixels = 0;              ///< edge pixels found in all regions of interest
  int occluded_openings = 0;                ///< openings not moved by vision
  Scalar constraint_violation = Scalar(0);  ///< largest violation after the solve
  double ms_edges = 0, ms_registration = 0, ms_solve = 0, ms_total = 0;  ///< timings
};

/// @brief Tracks every opening of a Garment (and, through its constraints, the skeleton) in
/// a stream of organized clouds.
///
/// Per frame and opening: project the model into the image; on-off occlusion (another
/// object in front of a model point by more than `occlusion_margin`: the opening is not
/// moved by vision); edges in the opening's region of interest; edge points within `range`
/// of the model; reverse ICP; the Voronoi step; then one constraint solve of the whole
/// garment. After the first frame of a given size no heap memory is allocated.
template <class Scalar_>
class Tracker {
 public:
  using Scalar = Scalar_;

  /// @throws std::invalid_argument for bad settings.
  explicit Tracker(const TrackerSettings<Scalar>& settings = {}) : detector_(settings.edges) {
    set_settings(settings);
  }

  /// Replaces the settings. @throws std::invalid_argument for bad values.
  void set_settings(const TrackerSettings<Scalar>& s) {
    if (!(s.range > Scalar(0)) || !(s.voronoi_gain >= Scalar(0) && s.voronoi_gain <= Scalar(1)) ||
        s.min_edge_points < 1 || s.max_edge_points < s.min_edge_points ||
        !(s.prediction >= Scalar(0) && s.prediction <= Scalar(1)) ||
        !(s.icp_min_improvement > Scalar(0)) || !(s.icp_max_rotation >= Scalar(0)) ||
        !(s.occlusion_margin > Scalar(0)) || s.occlusion_min_points < 1 ||
        !(s.free_space_margin >= Scalar(0)) ||
        !(s.free_space_gain > Scalar(0) && s.free_space_gain <= Scalar(1)) ||
        s.free_space_window < 0 || s.free_space_window > 16 ||
        !(s.occlusion_min_fraction >= Scalar(0) && s.occlusion_min_fraction <= Scalar(1)) ||
        !(s.intrinsics.fx > Scalar(0)) || !(s.intrinsics.fy > Scalar(0)) ||
        !s.camera_rotation.allFinite() || !s.camera_translation.allFinite())
      throw std::invalid_argument("abcm::perception::Tracker: bad settings");
    settings_ = s;
    detector_.set_settings(s.edges);
    edge_buffer_.resize(3, s.max_edge_points);
  }
  /// The settings.
  const TrackerSettings<Scalar>& settings() const { return settings_; }
  /// The edge detector (its buffers show the last frame's regions of interest).
  const EdgeDetector<Scalar>& edge_detector() const { return detector_; }
  /// Forgets the motion history (call when the garment model is re-initialised).
  void reset() {
    velocity_.resize(3, 0);
    previous_.resize(3, 0);
  }
  /// Diagnostics of the last frame.
  const FrameDiagnostics<Scalar>& diagnostics() const { return diag_; }

  /// @brief One tracking step of `garment` with the organized cloud of the current frame.
  /// @param cloud camera-frame organized cloud (OrganizedCloud, DepthImageCloud, any type of
  ///        the cloud concept of cloud_traits.hpp), of float or double points whatever
  ///        `Scalar` is.
  /// @param foreign optional width x height mask (row-major, non-zero = another object, e.g.
  ///        the robot's own arm rendered from its kinematics, or a skin-colour segmentation).
  ///        With a mask, only masked pixels in front of a model point occlude it, so the
  ///        garment's own cloth never freezes an opening; without one, any surface in front
  ///        by more than `occlusion_margin` does.
  template <class Cloud>
  const FrameDiagnostics<Scalar>& track(Garment<Scalar>& garment, const Cloud& cloud,
                                        const std::uint8_t* foreign = nullptr) {
    static_assert(check_cloud<Cloud>());
    using clock = std::chrono::steady_clock;
    const auto t0 = clock::now();
    const std::size_t n_open = std::size_t(garment.opening_count());
    if (diag_.openings.size() != n_open) diag_.openings.resize(n_open);
    if (rects_.size() != n_open) rects_.resize(n_open);
    if (velocity_.cols() != Index(n_open)) {
      velocity_ = Points3<Scalar>::Zero(3, Index(n_open));
      previous_ = Points3<Scalar>::Zero(3, Index(n_open));
      for (std::size_t k = 0; k < n_open; ++k)
        previous_.col(Index(k)) = garment.opening_center(Index(k));
    }
    // 0. constant-velocity prediction
    if (settings_.prediction > Scalar(0))
      for (std::size_t k = 0; k < n_open; ++k) {
        auto P = garment.opening(Index(k)).component.points(garment.store());
        P.colwise() += settings_.prediction * velocity_.col(Index(k));
      }
    diag_.occluded_openings = 0;
    const auto& K = settings_.intrinsics;
    const int W = int(cloud_width(cloud)), H = int(cloud_height(cloud));

    // 1. regions of interest and on-off occlusion
    for (std::size_t k = 0; k < n_open; ++k) {
      OpeningDiagnostics<Scalar>& od = diag_.openings[k];
      od = OpeningDiagnostics<Scalar>{};
      const auto P = garment.opening(Index(k)).component.points(garment.store());
      Scalar umin = std::numeric_limits<Scalar>::infinity(), vmin = umin, umax = -umin,
             vmax = -umin, zmin = umin;
      int in_front = 0;
      for (Index i = 0; i < P.cols(); ++i) {
        const Vec3<Scalar> pc = to_camera(P.col(i));
        Scalar u, v;
        if (!K.project(pc, u, v)) continue;
        umin = std::min(umin, u);
        umax = std::max(umax, u);
        vmin = std::min(vmin, v);
        vmax = std::max(vmax, v);
        zmin = std::min(zmin, pc(2));
        const int ui = int(std::lround(u)), vi = int(std::lround(v));
        if (ui < 0 || vi < 0 || ui >= W || vi >= H) continue;
        const Scalar zo = Scalar(CloudTraits<Cloud>::point(cloud, ui, vi)(2));
        if (foreign && !foreign[std::size_t(vi) * std::size_t(W) + std::size_t(ui)]) continue;
        if (zo > Scalar(0) && zo < pc(2) - settings_.occlusion_margin) ++in_front;
      }
      od.occluded_points = in_front;
      od.occluded = in_front >= settings_.occlusion_min_points &&
                    Scalar(in_front) >= settings_.occlusion_min_fraction * Scalar(P.cols());
      PixelRect r{};
      if (!od.occluded && zmin < std::numeric_limits<Scalar>::infinity()) {
        const Scalar margin = settings_.range * K.fx / zmin + Scalar(2);
        r.x0 = int(std::max(Scalar(0), std::floor(umin - margin)));
        r.y0 = int(std::max(Scalar(0), std::floor(vmin - margin)));
        r.x1 = int(std::min(Scalar(W), std::ceil(umax + margin) + Scalar(1)));
        r.y1 = int(std::min(Scalar(H), std::ceil(vmax + margin) + Scalar(1)));
        if (r.empty()) r = PixelRect{};
      }
      rects_[k] = r;
      if (od.occluded) ++diag_.occluded_openings;
    }

    // 2. edges in the regions of interest
    detector_.detect(cloud, K, rects_.data(), rects_.size());
    diag_.edge_pixels = detector_.edge_count();
    const auto t1 = clock::now();

    // 3. per opening: edge points in range, reverse ICP, Voronoi step, free space
    const Scalar range2 = settings_.range * settings_.range;
    IcpSettings<Scalar> icp = settings_.icp;
    if (!(icp.max_distance > Scalar(0))) icp.max_distance = settings_.range;
    for (std::size_t k = 0; k < n_open; ++k) {
      OpeningDiagnostics<Scalar>& od = diag_.openings[k];
      if (od.occluded) continue;
      auto P = garment.opening(Index(k)).component.points(garment.store());
      const std::size_t total = detector_.edge_count(k);
      const std::int32_t* px = detector_.edges(k);
      // first pass: count in range, to pick a regular subsample stride
      int m = 0;
      const std::size_t cap = std::size_t(settings_.max_edge_points);
      std::size_t in_range = 0;
      for (std::size_t e = 0; e < total; ++e)
        in_range += in_range_of(P, px[e], range2) ? 1 : 0;
      const std::size_t stride = in_range > cap ? (in_range + cap - 1) / cap : 1;
      std::size_t seen = 0;
      for (std::size_t e = 0; e < total && m < settings_.max_edge_points; ++e) {
        Vec3<Scalar> q;
        if (!in_range_of(P, px[e], range2, &q)) continue;
        if (seen++ % stride != 0) continue;
        edge_buffer_.col(m++) = q;
      }
      od.edge_points = m;
      bool voronoi_ran = false;
      if (m >= settings_.min_edge_points) {
        const auto E = edge_buffer_.leftCols(m);
        if (settings_.use_icp) {
          if (backup_.cols() < P.cols()) backup_.resize(3, P.cols());
          backup_.leftCols(P.cols()) = P;
          const IcpResult<Scalar> res = reverse_icp<Scalar>(P, E, icp);
          od.icp_rms_before = res.rms_before;
          od.icp_rms_after = res.rms_after;
          // A rigid motion that does not explain the edges clearly better (edges of several
          // structures, a partly visible rim) is rejected: the Voronoi step alone follows them.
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
        if (settings_.use_voronoi) {
          od.voronoi_moved =
              int(voronoi_step<Scalar>(P, E, settings_.voronoi_gain, voronoi_, settings_.range));
          od.moved = od.moved || od.voronoi_moved > 0;
          voronoi_ran = true;
        }
      }
      if (settings_.free_space_margin > Scalar(0)) {
        // only points without edges of their own: an edge is positive evidence
        od.free_space_moved =
            free_space_step(P, cloud, voronoi_ran ? voronoi_.counts.data() : nullptr);
        od.moved = od.moved || od.free_space_moved > 0;
      }
    }
    const auto t2 = clock::now();

    // 4. constraint solve of the whole garment (openings, skeleton, attachments)
    const SolverStatistics<Scalar> stats = garment.solve(settings_.solver);
    diag_.constraint_violation = stats.max_violation_after;
    for (std::size_t k = 0; k < n_open; ++k) {
      const Vec3<Scalar> c = garment.opening_center(Index(k));
      // no vision, no motion estimate: an occluded opening is not extrapolated further
      velocity_.col(Index(k)) = diag_.openings[k].moved ? Vec3<Scalar>(c - previous_.col(Index(k)))
                                                        : Vec3<Scalar>::Zero();
      previous_.col(Index(k)) = c;
    }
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
  // Is edge pixel `pixel` within `range` of a model point? Writes it in the model frame.
  template <class DP>
  bool in_range_of(const Eigen::MatrixBase<DP>& P, std::int32_t pixel, Scalar range2,
                   Vec3<Scalar>* out = nullptr) const {
    const Vec3<Scalar> pc = detector_.point(pixel);
    if (!pc.allFinite()) return false;
    const Vec3<Scalar> q = to_model(pc);
    Scalar d2;
    detail::nearest_point(P, q, d2);
    if (!(d2 <= range2)) return false;
    if (out) *out = q;
    return true;
  }

  // Model frame -> camera frame, and back (the camera pose of the settings).
  template <class DP>
  Vec3<Scalar> to_camera(const Eigen::MatrixBase<DP>& p) const {
    return settings_.camera_rotation.transpose() * (Vec3<Scalar>(p) - settings_.camera_translation);
  }
  Vec3<Scalar> to_model(const Vec3<Scalar>& pc) const {
    return settings_.camera_rotation * pc + settings_.camera_translation;
  }

  // The free-space step for the model points P (model frame) of one opening, skipping the
  // points with a non-zero `edge_counts` entry (when given); returns the number moved.
  template <class DP, class Cloud>
  int free_space_step(Eigen::MatrixBase<DP>& P, const Cloud& cloud, const int* edge_counts) const {
    const auto& K = settings_.intrinsics;
    const int W = int(cloud_width(cloud)), H = int(cloud_height(cloud)),
              r = settings_.free_space_window;
    int moved = 0;
    for (Index i = 0; i < P.cols(); ++i) {
      if (edge_counts && edge_counts[i] > 0) continue;
      const Vec3<Scalar> pc = to_camera(P.col(i));
      Scalar u, v;
      if (!K.project(pc, u, v)) continue;
      const int ui = int(std::lround(u)), vi = int(std::lround(v));
      if (ui - r < 0 || vi - r < 0 || ui + r >= W || vi + r >= H) continue;
      // the nearest surface seen around the projection; any missing or nearer pixel vetoes
      Scalar nearest = std::numeric_limits<Scalar>::infinity();
      bool through = true;
      for (int y = vi - r; y <= vi + r && through; ++y)
        for (int x = ui - r; x <= ui + r; ++x) {
          const Scalar z = Scalar(CloudTraits<Cloud>::point(cloud, x, y)(2));
          if (!(z > pc(2) + settings_.free_space_margin)) {  // NaN (no depth) vetoes too
            through = false;
            break;
          }
          nearest = std::min(nearest, z);
        }
      if (!through) continue;
      const Scalar scale = Scalar(1) + settings_.free_space_gain * (nearest - pc(2)) / pc(2);
      P.col(i) = to_model(pc * scale);
      ++moved;
    }
    return moved;
  }

  TrackerSettings<Scalar> settings_;
  EdgeDetector<Scalar> detector_;
  FrameDiagnostics<Scalar> diag_;
  std::vector<PixelRect> rects_;
  Points3<Scalar> edge_buffer_, backup_;
  Points3<Scalar> velocity_, previous_;  // per opening: centre motion and last centre
  VoronoiWorkspace<Scalar> voronoi_;
};

}  // namespace abcm::perception
