// SPDX-License-Identifier: BSD-3-Clause
/// @file colour_segmentation.hpp
/// @brief Foreground segmentation of a garment in a colour photograph without depth (Sec. VI,
/// step 1 when no depth image exists): a floor of several tones and grain (wooden boards),
/// uneven light (a lamp off the image centre, dark corners), soft shadows and garments whose
/// colour is close to the floor's.
///
/// The image is summarised in cells of a few pixels (mean colour and the luminance spread of
/// the 3 x 3 cells around, a texture measure: wood grain is textured, cloth far less); the
/// light is modelled as a smooth gain (the exponential of a quadratic in the image
/// coordinates) fitted to the background's luminance, and divided out. The border samples the
/// background, whose colour-and-texture mixture (colour_mixture.hpp) seeds the garment where it
/// is unlikely; both mixtures are then refined a few times, with the log-likelihood ratio
/// averaged over neighbouring cells, the largest region kept and its holes filled. The cell
/// mask's outline is finally decided per pixel.
#pragma once

#include <Eigen/Core>
#include <Eigen/Dense>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <stdexcept>
#include <vector>

#include "colour_mixture.hpp"
#include "contour.hpp"
#include "segmentation.hpp"

namespace abcm::init {

/// @brief Fills the holes of `mask` in place: background pixels that no 4-connected path
/// of background pixels joins to the image border become foreground.
/// @throws std::invalid_argument on a bad mask.
inline void fill_holes(Mask& mask) {
  const std::size_t W = std::size_t(std::max(mask.width, 0)),
                    H = std::size_t(std::max(mask.height, 0));
  if (mask.data.size() != W * H) throw std::invalid_argument("abcm::init::fill_holes: bad mask");
  std::vector<std::uint8_t> outside(W * H, 0);
  std::vector<std::size_t> stack;
  auto push = [&](std::size_t p) {
    if (!mask.data[p] && !outside[p]) {
      outside[p] = 1;
      stack.push_back(p);
    }
  };
  for (std::size_t u = 0; u < W; ++u) {
    push(u);
    push((H - 1) * W + u);
  }
  for (std::size_t v = 0; v < H; ++v) {
    push(v * W);
    push(v * W + W - 1);
  }
  while (!stack.empty()) {
    const std::size_t p = stack.back();
    stack.pop_back();
    const std::size_t u = p % W, v = p / W;
    if (u > 0) push(p - 1);
    if (u + 1 < W) push(p + 1);
    if (v > 0) push(p - W);
    if (v + 1 < H) push(p + W);
  }
  for (std::size_t p = 0; p < W * H; ++p)
    if (!outside[p]) mask.data[p] = 1;
}

namespace detail {

/// Colour and texture of the cells of an image, and the smooth light gain divided out of them.
struct ColourCells {
  using Feature = DiagonalMixture<4>::Feature;
  int cell = 1, cw = 0, ch = 0;  // cell size (pixels) and the cell grid
  std::vector<Feature> raw;      // mean R, G, B and the luminance spread, per cell
  std::vector<float> texture;    // luminance spread of the 3 x 3 cells around
  Eigen::Matrix<double, 6, 1> light = Eigen::Matrix<double, 6, 1>::Zero();  // log gain coeffs

  static Eigen::Matrix<double, 6, 1> basis(double x, double y) {
    Eigen::Matrix<double, 6, 1> b;
    b << 1, x, y, x * x, y * y, x * y;
    return b;
  }
  // image coordinates normalised to [-1, 1]
  double nx(double u) const { return 2 * u / double(cw) - 1; }
  double ny(double v) const { return 2 * v / double(ch) - 1; }
  double gain(double cu, double cv) const { return std::exp(basis(nx(cu), ny(cv)).dot(light)); }

  /// The feature of cell c with the light divided out.
  Feature feature(std::size_t c, double texture_weight) const {
    const double g = gain(double(c % std::size_t(cw)) + 0.5, double(c / std::size_t(cw)) + 0.5);
    const Feature& r = raw[c];
    return {float(r[0] / g), float(r[1] / g), float(r[2] / g),
            float(texture_weight * texture[c] / g)};
  }

