// SPDX-License-Identifier: BSD-3-Clause
/// @file rgbd.hpp
/// @brief Initialisation from one RGB-D frame (Sec. VI) to a Garment: the whole pipeline of
/// `abcm init` as a library call.
///
/// With a registered depth image and intrinsics: the table plane is fitted to the depth of
/// the pixels the colour segmentation calls background, the garment is segmented by height
/// above the table and colour, its outline is corrected onto the table plane, classified
/// against the priors, and the openings become 3D boundary components in a table frame
/// (z up, metres) together with the camera pose that a tracker needs. Colour only: the same
/// classification in (mirrored) pixel coordinates, without a 3D model. The segmentation is
/// refined by GrabCut (grabcut.hpp) when abcm is built with OpenCV.
#pragma once

#include <Eigen/Core>
#include <cmath>
#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <vector>

#include "../core/geometry/polygon.hpp"
#include "../core/models/garment.hpp"
#include "colour_segmentation.hpp"
#include "contour.hpp"
#include "grabcut.hpp"
#include "initialiser.hpp"
#include "segmentation.hpp"

namespace abcm::init {

/// @brief One RGB-D frame viewing the caller's memory (nothing is kept after the call).
/// @tparam Depth depth pixel type (`std::uint16_t` millimetres, `float` or `double` metres,
///         ...), scaled by `depth_scale`; 0 and non-finite values are missing depth.
template <class Depth = float>
struct RgbdFrame {
  int width = 0;                         ///< pixels per row (colour and depth alike)
  int height = 0;                        ///< rows
  const std::uint8_t* colour = nullptr;  ///< 8-bit colour, 3 bytes per pixel
  std::size_t colour_row_bytes = 0;      ///< bytes between rows (0: 3 * width)
  bool bgr = false;                      ///< bytes are b, g, r (OpenCV) instead of r, g, b
  const Depth* depth = nullptr;          ///< registered depth image, or null for colour only
  std::size_t depth_row_stride = 0;      ///< Depth elements between rows (0: width)
  double depth_scale = 1.0;              ///< metres per depth unit (0.001 for millimetres)
  double fx = 525;                       ///< pinhole focal length along u (pixels)
  double fy = 525;                       ///< pinhole focal length along v (pixels)
  double cx = 319.5;                     ///< principal point u (pixels)
  double cy = 239.5;                     ///< principal point v (pixels)
};

/// @brief The RGB-D frame of a rendered frame and its camera, duck-typed so that init does
/// not depend on sim: `frame.color` (`width`, `height`, r, g, b `data`), `frame.depth` (a
/// row-major float image in metres, NaN = missing, e.g. abcm::sim::Frame) and
/// `camera.intrinsics` (`fx`, `fy`, `cx`, `cy`, e.g. abcm::sim::Camera). Views their memory.
template <class Frame, class Camera>
RgbdFrame<float> rgbd_frame_from(const Frame& frame, const Camera& camera) {
  static_assert(std::is_same_v<std::decay_t<decltype(*frame.depth.data())>, float>,
                "abcm::init::rgbd_frame_from: the depth image must hold float metres");
  RgbdFrame<float> f;
  f.width = int(frame.color.width);
  f.height = int(frame.color.height);
  f.colour = frame.color.data.data();
  f.depth = frame.depth.data();
  f.fx = double(camera.intrinsics.fx);
  f.fy = double(camera.intrinsics.fy);
  f.cx = double(camera.intrinsics.cx);
  f.cy = double(camera.intrinsics.cy);
  return f;
}

/// @brief Camera-to-table transform: x_table = R x_camera + t (the table is the plane z = 0).
struct TablePose {
  Eigen::Matrix3d R = Eigen::Matrix3d::Identity();  ///< camera -> table rotation
  Eigen::Vector3d t = Eigen::Vector3d::Zero();      ///< camera -> table translation
};

/// @brief A TablePose from any camera type with `rotation` and `translation` (camera ->
/// table), e.g. abcm::sim::Camera.
template <class Camera>
TablePose table_pose_from(const Camera& cam) {
  TablePose p;
  p.R = cam.rotation.template cast<double>();
  p.t = cam.translation.template cast<double>();
  return p;
}

/// @brief Which segmentation initialise_rgbd() runs (Sec. VI, step 1).
enum class SegmentationMethod {
  Auto,         ///< GrabCut (grabcut.hpp) when abcm was built with OpenCV, else the colour models
  ColourModels  ///< the colour models of segmentation.hpp / colour_segmentation.hpp only
};

/// @brief Settings of initialise_rgbd().
struct RgbdInitSettings {
  SegmentationMethod method = SegmentationMethod::Auto;  ///< segmentation
  SegmentationSettings segmentation;                     ///< colour and height pre-segmentation
  GrabCutSettings grabcut;                               ///< GrabCut refinement
  OpeningSearchSettings openings;  ///< opening search (Eq. 25); colour only uses it as is
  Index points_per_opening = 32;   ///< points of each boundary component
  double skeleton_height = 0.01;   ///< skeleton above the table (m)
  /// Outline simplification (Douglas-Peucker) tolerance with depth (m, on the table).
  double tolerance_metric = 0.006;
  /// Without depth: the tolerance as a fraction of the traced outline's perimeter, so that
  /// the polygon does not depend on the image resolution or the garment's distance (0.004:
  /// 14 px on the 1280 x 1024 CloPeMa pants, whose openings are stable for 11-24 px; 6 mm
  /// on the table is 0.0016-0.0085 of the shipped templates' perimeters).
  double tolerance_relative = 0.004;
  /// With depth: OpeningSearchSettings::linearity on the perspective-corrected polygon (tuned
  /// on simulated scenes, `abcm evaluate-init --linearity`).
  double linearity_metric = 0.045;
  /// With depth: OpeningSearchSettings::refine (overlay refinement, fit-based choice among
  /// close priors). Colour only keeps `openings.refine` (off by default: on the real CloPeMa
  /// image it moves the openings by hundreds of pixels, see docs/initialisation.md).
  bool refine_metric = true;
  /// With depth: OpeningSearchSettings::size_weight (polygon and priors both in metres).
  double size_weight_metric = 0.1;
  /// A foreground mask computed elsewhere (e.g. another segmentation); null: abcm's own.
  const Mask* mask = nullptr;
  /// With depth: the camera's known pose above the table; unset: the table plane is fitted
  /// to the depth of the pixels the colour segmentation calls background.
  std::optional<TablePose> table;
  int table_sample_step = 2;  ///< every n-th pixel per direction samples the table plane
};

/// @brief The result of initialise_rgbd(): the classification, the segmentation, and with
/// depth the garment geometry on the table and the camera pose.
template <class Scalar>
struct RgbdInitialisation {
  InitialisationResult result;  ///< category, scores, openings and skeleton (polygon frame)
  bool metric = false;          ///< true with depth: `geometry` and the pose are defined
  Mask mask;                    ///< the foreground mask used
  std::string segmentation;     ///< "grabcut", "colour-models" or "given" (settings.mask)
  /// the mask reaches the image border: the garment is probably cut by it, and openings
  /// found along the border are where the image ends, not where the garment does
  bool touches_border = false;
  Eigen::Matrix2Xd polygon;  ///< the garment's outline polygon (polygon frame, Sec. VI)
  /// Table frame from camera frame: x_table = R x_camera + t. Give both to the tracker as
  /// its camera pose (TrackerSettings::camera_rotation = R, camera_translation = t).
  Eigen::Matrix<Scalar, 3, 3> table_from_camera_rotation = Eigen::Matrix<Scalar, 3, 3>::Identity();
  Vec3<Scalar> table_from_camera_translation = Vec3<Scalar>::Zero();  ///< t of the pose above
  GarmentGeometry<Scalar> geometry;  ///< openings and skeleton in the table frame (metric)
  double fx = 525;                   ///< the frame's focal length along u (pixels)
  double fy = 525;                   ///< the frame's focal length along v (pixels)
  double cx = 319.5;                 ///< the frame's principal point u (pixels)
  double cy = 239.5;                 ///< the frame's principal point v (pixels)

