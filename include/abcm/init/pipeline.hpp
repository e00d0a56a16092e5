// SPDX-License-Identifier: BSD-3-Clause
/// @file pipeline.hpp
/// @brief The whole of Sec. VI on one image: segmentation (GrabCut when OpenCV is available,
/// the colour models otherwise), boundary, perspective correction onto the table, polygon,
/// classification and openings.
#pragma once

#include <Eigen/Core>
#include <stdexcept>
#include <string>
#include <vector>

#include "contour.hpp"
#include "grabcut.hpp"
#include "initialiser.hpp"
#include "segmentation.hpp"

namespace abcm::init {

/// @brief A calibrated camera above the table: pinhole intrinsics and the camera-to-table
/// transform (x_table = R x_camera + t, the table is the plane z = 0).
struct TableView {
  double fx = 525, fy = 525, cx = 319.5, cy = 239.5;  ///< intrinsics (pixels)
  Eigen::Matrix3d R = Eigen::Matrix3d::Identity();    ///< camera -> table rotation
  Eigen::Vector3d t = Eigen::Vector3d::Zero();        ///< camera -> table translation
  /// Table point (z = 0 plane coordinates, metres) to pixel (u, v).
  Eigen::Vector2d to_pixel(const Eigen::Vector2d& q) const {
    const Eigen::Vector3d c = R.transpose() * (Eigen::Vector3d(q.x(), q.y(), 0) - t);
    return {fx * c.x() / c.z() + cx, fy * c.y() / c.z() + cy};
  }
  /// Pixel to table plane (image_to_table()); false when the ray misses the table.
  bool to_table(const Eigen::Vector2d& px, Eigen::Vector2d& q) const {
    Eigen::Vector3d p = Eigen::Vector3d::Zero();
    if (!image_to_table(px.x(), px.y(), fx, fy, cx, cy, R, t, p)) return false;
    q = p.head<2>();
    return true;
  }
};

/// @brief A TableView from any camera type with `intrinsics.fx, fy, cx, cy`, `rotation` and
/// `translation` (camera -> table), e.g. abcm::sim::Camera.
template <class Camera>
TableView table_view_from(const Camera& cam) {
  TableView v;
  v.fx = double(cam.intrinsics.fx);
  v.fy = double(cam.intrinsics.fy);
  v.cx = double(cam.intrinsics.cx);
  v.cy = double(cam.intrinsics.cy);
  v.R = cam.rotation.template cast<double>();
  v.t = cam.translation.template cast<double>();
  return v;
}

/// @brief Which segmentation the pipeline runs.
enum class SegmentationMethod {
  Auto,         ///< GrabCut when abcm was built with OpenCV, the colour models otherwise
  ColourModels  ///< the Gaussian colour models of segmentation.hpp only
};

/// @brief Parameters of initialise_rgbd() and initialise_colour().
struct PipelineSettings {
  SegmentationMethod method = SegmentationMethod::Auto;  ///< segmentation
  SegmentationSettings segmentation;                     ///< colour models, height evidence
  GrabCutSettings grabcut;                               ///< GrabCut refinement
  OpeningSearchSettings search;                          ///< Eq. (25)
  double tolerance_table = 0.006;  ///< Douglas-Peucker tolerance on the table (m)
  double tolerance_image = 6.0;    ///< Douglas-Peucker tolerance in pixels (colour only)
  /// RGB-D: OpeningSearchSettings::linearity on the perspective-corrected polygon (tuned on
  /// simulated scenes, `abcm evaluate-init --linearity`); colour only keeps `search`'s.
  double linearity_table = 0.045;
  /// RGB-D: OpeningSearchSettings::refine (the overlay refinement and fit-based choice among
  /// close priors). Colour only keeps `search`'s (off: on the real CloPeMa image it moves the
  /// openings by hundreds of pixels, see docs/initialisation.md).
  bool refine_table = true;
};

/// @brief Everything the pipeline produced for one image.
struct PipelineResult {
  Mask mask;                    ///< the garment's region
  std::string segmentation;     ///< "grabcut" or "colour-models"
  bool metric = false;          ///< polygon and result in table metres (else y-up pixels)
  Eigen::Matrix2Xd polygon;     ///< the extracted polygon (counter-clockwise or not)
  InitialisationResult result;  ///< classification, openings, skeleton
  /// Polygon-frame point to pixel (u, v): through `view` when metric, else un-mirrored.
  Eigen::Vector2d to_pixel(const Eigen::Vector2d& q, const TableView& view) const {
    return metric ? view.to_pixel(q) : Eigen::Vector2d(q.x(), -q.y());
  }
};

namespace detail {
inline bool use_grabcut(const PipelineSettings& s) {
  return s.method == SegmentationMethod::Auto && grabcut_available();
}
inline void finish_pipeline(PipelineResult& out, const Eigen::Matrix2Xd& outline, double tolerance,
                            const std::vector<GarmentPrior>& priors,
                            const OpeningSearchSettings& search) {
  out.polygon = approximate_polygon(outline, tolerance);
  if (out.polygon.cols() < 3)
    throw std::runtime_error("abcm::init: the garment's outline is degenerate");
  out.result = initialise_polygon(out.polygon, priors, search);
}
}  // namespace detail

/// @brief Sec. VI on a depth-registered colour image of a garment on a calibrated table.
/// @param heights width*height heights above the table (m), NaN where unknown.
/// @param rgb width*height*3 colour bytes.
/// @throws std::invalid_argument on size mismatches, std::runtime_error when no garment is found.
inline PipelineResult initialise_rgbd(int width, int height, const std::vector<float>& heights,
                                      const std::vector<std::uint8_t>& rgb, const TableView& view,
                                      const std::vector<GarmentPrior>& priors,
                                      const PipelineSettings& s = {}) {
  PipelineResult out;
  out.metric = true;
  out.mask = segment_garment(width, height, heights, rgb, s.segmentation);
  out.segmentation = "colour-models";
  if (detail::use_grabcut(s) && !rgb.empty()) {
    out.mask = grabcut_refine(out.mask, rgb, s.grabcut, &heights, s.segmentation.height_threshold);
    out.segmentation = "grabcut";
  }
  const auto boundary = trace_boundary(out.mask);
  if (boundary.cols() < 10) throw std::runtime_error("abcm::init: no garment found in the image");
  Eigen::Matrix2Xd outline(2, boundary.cols());
  for (Index i = 0; i < boundary.cols(); ++i) {
    Eigen::Vector2d q = Eigen::Vector2d::Zero();
    if (!view.to_table(boundary.col(i), q))
      throw std::runtime_error("abcm::init: an outline pixel's view ray misses the table plane");
    outline.col(i) = q;
  }
  OpeningSearchSettings search = s.search;
  search.linearity = s.linearity_table;
  search.refine = s.refine_table;
  detail::finish_pipeline(out, outline, s.tolerance_table, priors, search);
  return out;
}

/// @brief Sec. VI on a colour image alone (no depth, no calibration): colour segmentation
/// (segment_by_colour(), refined by GrabCut when available), matching in y-up pixel
/// coordinates (the turning function is scale invariant).
/// @throws std::invalid_argument on size mismatches, std::runtime_error when no garment is found.
inline PipelineResult initialise_colour(int width, int height, const std::vector<std::uint8_t>& rgb,
                                        const std::vector<GarmentPrior>& priors,
                                        const PipelineSettings& s = {}) {
  PipelineResult out;
  out.mask = segment_by_colour(width, height, rgb, s.segmentation);
  out.segmentation = "colour-models";
  if (detail::use_grabcut(s)) {
    out.mask = grabcut_refine(out.mask, rgb, s.grabcut);
    out.segmentation = "grabcut";
  }
  const auto boundary = trace_boundary(out.mask);
  if (boundary.cols() < 10) throw std::runtime_error("abcm::init: no garment found in the image");
  Eigen::Matrix2Xd outline = boundary;
  outline.row(1) *= -1.0;  // v points down: mirror to a y-up frame
  detail::finish_pipeline(out, outline, s.tolerance_image, priors, s.search);
  return out;
}

}  // namespace abcm::init