  /// Fits the log light gain to the luminance of the cells with select(c) true (least
  /// squares, mean gain 1 over them); keeps the previous fit when too few are selected.
  template <class Select>
  void fit_light(Select select) {
    Eigen::Matrix<double, 6, 6> A = Eigen::Matrix<double, 6, 6>::Zero();
    Eigen::Matrix<double, 6, 1> b = Eigen::Matrix<double, 6, 1>::Zero();
    double count = 0, mean_log = 0;
    for (std::size_t c = 0; c < raw.size(); ++c) {
      if (!select(c)) continue;
      const double lum = (double(raw[c][0]) + raw[c][1] + raw[c][2]) / 3.0;
      const double l = std::log(std::max(lum, 1.0));
      const auto q =
          basis(nx(double(c % std::size_t(cw)) + 0.5), ny(double(c / std::size_t(cw)) + 0.5));
      A += q * q.transpose();
      b += l * q;
      mean_log += l;
      count += 1;
    }
    if (count < 50) return;
    A.diagonal().array() += 1e-6 * count;
    Eigen::Matrix<double, 6, 1> coeff = A.ldlt().solve(b);
    if (!coeff.allFinite()) return;
    coeff[0] -= mean_log / count;  // gain 1 on average: colours keep their scale
    light = coeff;
  }
};

/// Per channel grey-level closing (maximum, then minimum over a (2 r + 1)^2 square, each as
/// two separable passes) of a width x height RGB image: dark lines and stripes narrower than
/// the square (gaps between floor boards, dark wood grain) vanish, while the outline of any
/// region wider than it stays where it is.
inline std::vector<std::uint8_t> colour_closing(int width, int height,
                                                const std::vector<std::uint8_t>& rgb, int r) {
  if (r <= 0) return rgb;
  const std::size_t W = std::size_t(width), H = std::size_t(height);
  std::vector<std::uint8_t> a = rgb, b(rgb.size());
  auto pass = [&](const std::vector<std::uint8_t>& in, std::vector<std::uint8_t>& out, bool rows,
                  bool take_max) {
    for (std::size_t v = 0; v < H; ++v)
      for (std::size_t u = 0; u < W; ++u)
        for (std::size_t k = 0; k < 3; ++k) {
          std::uint8_t best = take_max ? 0 : 255;
          for (int d = -r; d <= r; ++d) {
            const long x = long(rows ? u : v) + d;
            if (x < 0 || x >= long(rows ? W : H)) continue;
            const std::size_t q = rows ? v * W + std::size_t(x) : std::size_t(x) * W + u;
            const std::uint8_t c = in[3 * q + k];
            best = take_max ? std::max(best, c) : std::min(best, c);
          }
          out[3 * (v * W + u) + k] = best;
        }
  };
  pass(a, b, true, true);
  pass(b, a, false, true);
  pass(a, b, true, false);
  pass(b, a, false, false);
  return a;
}

/// The cells of a width x height RGB image, `cell` pixels square (the last row and column
/// take what is left).
/// The colour of a cell is the mean of `closed` (colour_closing() of `rgb`), its texture the
/// luminance spread of `rgb`.
inline ColourCells make_colour_cells(int width, int height, const std::vector<std::uint8_t>& rgb,
                                     const std::vector<std::uint8_t>& closed, int cell) {
  ColourCells g;
  g.cell = cell;
  g.cw = (width + cell - 1) / cell;
  g.ch = (height + cell - 1) / cell;
  const std::size_t nc = std::size_t(g.cw) * std::size_t(g.ch);
  std::vector<double> sum(nc * 3, 0.0), lum(nc, 0.0), lum2(nc, 0.0), count(nc, 0.0);
  for (int v = 0; v < height; ++v)
    for (int u = 0; u < width; ++u) {
      const std::size_t c = std::size_t(v / cell) * std::size_t(g.cw) + std::size_t(u / cell);
      const std::size_t p = std::size_t(v) * std::size_t(width) + std::size_t(u);
      const std::uint8_t* px = &rgb[3 * p];
      const double l = (double(px[0]) + px[1] + px[2]) / 3.0;
      for (int k = 0; k < 3; ++k)
        sum[3 * c + std::size_t(k)] += closed[3 * p + std::size_t(k)];
      lum[c] += l;
      lum2[c] += l * l;
      count[c] += 1;
    }
  g.raw.assign(nc, ColourCells::Feature{});
  g.texture.assign(nc, 0.0f);
  std::vector<float> spread(nc, 0.0f);
  for (std::size_t c = 0; c < nc; ++c)
    for (int k = 0; k < 3; ++k)
      g.raw[c][std::size_t(k)] = float(sum[3 * c + std::size_t(k)] / count[c]);
  for (int cv = 0; cv < g.ch; ++cv)
    for (int cu = 0; cu < g.cw; ++cu) {
      double s = 0, s2 = 0, n = 0;
      for (int dv = -1; dv <= 1; ++dv)
        for (int du = -1; du <= 1; ++du) {
          const int a = cu + du, b = cv + dv;
          if (a < 0 || b < 0 || a >= g.cw || b >= g.ch) continue;
          const std::size_t q = std::size_t(b) * std::size_t(g.cw) + std::size_t(a);
          s += lum[q];
          s2 += lum2[q];
          n += count[q];
        }
      const double m = s / n;
      spread[std::size_t(cv) * std::size_t(g.cw) + std::size_t(cu)] =
          float(std::sqrt(std::max(0.0, s2 / n - m * m)));
    }
  // the least spread of the windows that hold the cell (Kuwahara's trick): a cell of smooth
  // cloth beside the outline has a window inside the cloth, wood has none without grain
  for (int cv = 0; cv < g.ch; ++cv)
    for (int cu = 0; cu < g.cw; ++cu) {
      float best = std::numeric_limits<float>::max();
      for (int dv = -1; dv <= 1; ++dv)
        for (int du = -1; du <= 1; ++du) {
          const int a = cu + du, b = cv + dv;
          if (a < 0 || b < 0 || a >= g.cw || b >= g.ch) continue;
          best = std::min(best, spread[std::size_t(b) * std::size_t(g.cw) + std::size_t(a)]);
        }
      g.texture[std::size_t(cv) * std::size_t(g.cw) + std::size_t(cu)] = best;
    }
  return g;
}

/// `mask` eroded by a (2 r + 1)^2 square (pixels outside the image count as background).
inline Mask erode(const Mask& mask, int r) {
  Mask a = mask, b = mask;
  const int W = mask.width, H = mask.height;
  for (int v = 0; v < H; ++v)
    for (int u = 0; u < W; ++u) {
      std::uint8_t keep = 1;
      for (int d = -r; d <= r && keep; ++d)
        keep = mask.at(u + d, v);
      a.data[std::size_t(v) * std::size_t(W) + std::size_t(u)] = keep;
    }
  for (int v = 0; v < H; ++v)
    for (int u = 0; u < W; ++u) {
      std::uint8_t keep = 1;
      for (int d = -r; d <= r && keep; ++d)
        keep = a.at(u, v + d);
      b.data[std::size_t(v) * std::size_t(W) + std::size_t(u)] = keep;
    }
  return b;
}

/// The mean over the (2 r + 1)^2 window around each cell of `x` (a cw x ch grid).
inline std::vector<float> box_mean(const std::vector<float>& x, int cw, int ch, int r) {
  std::vector<float> tmp(x.size()), out(x.size());
  for (int v = 0; v < ch; ++v)
    for (int u = 0; u < cw; ++u) {
      double s = 0;
      int n = 0;
      for (int a = std::max(0, u - r); a <= std::min(cw - 1, u + r); ++a, ++n)
        s += x[std::size_t(v) * std::size_t(cw) + std::size_t(a)];
      tmp[std::size_t(v) * std::size_t(cw) + std::size_t(u)] = float(s / n);
    }
  for (int v = 0; v < ch; ++v)
    for (int u = 0; u < cw; ++u) {
      double s = 0;
      int n = 0;
      for (int b = std::max(0, v - r); b <= std::min(ch - 1, v + r); ++b, ++n)
        s += tmp[std::size_t(b) * std::size_t(cw) + std::size_t(u)];
      out[std::size_t(v) * std::size_t(cw) + std::size_t(u)] = float(s / n);
    }
  return out;
}

}  // namespace detail

/// @brief Foreground mask of a garment from colour alone (no depth, unknown table plane), as
/// described in the file comment; the steps and their parameters:
/// 1. cells of `s.colour_cell` pixels (0: about 1/400 of the longer side), colours taken after
///    a closing of radius `s.colour_closing` (at 1280 columns); texture = the least luminance
///    spread of the 3 x 3-cell windows holding the cell, times `s.colour_texture_weight`;
/// 2. the light gain fitted to the border ring (`s.border` pixels, at least 3 % of the
///    smaller side), then to the background (`s.colour_light`);
/// 3. a background mixture (`s.colour_background_components`, spread at least
///    `s.colour_background_spread`) of the ring; the background may also appear darkened
///    (shadow: 0.85, 0.7, 0.55) or brightened (highlight: 1.2, 1.4) at a cost of
///    `s.colour_light_cost` (`s.colour_light_tolerance`);
/// 4. the seed: cells less likely under it than the `s.colour_seed_quantile` of the ring's
///    own cells by `s.colour_seed_margin`; of its regions the one that stands out most in
///    total (not the largest: a floor board of another tone can be larger than a cap);
/// 5. `s.colour_iterations` refinements: a garment mixture (`s.colour_garment_components`)
///    from the seed's more outstanding half, later from the mask's inside; the background's
///    from the rest; the log-likelihood ratio (bounded by `s.colour_cap`) averaged over 3 x 3
///    cells; the region that overlaps the previous mask most; holes filled;
/// 6. within two cells of the outline each pixel goes to the class of the nearer colour, the
///    background's also in shadow or highlight (a pixel that mixes garment and floor is
///    garment when it is more than half garment).
/// An image in which nothing stands out gives an empty mask.
/// @throws std::invalid_argument on size mismatches or an image smaller than its border.
inline Mask segment_by_colour(int width, int height, const std::vector<std::uint8_t>& rgb,
                              const SegmentationSettings& s = {}) {
  using Feature = detail::ColourCells::Feature;
  const std::size_t n = std::size_t(std::max(width, 0)) * std::size_t(std::max(height, 0));
  if (width <= 2 * s.border || height <= 2 * s.border || rgb.size() != 3 * n || s.border < 1 ||
      s.colour_cell < 0 || s.colour_closing < 0 || s.colour_iterations < 0)
    throw std::invalid_argument("abcm::init::segment_by_colour: bad image size or settings");
  Mask m;
  m.width = width;
  m.height = height;
  m.data.assign(n, 0);
  // 1. cells
  const int longer = std::max(width, height);
  const int cell = s.colour_cell > 0 ? s.colour_cell : std::max(1, (longer + 200) / 400);
  const int close_radius = (s.colour_closing * longer + 639) / 1280;
  const std::vector<std::uint8_t> closed = detail::colour_closing(width, height, rgb, close_radius);
  detail::ColourCells g = detail::make_colour_cells(width, height, rgb, closed, cell);
  const std::size_t nc = g.raw.size();
  const int ring_px = std::max(s.border, int(0.03 * std::min(width, height)));
  const int ring = std::max(1, (ring_px + cell - 1) / cell);
  auto on_ring = [&](std::size_t c) {
    const int u = int(c % std::size_t(g.cw)), v = int(c / std::size_t(g.cw));
    return u < ring || v < ring || u >= g.cw - ring || v >= g.ch - ring;
  };
  Mask cells;
  cells.width = g.cw;
  cells.height = g.ch;
  cells.data.assign(nc, 0);
  // 2. light
  if (s.colour_light) g.fit_light(on_ring);
  std::vector<Feature> feature(nc);
  auto update_features = [&] {
    for (std::size_t c = 0; c < nc; ++c)
      feature[c] = g.feature(c, s.colour_texture_weight);
  };
  update_features();
  std::vector<Feature> sample;
  auto collect = [&](auto select) {
    sample.clear();
    for (std::size_t c = 0; c < nc; ++c)
      if (select(c)) sample.push_back(feature[c]);
  };
  // 3. background
  DiagonalMixture<4> bg, fg;
  const float bg_floor = float(s.colour_background_spread * s.colour_background_spread);
  // (a Gaussian of under 2 % of the ring is the tip of a garment that reaches into it)
  collect(on_ring);
  bg.fit(sample, s.colour_background_components, 6, bg_floor, 5000);
  if (bg.empty()) return m;
  // a rare and smooth colour of the ring is a garment reaching into it, not the floor (rare
  // and textured ones are the gaps between boards)
  std::vector<float> ring_texture;
  for (const auto& f : sample)
    ring_texture.push_back(f[3]);
  std::nth_element(ring_texture.begin(),
                   ring_texture.begin() + std::ptrdiff_t(ring_texture.size() / 2),
                   ring_texture.end());
  const float median_texture = ring_texture[ring_texture.size() / 2];
  bg.drop_if([&](std::size_t c) { return bg.weight(c) < 0.02 && bg.mean(c)[3] < median_texture; });
  const double light_factors[5] = {0.85, 0.7, 0.55, 1.2, 1.4};
  // a cell as likely as the ring's typical one needs no shadow or highlight to explain it
  double typical = 0;
  auto background = [&](const Feature& f) {
    double best = bg.log_density(f);
    if (s.colour_light_tolerance && best < typical)
      for (double a : light_factors) {
        const Feature d{float(f[0] / a), float(f[1] / a), float(f[2] / a), float(f[3] / a)};
        best = std::max(best, bg.log_density(d) - s.colour_light_cost);
      }
    return best;
  };
  // 4. seed
  std::vector<double> ring_score;
  for (std::size_t c = 0; c < nc; ++c)
    if (on_ring(c)) ring_score.push_back(-bg.log_density(feature[c]));
  std::nth_element(ring_score.begin(), ring_score.begin() + std::ptrdiff_t(ring_score.size() / 2),
                   ring_score.end());
  typical = -ring_score[ring_score.size() / 2];
  for (std::size_t c = 0, k = 0; c < nc; ++c)
    if (on_ring(c)) ring_score[k++] = -background(feature[c]);
  std::sort(ring_score.begin(), ring_score.end());
  const double quantile = std::clamp(s.colour_seed_quantile, 0.0, 1.0);
  const double threshold = ring_score[std::min(ring_score.size() - 1,
                                               std::size_t(quantile * double(ring_score.size())))] +
                           s.colour_seed_margin;
  std::vector<float> excess(nc, 0.0f);
  for (std::size_t c = 0; c < nc; ++c) {
    const double e = -background(feature[c]) - threshold;
    cells.data[c] = !on_ring(c) && e > 0 ? 1 : 0;
    excess[c] = float(std::min(e, 50.0));
  }
  keep_strongest_region(cells, excess);
  // 5. refinements
  std::vector<float> llr(nc), overlap(nc);
  for (int it = 0; it < s.colour_iterations; ++it) {
    std::size_t inside = 0;
    for (auto d : cells.data)
      inside += d;
    if (inside < 10) break;
    if (s.colour_light) {
      g.fit_light([&](std::size_t c) { return cells.data[c] == 0; });
      update_features();
    }
    Mask source = cells;
    if (it == 0) {  // the seed's more outstanding half (it can take in brighter floor around)
      std::vector<float> e;
      for (std::size_t c = 0; c < nc; ++c)
        if (cells.data[c]) e.push_back(excess[c]);
      std::nth_element(e.begin(), e.begin() + std::ptrdiff_t(e.size() / 2), e.end());
      const float median = e[e.size() / 2];
      for (std::size_t c = 0; c < nc; ++c)
        source.data[c] = cells.data[c] && excess[c] >= median;
    } else {  // the inside (the outline mixes in the floor and the shadow)
      const Mask core = detail::erode(cells, 2);
      std::size_t core_size = 0;
      for (auto d : core.data)
        core_size += d;
      if (core_size * 4 >= inside) source = core;
    }
    collect([&](std::size_t c) { return source.data[c] != 0; });
    fg.fit(sample, s.colour_garment_components, 6, 4.0f, 5000, s.colour_garment_min_weight);
    collect([&](std::size_t c) { return cells.data[c] == 0; });
    bg.fit(sample, s.colour_background_components, 6, bg_floor, 5000);
    for (std::size_t c = 0; c < nc; ++c) {
      const double garment = fg.log_density(feature[c]), plain = bg.log_density(feature[c]);
      // a shadow or highlight only lowers the ratio, which is bounded below by -cap
      llr[c] = float(
          std::clamp(garment - (garment - plain < -s.colour_cap ? plain : background(feature[c])),
                     -s.colour_cap, s.colour_cap));
    }
    const std::vector<float> smooth = detail::box_mean(llr, g.cw, g.ch, 1);
    for (std::size_t c = 0; c < nc; ++c) {
      overlap[c] = cells.data[c] ? smooth[c] : 0.0f;
      cells.data[c] = smooth[c] > 0 ? 1 : 0;
    }
    keep_strongest_region(cells, overlap);
    fill_holes(cells);
  }
  if (fg.empty()) return m;
  // 6. pixels along the outline
  // the squared distance to the nearest colour of `mix`, also in shadow or highlight if `lit`
  auto nearest = [&](const DiagonalMixture<4>& mix, const float* f, bool lit) {
    double best = std::numeric_limits<double>::max();
    for (std::size_t c = 0; c < mix.components(); ++c) {
      if (mix.weight(c) < 0.02) continue;
      for (int i = -1; i < (lit ? 5 : 0); ++i) {
        const double a = i < 0 ? 1.0 : light_factors[i];
        double d = 0;
        for (int k = 0; k < 3; ++k) {
          const double e = double(f[k]) - a * mix.mean(c)[std::size_t(k)];
          d += e * e;
        }
        best = std::min(best, d);
      }
    }
    return best;
  };
  const int band = 2;
  std::vector<std::uint8_t> near_outline(nc, 0);
  for (int cv = 0; cv < g.ch; ++cv)
    for (int cu = 0; cu < g.cw; ++cu) {
      const std::uint8_t own = cells.at(cu, cv);
      bool edge = false;
      for (int dv = -band; dv <= band && !edge; ++dv)
        for (int du = -band; du <= band && !edge; ++du) {
          const int a = cu + du, b = cv + dv;
          edge = a >= 0 && b >= 0 && a < g.cw && b < g.ch && cells.at(a, b) != own;
        }
      near_outline[std::size_t(cv) * std::size_t(g.cw) + std::size_t(cu)] = edge;
    }
  for (int v = 0; v < height; ++v)
    for (int u = 0; u < width; ++u) {
      const std::size_t c = std::size_t(v / cell) * std::size_t(g.cw) + std::size_t(u / cell);
      const std::size_t p = std::size_t(v) * std::size_t(width) + std::size_t(u);
      std::uint8_t label = cells.data[c];
      if (near_outline[c]) {
        const double gain = g.gain((u + 0.5) / cell, (v + 0.5) / cell);
        const std::uint8_t* px = &closed[3 * p];
        const float f[3] = {float(px[0] / gain), float(px[1] / gain), float(px[2] / gain)};
        label = nearest(fg, f, false) < nearest(bg, f, s.colour_light_tolerance) ? 1 : 0;
      }
      m.data[p] = label;
    }
  keep_largest_region(m);
  fill_holes(m);
  return m;
}

}  // namespace abcm::init
