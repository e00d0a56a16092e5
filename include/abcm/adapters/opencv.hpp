// SPDX-License-Identifier: BSD-3-Clause
/// @file opencv.hpp
/// @brief OpenCV adapter (CMake component `opencv`, target abcm::opencv): `cv::Mat` depth,
/// point and colour images as abcm's organized clouds and RGB-D frames, without copies.
///
/// Conversion only: every function returns a view of the Mat's memory (which must outlive
/// it) and checks the Mat's type and size with a clear error. Segmentation with OpenCV lives
/// in the init layer, not here.
///
/// ```cpp
/// #include <abcm/adapters/opencv.hpp>
/// const auto cloud = abcm::adapters::depth_cloud<double, std::uint16_t>(depth_mm, K, 0.001);
/// tracker.track(garment, cloud);
/// const auto init = abcm::init::initialise_rgbd<double>(
///     abcm::adapters::rgbd_frame<std::uint16_t>(bgr, depth_mm, K, 0.001), priors);
/// ```
#pragma once

#include <cstdint>
#include <opencv2/core.hpp>
#include <stdexcept>
#include <string>

#include "../init/rgbd.hpp"
#include "../perception/organized_cloud.hpp"

namespace abcm::adapters {

namespace detail {

// Throws unless `m` is a non-empty, 2D Mat of OpenCV type `type`.
inline void require_mat(const cv::Mat& m, int type, const char* what, const char* expected) {
  if (m.empty() || m.dims != 2)
    throw std::invalid_argument(std::string("abcm::adapters: ") + what + " is empty or not 2D");
  if (m.type() != type)
    throw std::invalid_argument(std::string("abcm::adapters: ") + what + " must be " + expected +
                                ", not OpenCV type " + std::to_string(m.type()));
}

// OpenCV's type of a one-channel Mat of element `T` (CV_16U for std::uint16_t, ...).
template <class T>
int mat_type() {
  return cv::DataType<T>::type;
}

}  // namespace detail

/// @brief A depth image (`Depth` = `std::uint16_t` for CV_16UC1, `float` for CV_32FC1,
/// `double` for CV_64FC1) as an organized cloud (points computed on access, no copy).
/// @param depth_scale metres per unit: 0.001 for millimetres (Kinect, RealSense), 1 for metres.
/// @throws std::invalid_argument when the Mat's type is not `Depth`'s or the intrinsics are bad.
template <class Scalar, class Depth>
perception::DepthImageCloud<Scalar, Depth> depth_cloud(
    const cv::Mat& depth, const perception::PinholeIntrinsics<Scalar>& intrinsics,
    Scalar depth_scale) {
  detail::require_mat(depth, detail::mat_type<Depth>(), "the depth image",
                      "one channel of the Depth type (CV_16UC1, CV_32FC1 or CV_64FC1)");
  if (depth.step[0] % sizeof(Depth) != 0)
    throw std::invalid_argument("abcm::adapters::depth_cloud: row step is not whole pixels");
  return perception::DepthImageCloud<Scalar, Depth>(depth.ptr<Depth>(0), Index(depth.cols),
                                                    Index(depth.rows), intrinsics, depth_scale,
                                                    Index(depth.step[0] / sizeof(Depth)));
}

/// @brief A 3-channel point image (CV_32FC3 or CV_64FC3, x, y, z in metres per pixel, as
/// `cv::rgbd::depthTo3d` or `cv::reprojectImageTo3D` write it; NaN or z <= 0 = missing) as an
/// OrganizedCloud viewing its memory. `Scalar` must be the Mat's (float for CV_32FC3).
/// @throws std::invalid_argument for another type.
template <class Scalar>
perception::OrganizedCloud<Scalar> organized_cloud(const cv::Mat& xyz) {
  static_assert(std::is_same_v<Scalar, float> || std::is_same_v<Scalar, double>,
                "abcm::adapters::organized_cloud: float (CV_32FC3) or double (CV_64FC3)");
  detail::require_mat(xyz, CV_MAKETYPE(cv::DataType<Scalar>::depth, 3), "the point image",
                      std::is_same_v<Scalar, float> ? "CV_32FC3" : "CV_64FC3");
  if (xyz.step[0] % sizeof(Scalar) != 0)
    throw std::invalid_argument("abcm::adapters::organized_cloud: row step is not whole scalars");
  return perception::OrganizedCloud<Scalar>(xyz.ptr<Scalar>(0), Index(xyz.cols), Index(xyz.rows), 3,
                                            Index(xyz.step[0] / sizeof(Scalar)));
}

/// @brief A colour image (CV_8UC3, OpenCV's b, g, r order unless `bgr` is false) and an
/// optional registered depth image (empty Mat: colour only) as the RGB-D frame of
/// abcm::init::initialise_rgbd().
/// @throws std::invalid_argument for wrong types or sizes that differ.
template <class Depth>
init::RgbdFrame<Depth> rgbd_frame(const cv::Mat& colour, const cv::Mat& depth,
                                  const perception::PinholeIntrinsics<double>& intrinsics,
                                  double depth_scale, bool bgr = true) {
  detail::require_mat(colour, CV_8UC3, "the colour image", "CV_8UC3");
  init::RgbdFrame<Depth> f;
  f.width = colour.cols;
  f.height = colour.rows;
  f.colour = colour.ptr<std::uint8_t>(0);
  f.colour_row_bytes = colour.step[0];
  f.bgr = bgr;
  f.fx = intrinsics.fx;
  f.fy = intrinsics.fy;
  f.cx = intrinsics.cx;
  f.cy = intrinsics.cy;
  f.depth_scale = depth_scale;
  if (!depth.empty()) {
    detail::require_mat(depth, detail::mat_type<Depth>(), "the depth image",
                        "one channel of the Depth type (CV_16UC1, CV_32FC1 or CV_64FC1)");
    if (depth.size() != colour.size())
      throw std::invalid_argument(
          "abcm::adapters::rgbd_frame: depth and colour differ in size (not registered)");
    if (depth.step[0] % sizeof(Depth) != 0)
      throw std::invalid_argument("abcm::adapters::rgbd_frame: row step is not whole pixels");
    f.depth = depth.ptr<Depth>(0);
    f.depth_row_stride = depth.step[0] / sizeof(Depth);
  }
  return f;
}

}  // namespace abcm::adapters
