// SPDX-License-Identifier: BSD-3-Clause
/// @file segmentation.hpp
/// @brief Hybrid foreground segmentation of a garment on a table (Sec. VI, step 1), and the
/// perspective correction of image points onto the table plane.
///
/// The paper pre-segments by height above the table, learns colour models of foreground
/// and background from that pre-segmentation, and runs GrabCut. This header implements the
/// pre-segmentation and a per-pixel colour refinement with one Gaussian (diagonal
/// covariance) per class, combined with the height evidence; GrabCut's graph-cut smoothing is
/// not implemented (the largest connected region is kept instead).
#pragma once

#include <Eigen/Core>
#include <array>
#include <cmath>
#include <cstdint>
#include <stdexcept>
#include <vector>

#include "contour.hpp"

namespace abcm::init {

/// @brief Parameters of segment_garment().
struct SegmentationSettings {
  double height_threshold = 0.003;  ///< pre-segmentation: foreground above this height (m)
  double height_sigma = 0.002;      ///< spread of the height evidence (m)
  double colour_weight = 1.0;       ///< weight of the colour log-likelihood ratio
  bool use_colour = true;           ///< refine with the colour models
};

/// @brief Foreground mask of a garment lying on a table.
/// @param heights width*height heights above the table (m), row-major, NaN where unknown.
/// @param rgb optional width*height*3 colour bytes (empty: height only).
/// @throws std::invalid_argument on size mismatches.
inline Mask segment_garment(int width, int height, const std::vector<float>& heights,
                            const std::vector<std::uint8_t>& rgb,
                            const SegmentationSettings& s = {}) {
  const std::size_t n = std::size_t(width) * std::size_t(height);
  if (width <= 0 || height <= 0 || heights.size() != n || (!rgb.empty() && rgb.size() != 3 * n))
    throw std::invalid_argument("abcm::init::segment_garment: image sizes do not match");
  Mask m;
  m.width = width;
  m.height = height;
  m.data.assign(n, 0);
  for (std::size_t p = 0; p < n; ++p)
    m.data[p] = heights[p] > s.height_threshold ? 1 : 0;
  if (s.use_colour && !rgb.empty()) {
    // one diagonal Gaussian per class, learnt from the pre-segmentation
    std::array<double, 3> mean[2] = {{0, 0, 0}, {0, 0, 0}}, var[2] = {{0, 0, 0}, {0, 0, 0}};
    double count[2] = {0, 0};
    for (std::size_t p = 0; p < n; ++p) {
      if (!std::isfinite(heights[p])) continue;
      const int c = m.data[p];
      for (int k = 0; k < 3; ++k)
        mean[c][std::size_t(k)] += rgb[3 * p + std::size_t(k)];
      count[c] += 1;
    }
    if (count[0] > 0 && count[1] > 0) {
      for (int c = 0; c < 2; ++c)
        for (auto& v : mean[c])
          v /= count[c];
      for (std::size_t p = 0; p < n; ++p) {
        if (!std::isfinite(heights[p])) continue;
        const int c = m.data[p];
        for (int k = 0; k < 3; ++k) {
          const double d = rgb[3 * p + std::size_t(k)] - mean[c][std::size_t(k)];
          var[c][std::size_t(k)] += d * d;
        }
      }
      for (int c = 0; c < 2; ++c)
        for (auto& v : var[c])
          v = v / count[c] + 4.0;  // floor: 2 grey levels
      for (std::size_t p = 0; p < n; ++p) {
        double llr = 0;  // log p(colour | fg) - log p(colour | bg)
        for (int k = 0; k < 3; ++k) {
          const double x = rgb[3 * p + std::size_t(k)];
          const double d1 = x - mean[1][std::size_t(k)], d0 = x - mean[0][std::size_t(k)];
          llr += -0.5 * d1 * d1 / var[1][std::size_t(k)] - 0.5 * std::log(var[1][std::size_t(k)]) +
                 0.5 * d0 * d0 / var[0][std::size_t(k)] + 0.5 * std::log(var[0][std::size_t(k)]);
        }
        const double h = heights[p];
        const double hterm = std::isfinite(h) ? (h - s.height_threshold) / s.height_sigma : 0.0;
        m.data[p] = s.colour_weight * llr + hterm > 0 ? 1 : 0;
      }
    }
  }
  keep_largest_region(m);
  return m;
}

/// @brief Pinhole back-projection of pixel (u, v) onto the table plane z = 0: `R` and `t` map
/// camera to table coordinates (x_table = R x_camera + t). Returns false when the view ray
/// does not meet the table in front of the camera.
inline bool image_to_table(double u, double v, double fx, double fy, double cx, double cy,
                           const Eigen::Matrix3d& R, const Eigen::Vector3d& t,
                           Eigen::Vector3d& out) {
  const Eigen::Vector3d d = R * Eigen::Vector3d((u - cx) / fx, (v - cy) / fy, 1.0);
  if (!(std::abs(d.z()) > 1e-12)) return false;
  const double lambda = -t.z() / d.z();
  if (!(lambda > 0)) return false;
  out = t + lambda * d;
  return true;
}

}  // namespace abcm::init
