// SPDX-License-Identifier: BSD-3-Clause
/// @file input_check.hpp
/// @brief What the Tracker checks in every camera's cloud before it uses it: empty and
/// all-missing frames, infinite coordinates, a frozen sensor, points that do not match the
/// camera's intrinsics, a camera that is not where its calibration says (the table plane),
/// and a foreign mask of the wrong size. The faults are bits of FrameDiagnostics::faults
/// (docs/reliability.md, "The tracker under sensor faults").
#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

#include "../core/geometry/polygon.hpp"
#include "cloud_traits.hpp"
#include "organized_cloud.hpp"

namespace abcm::perception {

/// @brief Bits of FrameDiagnostics::faults: what the Tracker found wrong in one frame and
/// what it did about it.
enum TrackerFault : std::uint32_t {
  kFaultNone = 0,
  /// A camera's cloud is empty (0 x 0) or has no valid point: that camera is not used in this
  /// frame (no edges, no visibility, no free-space step); with no camera left, the model is
  /// moved only by the constraints (and grasps).
  kNoData = 1u << 0,
  /// Points with an infinite coordinate, NaN x or y with a depth, or a depth beyond
  /// InputCheck::kMaxDepth: treated as missing.
  kInvalidPoints = 1u << 1,
  /// The missing depth is scattered all over the frame (most valid points have a missing
  /// neighbour: a failing sensor, interference), so every hole would be a depth edge: that
  /// camera is not used in this frame.
  kSparseData = 1u << 9,
  /// A camera's cloud is identical to its previous one (a repeated frame, a frozen sensor):
  /// tracked as usual (the same data again is no new evidence, and no harm);
  /// FrameDiagnostics::frozen_frames counts how long it lasts.
  kFrozenInput = 1u << 2,
  /// The points do not project onto their own pixels with the camera's intrinsics. A wrong
  /// intrinsic (a cloud of the size of the camera's first one): the intrinsics fitted to the
  /// cloud (IntrinsicsFit) are used in this frame, and when none fit the camera is not used.
  /// A cloud of another size than the camera's first (another resolution, a crop): the
  /// camera is not used in this frame.
  kIntrinsicsMismatch = 1u << 3,
  /// With a table plane (EdgeDetectorSettings::use_table), far fewer points lie on it than in
  /// the camera's first frame: the camera is not where its pose says (bumped, moved); it is
  /// not used in this frame.
  kCameraMoved = 1u << 4,
  /// A foreign mask whose size is not the cloud's (CameraFrame::foreign_width, height): it
  /// is ignored, the frame is tracked as without a mask.
  kMaskIgnored = 1u << 5,
  /// No opening had `min_edge_points` edge points: vision moved nothing but by free space.
  kNoEdges = 1u << 6,
  /// Frame numbers given (Tracker::set_frame_number()) and frames are missing since the last
  /// one (FrameDiagnostics::frames_dropped); tracked as usual.
  kFramesDropped = 1u << 7,
  /// The step left a non-finite model point: the garment is put back as it was before.
  kModelRestored = 1u << 8,
};

/// @brief The name of fault bit `f` ("no_data", "frozen_input", ...; "" for none or several).
inline const char* fault_name(std::uint32_t f) {
  switch (f) {
    case kNoData:
      return "no_data";
    case kInvalidPoints:
      return "invalid_points";
    case kSparseData:
      return "sparse_data";
    case kFrozenInput:
      return "frozen_input";
    case kIntrinsicsMismatch:
      return "intrinsics_mismatch";
    case kCameraMoved:
      return "camera_moved";
    case kMaskIgnored:
      return "mask_ignored";
    case kNoEdges:
      return "all_openings_without_edges";
    case kFramesDropped:
      return "frames_dropped";
    case kModelRestored:
      return "model_restored";
    default:
      return "";
  }
}

/// @brief The result of InputCheck::check() for one camera and frame.
template <class Scalar>
struct InputStatus {
  std::uint32_t faults = kFaultNone;     ///< TrackerFault bits
  bool usable = true;                    ///< the tracker may use this camera's cloud
  PinholeIntrinsics<Scalar> intrinsics;  ///< the intrinsics to use (fitted on a mismatch)
  int samples = 0;                       ///< pixels sampled
  int valid = 0;                         ///< ... with a valid point
  Scalar reprojection_px = Scalar(0);    ///< mean distance of a point's projection to its pixel
  Scalar table_fraction = Scalar(-1);    ///< fraction of valid samples on the table (-1: none)
};

/// @brief Checks one camera's clouds, frame after frame, on a grid of about 64 x 48 pixels
/// (a fixed cost, about 3000 points). Keeps the previous frame's samples (frozen input) and
/// the first frame's table fraction. Allocates only when the cloud size changes.
template <class Scalar>
class InputCheck {
 public:
  /// Depth (m) beyond which a point is invalid: no depth sensor measures that far, and the
  /// free-space step would move model points there.
  static constexpr double kMaxDepth = 100.0;
  /// Mean reprojection error (pixels) above which the intrinsics do not fit the cloud.
  static constexpr double kReprojectionTolerance = 1.0;
  /// A sample within this distance (m) of the calibrated table plane is on the table.
  static constexpr double kTableDistance = 0.01;
  /// The camera moved when the table fraction falls below this fraction of the first frame's.
  static constexpr double kTableDrop = 0.5;
  /// ...provided the first frame had at least this fraction on the table.
  static constexpr double kTableMinimum = 0.2;
  /// The data are sparse when more than this fraction of the valid samples have a missing
  /// right or lower neighbour (a few percent in a Kinect frame: the rims of its holes).
  static constexpr double kScatteredFraction = 0.3;

