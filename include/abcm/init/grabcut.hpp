// SPDX-License-Identifier: BSD-3-Clause
/// @file grabcut.hpp
/// @brief GrabCut refinement of a garment mask (Sec. VI, step 1) through OpenCV's
/// cv::grabCut. Compiled in when abcm is built with OpenCV (the abcm::init target then defines
/// ABCM_HAS_OPENCV=1 and links opencv_core and opencv_imgproc); without it
/// grabcut_available() is false and grabcut_refine() throws.
///
/// The seeds follow the paper: the pre-segmentation (height above the table, refined by the
/// colour models of segmentation.hpp) labels "probably foreground" and "probably background";
/// deep inside it is "foreground", far outside it "background". cv::grabCut learns its
/// Gaussian mixture colour models from these labels and refines them by graph cuts.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <stdexcept>
#include <vector>

#include "contour.hpp"

#ifndef ABCM_HAS_OPENCV
#define ABCM_HAS_OPENCV 0
#endif
#if ABCM_HAS_OPENCV
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>
#endif

namespace abcm::init {

/// @brief Parameters of grabcut_refine().
struct GrabCutSettings {
  int iterations = 3;       ///< cv::grabCut iterations
  int sure_radius = 6;      ///< pixels this deep inside the initial mask are sure foreground
  int band = 12;            ///< pixels this far outside the initial mask are sure background
  bool sure_height = true;  ///< RGB-D: pixels clearly above the table (2x threshold) are sure fg
};

/// True when abcm was built with OpenCV, so grabcut_refine() runs cv::grabCut.
constexpr bool grabcut_available() {
  return ABCM_HAS_OPENCV != 0;
}

/// @brief Refines `initial` (the pre-segmentation) by GrabCut on the width*height*3 colour
/// bytes `rgb`; with `heights` (RGB-D input), pixels inside the initial mask and higher than
/// 2 `threshold` above the table are also sure foreground. The largest region is kept.
/// @throws std::invalid_argument on size mismatches; std::logic_error without OpenCV.
inline Mask grabcut_refine(const Mask& initial, const std::vector<std::uint8_t>& rgb,
                           const GrabCutSettings& s = {},
                           const std::vector<float>* heights = nullptr, double threshold = 0) {
  const std::size_t n = std::size_t(initial.width) * std::size_t(initial.height);
  if (initial.width <= 0 || initial.height <= 0 || initial.data.size() != n ||
      rgb.size() != 3 * n || (heights && heights->size() != n) || s.iterations < 1 ||
      s.sure_radius < 0 || s.band < 1)
    throw std::invalid_argument("abcm::init::grabcut_refine: sizes or settings do not match");
#if ABCM_HAS_OPENCV
  const int W = initial.width, H = initial.height;
  cv::Mat fg(H, W, CV_8UC1, const_cast<std::uint8_t*>(initial.data.data()));
  cv::Mat sure, near;
  const auto disk = [](int r) {
    return cv::getStructuringElement(cv::MORPH_ELLIPSE, cv::Size(2 * r + 1, 2 * r + 1));
  };
  if (s.sure_radius > 0)
    cv::erode(fg, sure, disk(s.sure_radius));
  else
    sure = fg.clone();
  cv::dilate(fg, near, disk(s.band));
  int u0 = W, v0 = H, u1 = -1, v1 = -1;
  for (int v = 0; v < H; ++v)
    for (int u = 0; u < W; ++u)
      if (near.at<std::uint8_t>(v, u)) {
        u0 = std::min(u0, u);
        u1 = std::max(u1, u);
        v0 = std::min(v0, v);
        v1 = std::max(v1, v);
      }
  Mask out;
  out.width = W;
  out.height = H;
  out.data.assign(n, 0);
  if (u1 < 0) return out;
  // a frame of sure background around the region (unless it is the image border)
  u0 = std::max(0, u0 - s.band);
  v0 = std::max(0, v0 - s.band);
  u1 = std::min(W - 1, u1 + s.band);
  v1 = std::min(H - 1, v1 + s.band);
  const cv::Rect roi(u0, v0, u1 - u0 + 1, v1 - v0 + 1);
  cv::Mat labels(roi.size(), CV_8UC1);
  bool any_fg = false, any_bg = false;
  for (int v = 0; v < roi.height; ++v)
    for (int u = 0; u < roi.width; ++u) {
      const int U = u + u0, V = v + v0;
      const std::size_t p = std::size_t(V) * std::size_t(W) + std::size_t(U);
      std::uint8_t l = cv::GC_BGD;
      if (sure.at<std::uint8_t>(V, U))
        l = cv::GC_FGD;
      else if (initial.data[p])
        l = (heights && s.sure_height && (*heights)[p] > 2 * threshold) ? cv::GC_FGD
                                                                        : cv::GC_PR_FGD;
      else if (near.at<std::uint8_t>(V, U))
        l = cv::GC_PR_BGD;
      any_fg = any_fg || l == cv::GC_FGD || l == cv::GC_PR_FGD;
      any_bg = any_bg || l == cv::GC_BGD || l == cv::GC_PR_BGD;
      labels.at<std::uint8_t>(v, u) = l;
    }
  if (any_fg && any_bg) {
    const cv::Mat image(H, W, CV_8UC3, const_cast<std::uint8_t*>(rgb.data()));
    cv::Mat bgd, fgd;
    cv::grabCut(image(roi), labels, cv::Rect(), bgd, fgd, s.iterations, cv::GC_INIT_WITH_MASK);
  }
  for (int v = 0; v < roi.height; ++v)
    for (int u = 0; u < roi.width; ++u) {
      const std::uint8_t l = labels.at<std::uint8_t>(v, u);
      out.data[std::size_t(v + v0) * std::size_t(W) + std::size_t(u + u0)] =
          (l == cv::GC_FGD || l == cv::GC_PR_FGD) ? 1 : 0;
    }
  keep_largest_region(out);
  return out;
#else
  (void)threshold;
  throw std::logic_error("abcm::init::grabcut_refine: abcm was built without OpenCV");
#endif
}

}  // namespace abcm::init
