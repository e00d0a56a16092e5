// SPDX-License-Identifier: BSD-3-Clause
/// @file debug_overlay.hpp
/// @brief A picture of why an initialisation came out as it did: the colour image with the
/// segmented region, the extracted polygon, the best template overlaid, the found openings
/// and the deformed skeleton (`abcm init --debug-image`).
#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <functional>
#include <stdexcept>
#include <vector>

#include "contour.hpp"
#include "initialiser.hpp"

namespace abcm::init {

/// An RGB colour of the debug overlay.
using OverlayColour = std::array<std::uint8_t, 3>;

/// @brief Colours and line widths of draw_debug_overlay().
struct DebugOverlayStyle {
  OverlayColour region{40, 200, 60};      ///< tint of the segmented region
  double region_alpha = 0.35;             ///< its opacity
  OverlayColour polygon{255, 230, 0};     ///< extracted polygon (yellow)
  OverlayColour template_{0, 200, 255};   ///< best template, overlaid (cyan)
  OverlayColour opening{255, 30, 30};     ///< found openings (red)
  OverlayColour entry{255, 0, 255};       ///< the entry opening b_0 (magenta)
  OverlayColour skeleton{255, 255, 255};  ///< deformed skeleton (white)
  int line_width = 2;                     ///< pixels (openings: twice this)
};

namespace detail {
inline void plot(std::vector<std::uint8_t>& img, int W, int H, int u, int v, const OverlayColour& c,
                 int r) {
  for (int dv = -r; dv <= r; ++dv)
    for (int du = -r; du <= r; ++du) {
      const int a = u + du, b = v + dv;
      if (a < 0 || b < 0 || a >= W || b >= H || du * du + dv * dv > r * r) continue;
      std::uint8_t* p = &img[3 * (std::size_t(b) * std::size_t(W) + std::size_t(a))];
      p[0] = c[0];
      p[1] = c[1];
      p[2] = c[2];
    }
}
inline void line(std::vector<std::uint8_t>& img, int W, int H, const Eigen::Vector2d& a,
                 const Eigen::Vector2d& b, const OverlayColour& c, int width) {
  if (!a.allFinite() || !b.allFinite()) return;
  const double len = (b - a).norm();
  const int steps = std::max(1, int(std::ceil(std::min(len, 1e5))));
  const int r = std::max(0, width / 2);
  for (int k = 0; k <= steps; ++k) {
    const Eigen::Vector2d p = a + (b - a) * (double(k) / steps);
    plot(img, W, H, int(std::lround(p.x())), int(std::lround(p.y())), c, r);
  }
}
}  // namespace detail

/// @brief Draws the debug overlay onto a copy of `rgb` (width*height*3 bytes) and returns it.
/// `to_pixel` maps a point of the polygon frame (table metres or mirrored pixels) to the
/// image; `prior` is the prior that won (result.prior).
/// @throws std::invalid_argument on size mismatches.
inline std::vector<std::uint8_t> draw_debug_overlay(
    int width, int height, const std::vector<std::uint8_t>& rgb, const Mask& mask,
    const Eigen::Matrix2Xd& polygon, const InitialisationResult& result, const GarmentPrior& prior,
    const std::function<Eigen::Vector2d(const Eigen::Vector2d&)>& to_pixel,
    const DebugOverlayStyle& style = {}) {
  const std::size_t n = std::size_t(width) * std::size_t(height);
  if (width <= 0 || height <= 0 || rgb.size() != 3 * n ||
      (!mask.data.empty() && mask.data.size() != n))
    throw std::invalid_argument("abcm::init::draw_debug_overlay: image sizes do not match");
  std::vector<std::uint8_t> img = rgb;
  const double al = std::clamp(style.region_alpha, 0.0, 1.0);
  for (std::size_t p = 0; p < mask.data.size(); ++p)
    if (mask.data[p])
      for (int k = 0; k < 3; ++k) {
        const double v = (1 - al) * img[3 * p + std::size_t(k)] + al * style.region[std::size_t(k)];
        img[3 * p + std::size_t(k)] = std::uint8_t(std::lround(v));
      }
  const int w = style.line_width;
  auto closed = [&](const Eigen::Matrix2Xd& P, const OverlayColour& c) {
    for (Index i = 0; i < P.cols(); ++i)
      detail::line(img, width, height, to_pixel(P.col(i)), to_pixel(P.col((i + 1) % P.cols())), c,
                   w);
  };
  Eigen::Matrix2Xd T(2, prior.outline.cols());
  for (Index i = 0; i < T.cols(); ++i)
    T.col(i) = result.overlay.apply(prior.outline.col(i));
  closed(T, style.template_);
  closed(polygon, style.polygon);
  for (const auto& b : result.branches)
    for (Index i = 0; i < b.cols(); ++i)
      detail::line(img, width, height, to_pixel(i ? Eigen::Vector2d(b.col(i - 1)) : result.center),
                   to_pixel(b.col(i)), style.skeleton, w);
  for (std::size_t k = 0; k < result.openings.size(); ++k)
    detail::line(img, width, height, to_pixel(result.openings[k].a), to_pixel(result.openings[k].b),
                 Index(k) == prior.entry ? style.entry : style.opening, 2 * w);
  const Eigen::Vector2d c = to_pixel(result.center);
  if (c.allFinite())
    detail::plot(img, width, height, int(std::lround(c.x())), int(std::lround(c.y())),
                 style.skeleton, 3 * w);
  return img;
}

}  // namespace abcm::init