  /// Forgets the previous frame and the table reference.
  void reset() {
    has_previous_ = false;
    width_ = height_ = -1;
    table_reference_ = Scalar(-1);
  }

  /// @brief Checks `cloud` against intrinsics `K` and (when `table` is given) the table
  /// plane in the camera frame.
  template <class Cloud>
  InputStatus<Scalar> check(const Cloud& cloud, const PinholeIntrinsics<Scalar>& K,
                            const Plane<Scalar>* table) {
    InputStatus<Scalar> st;
    st.intrinsics = K;
    const Index W = cloud_width(cloud), H = cloud_height(cloud);
    if (W <= 0 || H <= 0) {
      st.faults |= kNoData;
      st.usable = false;
      return st;
    }
    const Index su = std::max<Index>(1, W / 64), sv = std::max<Index>(1, H / 48);
    const std::size_t n = std::size_t((W + su - 1) / su) * std::size_t((H + sv - 1) / sv);
    const bool same_size = previous_.size() == n;
    if (!same_size) previous_.assign(n, Scalar(0));
    bool frozen = same_size && has_previous_, any_valid = false;
    double error = 0;
    int on_table = 0, scattered = 0;
    std::size_t i = 0;
    for (Index v = 0; v < H; v += sv)
      for (Index u = 0; u < W; u += su, ++i) {
        const Vec3<Scalar> p = cloud_point<Scalar>(cloud, u, v);
        const Scalar z = p(2);
        frozen = frozen && (z == previous_[i] || (z != z && previous_[i] != previous_[i]));
        previous_[i] = z;
        ++st.samples;
        if (!p.allFinite() || !(z < Scalar(kMaxDepth))) {
          if (std::isinf(p(0)) || std::isinf(p(1)) || z == z) st.faults |= kInvalidPoints;
          continue;
        }
        if (!(z > Scalar(0))) continue;
        ++st.valid;
        any_valid = true;
        scattered += (u + 1 < W && !valid(cloud_point<Scalar>(cloud, u + 1, v))) ||
                             (v + 1 < H && !valid(cloud_point<Scalar>(cloud, u, v + 1)))
                         ? 1
                         : 0;
        error += pixel_error(K, p, u, v);
        if (table && std::abs(table->signed_distance(p)) < Scalar(kTableDistance)) ++on_table;
      }
    has_previous_ = true;
    if (!any_valid) {
      st.faults |= kNoData;
      st.usable = false;
      return st;
    }
    if (frozen) st.faults |= kFrozenInput;
    if (scattered > kScatteredFraction * st.valid) {
      st.faults |= kSparseData;
      st.usable = false;
      return st;
    }
    st.reprojection_px = Scalar(error / st.valid);
    if (width_ < 0) {  // the camera's size
      width_ = W;
      height_ = H;
    }
    if (!(error / st.valid <= kReprojectionTolerance)) {
      st.faults |= kIntrinsicsMismatch;
      IntrinsicsFit fit;  // only on a mismatch: the same samples once more
      for (Index v = 0; v < H; v += sv)
        for (Index u = 0; u < W; u += su) {
          const Vec3<Scalar> p = cloud_point<Scalar>(cloud, u, v);
          if (valid(p)) fit.add(p, double(u), double(v));
        }
      st.usable = W == width_ && H == height_ && fit.solve(st.intrinsics) == nullptr &&
                  refit_error(cloud, st.intrinsics, su, sv) <= kReprojectionTolerance;
      if (!st.usable) return st;
    }
    if (table) {
      st.table_fraction = Scalar(on_table) / Scalar(st.valid);
      if (table_reference_ < Scalar(0)) table_reference_ = st.table_fraction;
      if (table_reference_ >= Scalar(kTableMinimum) &&
          st.table_fraction < Scalar(kTableDrop) * table_reference_) {
        st.faults |= kCameraMoved;
        st.usable = false;
      }
    }
    return st;
  }

 private:
  static bool valid(const Vec3<Scalar>& p) {
    return p.allFinite() && p(2) > Scalar(0) && p(2) < Scalar(kMaxDepth);
  }

  template <class DP>
  static double pixel_error(const PinholeIntrinsics<Scalar>& K, const Eigen::MatrixBase<DP>& p,
                            Index u, Index v) {
    Scalar pu, pv;
    if (!K.project(p, pu, pv)) return 1e9;
    const double du = double(pu) - double(u), dv = double(pv) - double(v);
    return std::sqrt(du * du + dv * dv);  // not std::hypot: this runs on 3072 samples a frame
  }

  // Mean reprojection error of the valid samples with intrinsics K.
  template <class Cloud>
  static double refit_error(const Cloud& cloud, const PinholeIntrinsics<Scalar>& K, Index su,
                            Index sv) {
    double error = 0;
    int count = 0;
    for (Index v = 0; v < cloud_height(cloud); v += sv)
      for (Index u = 0; u < cloud_width(cloud); u += su) {
        const Vec3<Scalar> p = cloud_point<Scalar>(cloud, u, v);
        if (!valid(p)) continue;
        error += pixel_error(K, p, u, v);
        ++count;
      }
    return count ? error / count : 1e9;
  }

  std::vector<Scalar> previous_;  // z of the last frame's samples
  bool has_previous_ = false;
  Index width_ = -1, height_ = -1;  // of the first cloud with data
  Scalar table_reference_ = Scalar(-1);
};

}  // namespace abcm::perception
