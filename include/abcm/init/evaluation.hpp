// SPDX-License-Identifier: BSD-3-Clause
/// @file evaluation.hpp
/// @brief Measures of Table I (Sec. VIII-A): position, length and orientation error of a found
/// opening segment against a marked one; mask overlap (IoU); running mean and SD.
#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <vector>

#include "contour.hpp"

namespace abcm::init {

/// @brief Errors of one segment against its ground truth (Table I).
struct SegmentError {
  double position = 0;     ///< distance between the segment centres (units of the input)
  double length = 0;       ///< |length difference| (units of the input)
  double orientation = 0;  ///< angle between the (undirected) segments, radians in [0, pi/2]
};

/// @brief Table I errors of the found segment a-b against the marked segment ta-tb.
inline SegmentError segment_error(const Eigen::Vector2d& a, const Eigen::Vector2d& b,
                                  const Eigen::Vector2d& ta, const Eigen::Vector2d& tb) {
  SegmentError e;
  e.position = (0.5 * (a + b) - 0.5 * (ta + tb)).norm();
  const Eigen::Vector2d d = b - a, t = tb - ta;
  e.length = std::abs(d.norm() - t.norm());
  const double dn = d.norm(), tn = t.norm();
  const double c = dn > 0 && tn > 0 ? std::min(1.0, std::abs(d.dot(t)) / (dn * tn)) : 1.0;
  e.orientation = std::acos(c);
  return e;
}

/// @brief Intersection over union of two masks of the same size (1 for two empty masks).
/// @throws std::invalid_argument on a size mismatch.
inline double mask_iou(const Mask& a, const Mask& b) {
  if (a.width != b.width || a.height != b.height || a.data.size() != b.data.size())
    throw std::invalid_argument("abcm::init::mask_iou: masks differ in size");
  std::size_t inter = 0, uni = 0;
  for (std::size_t p = 0; p < a.data.size(); ++p) {
    inter += (a.data[p] && b.data[p]) ? 1 : 0;
    uni += (a.data[p] || b.data[p]) ? 1 : 0;
  }
  return uni ? double(inter) / double(uni) : 1.0;
}

/// @brief Mask of the closed polygon `poly` (2 x N, pixel coordinates u, v; pixel centres at
/// integer coordinates) by even-odd scanline filling.
inline Mask polygon_mask(const Eigen::Matrix2Xd& poly, int width, int height) {
  if (width <= 0 || height <= 0 || poly.cols() < 3 || !poly.allFinite())
    throw std::invalid_argument("abcm::init::polygon_mask: need a finite polygon and a size");
  Mask m;
  m.width = width;
  m.height = height;
  m.data.assign(std::size_t(width) * std::size_t(height), 0);
  std::vector<double> xs;
  for (int v = 0; v < height; ++v) {
    xs.clear();
    for (Index i = 0; i < poly.cols(); ++i) {
      const Eigen::Vector2d p = poly.col(i), q = poly.col((i + 1) % poly.cols());
      if ((p.y() <= v) != (q.y() <= v))
        xs.push_back(p.x() + (v - p.y()) * (q.x() - p.x()) / (q.y() - p.y()));
    }
    std::sort(xs.begin(), xs.end());
    for (std::size_t k = 0; k + 1 < xs.size(); k += 2) {
      const int u0 = std::max(0, int(std::ceil(xs[k])));
      const int u1 = std::min(width - 1, int(std::floor(xs[k + 1])));
      for (int u = u0; u <= u1; ++u)
        m.data[std::size_t(v) * std::size_t(width) + std::size_t(u)] = 1;
    }
  }
  return m;
}

/// @brief Running mean and (population) standard deviation of a series of values.
struct RunningStats {
  double sum = 0;     ///< sum of the values
  double sum_sq = 0;  ///< sum of the squares of the values
  long count = 0;     ///< number of values
  /// Adds one value.
  void add(double x) {
    sum += x;
    sum_sq += x * x;
    ++count;
  }
  /// Mean (0 with no values).
  double mean() const { return count ? sum / double(count) : 0.0; }
  /// Standard deviation (0 with fewer than two values).
  double sd() const {
    if (count < 2) return 0.0;
    const double m = mean();
    return std::sqrt(std::max(0.0, sum_sq / double(count) - m * m));
  }
};

}  // namespace abcm::init
