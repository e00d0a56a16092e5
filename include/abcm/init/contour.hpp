// SPDX-License-Identifier: BSD-3-Clause
/// @file contour.hpp
/// @brief From a foreground mask to a polygon (Sec. VI, steps 1-2): the largest
/// connected region, its outer boundary, and its approximation by a polygon
/// (Douglas-Peucker).
#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <stdexcept>
#include <vector>

#include "../core/config.hpp"

namespace abcm::init {

/// @brief A binary image, row-major, 1 = foreground.
struct Mask {
  int width = 0;                   ///< columns
  int height = 0;                  ///< rows
  std::vector<std::uint8_t> data;  ///< width * height values, 0 or 1
  /// Value at column u, row v (0 outside the image).
  std::uint8_t at(int u, int v) const {
    return (u < 0 || v < 0 || u >= width || v >= height) ? 0 : data[std::size_t(v) * width + u];
  }
};

namespace detail {
/// Labels the 4-connected foreground regions of `mask` 1, 2, ... in `label` (0: background)
/// and returns how many there are.
inline int label_regions(const Mask& mask, std::vector<int>& label) {
  const std::size_t n = std::size_t(mask.width) * std::size_t(mask.height);
  label.assign(n, 0);
  std::vector<std::size_t> stack;
  int current = 0;
  for (std::size_t start = 0; start < n; ++start) {
    if (!mask.data[start] || label[start]) continue;
    ++current;
    stack.assign(1, start);
    label[start] = current;
    while (!stack.empty()) {
      const std::size_t p = stack.back();
      stack.pop_back();
      const int u = int(p % std::size_t(mask.width)), v = int(p / std::size_t(mask.width));
      const int du[4] = {1, -1, 0, 0}, dv[4] = {0, 0, 1, -1};
      for (int k = 0; k < 4; ++k) {
        const int a = u + du[k], b = v + dv[k];
        if (a < 0 || b < 0 || a >= mask.width || b >= mask.height) continue;
        const std::size_t q = std::size_t(b) * std::size_t(mask.width) + std::size_t(a);
        if (mask.data[q] && !label[q]) {
          label[q] = current;
          stack.push_back(q);
        }
      }
    }
  }
  return current;
}

/// Keeps the region with the largest sum of `weight(p)` over its pixels; returns its pixel count.
template <class Weight>
std::size_t keep_heaviest_region(Mask& mask, Weight weight) {
  const std::size_t n = std::size_t(mask.width) * std::size_t(mask.height);
  std::vector<int> label;
  const int regions = label_regions(mask, label);
  std::vector<double> total(std::size_t(regions) + 1, 0.0);
  std::vector<std::size_t> size(std::size_t(regions) + 1, 0);
  for (std::size_t p = 0; p < n; ++p)
    if (label[p]) {
      total[std::size_t(label[p])] += weight(p);
      ++size[std::size_t(label[p])];
    }
  std::size_t best = 0;
  for (std::size_t r = 1; r <= std::size_t(regions); ++r)
    if (best == 0 || total[r] > total[best]) best = r;
  for (std::size_t p = 0; p < n; ++p)
    mask.data[p] = best && label[p] == int(best) ? 1 : 0;
  return best ? size[best] : 0;
}
}  // namespace detail

/// @brief True when a foreground pixel of `mask` lies on the image border (the first or last
/// row or column): a garment there is probably cut by the image.
inline bool touches_border(const Mask& mask) {
  for (int v = 0; v < mask.height; ++v)
    for (int u = 0; u < mask.width;
         u += (v == 0 || v == mask.height - 1) ? 1 : std::max(1, mask.width - 1))
      if (mask.at(u, v)) return true;
  return false;
}

/// @brief Keeps only the largest 4-connected foreground region of `mask` (in place);
/// returns its pixel count (0 if the mask is empty).
inline std::size_t keep_largest_region(Mask& mask) {
  const std::size_t n = std::size_t(mask.width) * std::size_t(mask.height);
  if (mask.data.size() != n)
    throw std::invalid_argument("abcm::init::keep_largest_region: bad mask");
  return detail::keep_heaviest_region(mask, [](std::size_t) { return 1.0; });
}

/// @brief Keeps only the 4-connected foreground region of `mask` with the largest sum of
/// `weight` (one value per pixel, e.g. how strongly each stands out from the background);
/// returns its pixel count (0 if the mask is empty).
/// @throws std::invalid_argument on a bad mask or a weight of another size.
inline std::size_t keep_strongest_region(Mask& mask, const std::vector<float>& weight) {
  const std::size_t n = std::size_t(mask.width) * std::size_t(mask.height);
  if (mask.data.size() != n || weight.size() != n)
    throw std::invalid_argument("abcm::init::keep_strongest_region: bad mask or weights");
  return detail::keep_heaviest_region(mask, [&](std::size_t p) { return double(weight[p]); });
}

/// @brief Outer boundary of the foreground region containing the first foreground pixel in
/// raster order (Moore-neighbour tracing), as a 2 x K closed chain of pixel centres
/// (u, v), counter-clockwise on the screen as seen with v pointing down (that is, clockwise
/// in a y-up frame). Empty when the mask has no foreground.
inline Eigen::Matrix2Xd trace_boundary(const Mask& mask) {
  int su = -1, sv = -1;
  for (int v = 0; v < mask.height && su < 0; ++v)
    for (int u = 0; u < mask.width; ++u)
      if (mask.at(u, v)) {
        su = u;
        sv = v;
        break;
      }
  if (su < 0) return Eigen::Matrix2Xd(2, 0);
  // 8 neighbours clockwise (screen) starting west
  const int du[8] = {-1, -1, 0, 1, 1, 1, 0, -1}, dv[8] = {0, -1, -1, -1, 0, 1, 1, 1};
  std::vector<std::array<int, 2>> pts;
  int u = su, v = sv, back = 0;  // we entered the start pixel from the west
  const std::size_t limit = 4 * std::size_t(mask.width) * std::size_t(mask.height) + 8;
  do {
    pts.push_back({u, v});
    bool moved = false;
    for (int k = 1; k <= 8; ++k) {
      const int d = (back + k) % 8;
      const int a = u + du[d], b = v + dv[d];
      if (mask.at(a, b)) {
        // new backtrack direction: the neighbour checked just before d, seen from (a, b)
        const int prev = (d + 7) % 8;
        const int pu = u + du[prev], pv = v + dv[prev];
        int nb = 0;
        for (int q = 0; q < 8; ++q)
          if (a + du[q] == pu && b + dv[q] == pv) nb = q;
        back = nb;
        u = a;
        v = b;
        moved = true;
        break;
      }
    }
    if (!moved || pts.size() > limit) break;  // isolated pixel, or a safety stop
  } while (!(u == su && v == sv));
  Eigen::Matrix2Xd out(2, Index(pts.size()));
  for (std::size_t i = 0; i < pts.size(); ++i)
    out.col(Index(i)) << pts[i][0], pts[i][1];
  return out;
}

namespace detail {
inline void douglas_peucker(const Eigen::Matrix2Xd& P, Index first, Index last, double tol,
                            std::vector<char>& keep) {
  if (last <= first + 1) return;
  const Eigen::Vector2d a = P.col(first), b = P.col(last);
  const Eigen::Vector2d ab = b - a;
  const double len = ab.norm();
  double worst = -1;
  Index at = first;
  for (Index i = first + 1; i < last; ++i) {
    const Eigen::Vector2d ap = P.col(i) - a;
    const double d = len > 0 ? std::abs(ab.x() * ap.y() - ab.y() * ap.x()) / len : ap.norm();
    if (d > worst) {
      worst = d;
      at = i;
    }
  }
  if (worst > tol) {
    keep[std::size_t(at)] = 1;
    douglas_peucker(P, first, at, tol, keep);
    douglas_peucker(P, at, last, tol, keep);
  }
}
}  // namespace detail

/// @brief Approximates a closed chain by a polygon whose vertices are a subset of the
/// chain's, no chain point farther than `tolerance` from it (Douglas-Peucker, split at the
/// point farthest from the first one so the closed chain is handled without a seam bias).
/// @throws std::invalid_argument for a negative tolerance.
inline Eigen::Matrix2Xd approximate_polygon(const Eigen::Matrix2Xd& chain, double tolerance) {
  if (!(tolerance >= 0))
    throw std::invalid_argument("abcm::init::approximate_polygon: tolerance < 0");
  const Index n = chain.cols();
  if (n <= 3) return chain;
  Index far = 0;
  double fd = -1;
  for (Index i = 1; i < n; ++i) {
    const double d = (chain.col(i) - chain.col(0)).squaredNorm();
    if (d > fd) {
      fd = d;
      far = i;
    }
  }
  Eigen::Matrix2Xd closed(2, n + 1);
  closed.leftCols(n) = chain;
  closed.col(n) = chain.col(0);
  std::vector<char> keep(std::size_t(n + 1), 0);
  keep[0] = keep[std::size_t(far)] = 1;
  detail::douglas_peucker(closed, 0, far, tolerance, keep);
  detail::douglas_peucker(closed, far, n, tolerance, keep);
  std::vector<Index> idx;
  for (Index i = 0; i < n; ++i)
    if (keep[std::size_t(i)]) idx.push_back(i);
  Eigen::Matrix2Xd out(2, Index(idx.size()));
  for (std::size_t k = 0; k < idx.size(); ++k)
    out.col(Index(k)) = chain.col(idx[k]);
  return out;
}

}  // namespace abcm::init