  /// Pixel (u, v) of a point of the polygon frame (table metres or mirrored pixels).
  Eigen::Vector2d to_pixel(const Eigen::Vector2d& q) const {
    if (!metric) return Eigen::Vector2d(q.x(), -q.y());
    const Eigen::Matrix3d R = table_from_camera_rotation.template cast<double>();
    const Eigen::Vector3d t = table_from_camera_translation.template cast<double>();
    const Eigen::Vector3d c = R.transpose() * (Eigen::Vector3d(q.x(), q.y(), 0) - t);
    return Eigen::Vector2d(fx * c.x() / c.z() + cx, fy * c.y() / c.z() + cy);
  }
  /// Polygon-frame point of pixel `px` (on the table plane with depth, mirrored without);
  /// false when its view ray misses the table.
  bool to_polygon_frame(const Eigen::Vector2d& px, Eigen::Vector2d& q) const {
    if (!metric) {
      q = Eigen::Vector2d(px.x(), -px.y());
      return true;
    }
    Eigen::Vector3d p = Eigen::Vector3d::Zero();
    if (!image_to_table(px.x(), px.y(), fx, fy, cx, cy,
                        table_from_camera_rotation.template cast<double>(),
                        table_from_camera_translation.template cast<double>(), p))
      return false;
    q = p.head<2>();
    return true;
  }
  /// @brief The Garment model of `geometry`. @throws std::logic_error without depth.
  Garment<Scalar> garment(const GarmentParameters<Scalar>& params = {}) const {
    if (!metric)
      throw std::logic_error("abcm::init::RgbdInitialisation::garment: needs a depth image");
    return Garment<Scalar>(geometry, params);
  }
};

namespace detail {

// Packed r, g, b bytes of the frame's colour image.
template <class Depth>
std::vector<std::uint8_t> packed_rgb(const RgbdFrame<Depth>& f) {
  const std::size_t W = std::size_t(f.width), row = f.colour_row_bytes ? f.colour_row_bytes : 3 * W;
  std::vector<std::uint8_t> rgb(3 * W * std::size_t(f.height));
  for (std::size_t v = 0; v < std::size_t(f.height); ++v)
    for (std::size_t u = 0; u < W; ++u) {
      const std::uint8_t* p = f.colour + v * row + 3 * u;
      std::uint8_t* q = &rgb[3 * (v * W + u)];
      q[0] = f.bgr ? p[2] : p[0];
      q[1] = p[1];
      q[2] = f.bgr ? p[0] : p[2];
    }
  return rgb;
}

// Depth of pixel (u, v) in metres; NaN when missing.
template <class Depth>
double frame_depth(const RgbdFrame<Depth>& f, int u, int v) {
  const std::size_t row = f.depth_row_stride ? f.depth_row_stride : std::size_t(f.width);
  const double z = double(f.depth[std::size_t(v) * row + std::size_t(u)]) * f.depth_scale;
  return z > 0 && std::isfinite(z) ? z : std::nan("");
}

}  // namespace detail

/// @brief Classifies the garment of `frame` against `priors` and finds its openings
/// (Sec. VI); with depth also builds its 3D geometry on the table (see the file comment).
/// The one initialisation entry point of the library (`abcm init`, `abcm evaluate-init`).
///
/// Segmentation: settings.mask if given; else with depth the height pre-segmentation
/// refined by the colour models (segment_garment()), without depth segment_by_colour();
/// then GrabCut (grabcut_refine()) when `settings.method` is Auto and OpenCV is built in.
/// Priors usually come from the shipped templates:
/// `prior_from_template(abcm::sim::load_shipped_template<double>("pants", "adult"))`.
/// @throws std::invalid_argument for a frame without colour, bad sizes or intrinsics, or
/// no priors; std::runtime_error when no garment or too little table is seen.
template <class Scalar = double, class Depth>
RgbdInitialisation<Scalar> initialise_rgbd(const RgbdFrame<Depth>& frame,
                                           const std::vector<GarmentPrior>& priors,
                                           const RgbdInitSettings& settings = {}) {
  const int W = frame.width, H = frame.height;
  if (W <= 0 || H <= 0 || frame.colour == nullptr)
    throw std::invalid_argument("abcm::init::initialise_rgbd: the frame needs a colour image");
  if (priors.empty()) throw std::invalid_argument("abcm::init::initialise_rgbd: no priors");
  const bool metric = frame.depth != nullptr;
  if (metric && (!(frame.fx > 0) || !(frame.fy > 0) || !(frame.depth_scale > 0)))
    throw std::invalid_argument(
        "abcm::init::initialise_rgbd: focal lengths and depth scale must be > 0");
  if (settings.mask && (settings.mask->width != W || settings.mask->height != H))
    throw std::invalid_argument("abcm::init::initialise_rgbd: the mask differs in size");
  const std::vector<std::uint8_t> rgb = detail::packed_rgb(frame);
  RgbdInitialisation<Scalar> out;
  out.metric = metric;
  out.fx = frame.fx;
  out.fy = frame.fy;
  out.cx = frame.cx;
  out.cy = frame.cy;
  Eigen::Matrix3d R = Eigen::Matrix3d::Identity();  // camera -> table
  Eigen::Vector3d t = Eigen::Vector3d::Zero();
  auto camera_point = [&](double u, double v, double z) {
    return Eigen::Vector3d((u - frame.cx) * z / frame.fx, (v - frame.cy) * z / frame.fy, z);
  };
  const bool grabcut = settings.method == SegmentationMethod::Auto && grabcut_available();
  std::vector<float> heights;
  if (metric) {
    if (settings.table) {
      R = settings.table->R;
      t = settings.table->t;
    } else {  // table plane: fitted to the points the colour segmentation calls background
      // (coarse cells and one refinement: the plane only needs most of the background)
      SegmentationSettings coarse = settings.segmentation;
      coarse.colour_iterations = std::min(coarse.colour_iterations, 1);
      if (coarse.colour_cell == 0) coarse.colour_cell = std::max(2, (std::max(W, H) + 100) / 200);
      const Mask colour_mask =
          settings.mask ? *settings.mask : segment_by_colour(W, H, rgb, coarse);
      const int step = std::max(1, settings.table_sample_step);
      std::vector<Eigen::Vector3d> bg;
      for (int v = 0; v < H; v += step)
        for (int u = 0; u < W; u += step) {
          const double z = detail::frame_depth(frame, u, v);
          if (std::isfinite(z) && !colour_mask.at(u, v)) bg.push_back(camera_point(u, v, z));
        }
      if (bg.size() < 100)
        throw std::runtime_error(
            "abcm::init::initialise_rgbd: too few background depth points for the table");
      Points3<double> B(3, Index(bg.size()));
      for (std::size_t k = 0; k < bg.size(); ++k)
        B.col(Index(k)) = bg[k];
      auto plane = best_fit_plane(B);
      if (plane.normal.z() > 0) plane.normal = -plane.normal;  // towards the camera
      // table frame: z along the normal, origin on the plane
      const Eigen::Vector3d z = plane.normal, x = z.unitOrthogonal(), y = z.cross(x);
      R.row(0) = x.transpose();
      R.row(1) = y.transpose();
      R.row(2) = z.transpose();
      t = -R * plane.point;
    }
    if (!settings.mask) {
      heights.assign(std::size_t(W) * std::size_t(H), std::nanf(""));
      for (int v = 0; v < H; ++v)
        for (int u = 0; u < W; ++u) {
          const double d = detail::frame_depth(frame, u, v);
          if (std::isfinite(d))
            heights[std::size_t(v) * std::size_t(W) + std::size_t(u)] =
                float((R * camera_point(u, v, d) + t).z());
        }
    }
  }
  if (settings.mask) {
    out.mask = *settings.mask;
    out.segmentation = "given";
  } else {
    out.mask = metric ? segment_garment(W, H, heights, rgb, settings.segmentation)
                      : segment_by_colour(W, H, rgb, settings.segmentation);
    out.segmentation = "colour-models";
    if (grabcut) {
      if (metric) heights = smooth_heights(W, H, heights, settings.segmentation.height_radius);
      out.mask = grabcut_refine(out.mask, rgb, settings.grabcut, metric ? &heights : nullptr,
                                settings.segmentation.height_threshold);
      out.segmentation = "grabcut";
    }
  }
  out.touches_border = touches_border(out.mask);
  const Eigen::Matrix2Xd boundary = trace_boundary(out.mask);
  if (boundary.cols() < 10)
    throw std::runtime_error("abcm::init::initialise_rgbd: no garment found in the image");
  out.table_from_camera_rotation = R.cast<Scalar>();
  out.table_from_camera_translation = t.cast<Scalar>();
  // the outline in a y-up frame: table coordinates (m) or mirrored pixels
  Eigen::Matrix2Xd outline(2, boundary.cols());
  for (Index i = 0; i < boundary.cols(); ++i) {
    Eigen::Vector2d q = Eigen::Vector2d::Zero();
    if (!out.to_polygon_frame(boundary.col(i), q))
      throw std::runtime_error(
          "abcm::init::initialise_rgbd: an outline pixel's view ray misses the table plane");
    outline.col(i) = q;
  }
  out.polygon =
      approximate_polygon(outline, metric ? settings.tolerance_metric
                                          : settings.tolerance_relative * perimeter_2d(outline));
  if (out.polygon.cols() < 3)
    throw std::runtime_error("abcm::init::initialise_rgbd: the garment's outline is degenerate");
  OpeningSearchSettings search = settings.openings;
  if (metric) {
    search.linearity = settings.linearity_metric;
    search.refine = settings.refine_metric;
    search.size_weight = settings.size_weight_metric;
  }
  out.result = initialise_polygon(out.polygon, priors, search);
  if (metric)
    out.geometry = garment_geometry_on_table(out.result, priors[std::size_t(out.result.prior)],
                                             settings.points_per_opening, settings.skeleton_height)
                       .template cast<Scalar>();
  return out;
}

}  // namespace abcm::init
