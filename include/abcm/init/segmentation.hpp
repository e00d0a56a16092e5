// SPDX-License-Identifier: BSD-3-Clause
/// @file segmentation.hpp
/// @brief Hybrid foreground segmentation of a garment on a table (Sec. VI, step 1), and the
/// perspective correction of image points onto the table plane.
///
/// The paper pre-segments by height above the table, learns colour models of foreground
/// and background from that pre-segmentation, and runs GrabCut (grabcut.hpp). This header
/// implements the pre-segmentation and a per-pixel colour refinement with one Gaussian
/// (diagonal covariance) per class, combined with the height evidence, and keeps the largest
/// connected region. A flat garment is only a few millimetres high while a Kinect's depth
/// noise is about as large per pixel, so the heights are averaged over a small window first
/// (smooth_heights()), and the colour evidence is bounded: inside the garment and on the open
/// table the height decides, along the outline (where the window straddles it) the colour.
#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <stdexcept>
#include <vector>

#include "contour.hpp"

namespace abcm::init {

/// @brief Parameters of segment_garment() and segment_by_colour() (colour_segmentation.hpp).
struct SegmentationSettings {
  double height_threshold = 0.002;  ///< pre-segmentation: foreground above this height (m)
  double height_sigma = 0.0005;     ///< spread of the (window-averaged) height evidence (m)
  int height_radius = 3;            ///< heights are averaged over (2 r + 1)^2 pixels (0: off)
  double colour_weight = 1.0;       ///< weight of the colour log-likelihood ratio
  /// bound on the weighted colour log-likelihood ratio, so that a table region coloured like
  /// the garment (or a garment part coloured like the table) cannot outvote clear heights
  double colour_cap = 3.0;
  bool use_colour = true;  ///< refine with the colour models
  int border = 8;  ///< colour only: the image border (pixels, at least 3 % of the smaller side)
                   ///< that samples the background
  int colour_iterations = 4;  ///< colour only: refinements of the two colour models
  int colour_cell = 0;        ///< colour only: cell size in pixels (0: about 1/400 of the image)
  bool colour_light = true;   ///< colour only: model and divide out uneven light
  double colour_texture_weight = 4.0;    ///< colour only: weight of the texture feature
  int colour_background_components = 5;  ///< colour only: Gaussians of the background model
  int colour_garment_components = 3;     ///< colour only: Gaussians of the garment model
  /// colour only: garment Gaussians explaining less than this fraction of its cells are dropped
  double colour_garment_min_weight = 0.01;
  /// colour only: the least spread (standard deviation, colour levels) of a background
  /// Gaussian, so that a floor board of a tone not seen on the border is still background
  double colour_background_spread = 3.0;
  /// colour only: radius (pixels at 1280 columns, scaled with the image) of the closing that
  /// removes thin dark lines (board gaps, grain) before the colour is taken
  int colour_closing = 2;
  /// colour only: the background may also appear in a shadow (darkened by 0.85, 0.7 or 0.55)
  /// or a highlight (brightened by 1.2 or 1.4), at a cost of `colour_light_cost`
  /// (log-likelihood): a contact shadow or a lamp's bright spot is not the garment
  bool colour_light_tolerance = true;
  double colour_light_cost = 1.0;  ///< colour only: see colour_light_tolerance
  /// colour only: the seed is the cells less likely under the background model than this
  /// quantile of its own border cells ...
  double colour_seed_quantile = 0.98;
  double colour_seed_margin = 2.0;  ///< ... by this much (log-likelihood)
  /// RGB-D: evidence against the garment (in units of the height term) where the depth is
  /// unknown, e.g. beyond the table's edge
  double unknown_height_penalty = 4.0;
};

/// @brief Heights averaged over the (2 radius + 1)^2 window around each pixel, ignoring
/// unknown (non-finite) ones; NaN where the whole window is unknown. O(width height) with
/// summed-area tables. radius 0 returns the heights unchanged.
/// @throws std::invalid_argument on a size mismatch or a negative radius.
inline std::vector<float> smooth_heights(int width, int height, const std::vector<float>& heights,
                                         int radius) {
  const std::size_t W = std::size_t(std::max(width, 0)), H = std::size_t(std::max(height, 0));
  if (width <= 0 || height <= 0 || heights.size() != W * H || radius < 0)
    throw std::invalid_argument("abcm::init::smooth_heights: bad size or radius");
  if (radius == 0) return heights;
  // summed-area tables of the known heights and of their count, (W + 1) x (H + 1)
  std::vector<double> sum((W + 1) * (H + 1), 0.0), cnt((W + 1) * (H + 1), 0.0);
  for (std::size_t v = 0; v < H; ++v) {
    double row_sum = 0, row_cnt = 0;
    for (std::size_t u = 0; u < W; ++u) {
      const float h = heights[v * W + u];
      if (std::isfinite(h)) {
        row_sum += double(h);
        row_cnt += 1;
      }
      sum[(v + 1) * (W + 1) + u + 1] = sum[v * (W + 1) + u + 1] + row_sum;
      cnt[(v + 1) * (W + 1) + u + 1] = cnt[v * (W + 1) + u + 1] + row_cnt;
    }
  }
  std::vector<float> out(W * H, std::numeric_limits<float>::quiet_NaN());
  const std::size_t r = std::size_t(radius);
  for (std::size_t v = 0; v < H; ++v) {
    const std::size_t v0 = v > r ? v - r : 0, v1 = std::min(H, v + r + 1);
    for (std::size_t u = 0; u < W; ++u) {
      const std::size_t u0 = u > r ? u - r : 0, u1 = std::min(W, u + r + 1);
      auto box = [&](const std::vector<double>& t) {
        return t[v1 * (W + 1) + u1] - t[v0 * (W + 1) + u1] - t[v1 * (W + 1) + u0] +
               t[v0 * (W + 1) + u0];
      };
      const double c = box(cnt);
      if (c > 0.5) out[v * W + u] = float(box(sum) / c);
    }
  }
  return out;
}

namespace detail {
/// One diagonal Gaussian in RGB.
struct ColourGaussian {
  std::array<double, 3> mean{0, 0, 0}, var{1, 1, 1};
  double log_norm = 0;
  /// Log-density up to a constant shared by all classes.
  double log_density(const std::uint8_t* c) const {
    double l = -log_norm;
    for (int k = 0; k < 3; ++k) {
      const double d = c[k] - mean[std::size_t(k)];
      l -= 0.5 * d * d / var[std::size_t(k)];
    }
    return l;
  }
};

/// Fits one Gaussian to the pixels p with select(p) true; false when there are none.
template <class Select>
bool fit_colour(const std::vector<std::uint8_t>& rgb, std::size_t n, Select select,
                ColourGaussian& g) {
  double count = 0;
  std::array<double, 3> sum{0, 0, 0}, sq{0, 0, 0};
  for (std::size_t p = 0; p < n; ++p) {
    if (!select(p)) continue;
    for (int k = 0; k < 3; ++k) {
      const double x = rgb[3 * p + std::size_t(k)];
      sum[std::size_t(k)] += x;
      sq[std::size_t(k)] += x * x;
    }
    count += 1;
  }
  if (count < 1) return false;
  g.log_norm = 0;
  for (std::size_t k = 0; k < 3; ++k) {
    g.mean[k] = sum[k] / count;
    g.var[k] = std::max(0.0, sq[k] / count - g.mean[k] * g.mean[k]) + 4.0;  // floor: 2 levels
    g.log_norm += 0.5 * std::log(g.var[k]);
  }
  return true;
}
}  // namespace detail

/// @brief Foreground mask of a garment lying on a table (RGB-D input).
/// @param raw_heights width*height heights above the table (m), row-major, NaN where
///        unknown; averaged by smooth_heights() with `s.height_radius` first.
/// @param rgb optional width*height*3 colour bytes (empty: height only).
/// @throws std::invalid_argument on size mismatches.
inline Mask segment_garment(int width, int height, const std::vector<float>& raw_heights,
                            const std::vector<std::uint8_t>& rgb,
                            const SegmentationSettings& s = {}) {
  const std::size_t n = std::size_t(width) * std::size_t(height);
  if (width <= 0 || height <= 0 || raw_heights.size() != n || (!rgb.empty() && rgb.size() != 3 * n))
    throw std::invalid_argument("abcm::init::segment_garment: image sizes do not match");
  const std::vector<float> heights = smooth_heights(width, height, raw_heights, s.height_radius);
  Mask m;
  m.width = width;
  m.height = height;
  m.data.assign(n, 0);
  for (std::size_t p = 0; p < n; ++p)
    m.data[p] = heights[p] > s.height_threshold ? 1 : 0;
  detail::ColourGaussian fg, bg;
  if (s.use_colour && !rgb.empty() &&
      detail::fit_colour(
          rgb, n, [&](std::size_t p) { return std::isfinite(heights[p]) && m.data[p]; }, fg) &&
      detail::fit_colour(
          rgb, n, [&](std::size_t p) { return std::isfinite(heights[p]) && !m.data[p]; }, bg)) {
    for (std::size_t p = 0; p < n; ++p) {
      const double llr =
          std::clamp(s.colour_weight * (fg.log_density(&rgb[3 * p]) - bg.log_density(&rgb[3 * p])),
                     -s.colour_cap, s.colour_cap);
      const double h = heights[p];
      const double hterm =
          std::isfinite(h) ? (h - s.height_threshold) / s.height_sigma : -s.unknown_height_penalty;
      m.data[p] = llr + hterm > 0 ? 1 : 0;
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
