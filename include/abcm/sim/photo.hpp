// SPDX-License-Identifier: BSD-3-Clause
/// @file photo.hpp
/// @brief What makes a colour photograph of a garment on a floor harder than the renderer's
/// even light: uneven illumination (a lamp off the image centre, darker corners, an overall
/// exposure) and a soft contact shadow beside the garment, cast away from the light.
///
/// Used by `abcm evaluate-init --photo` (with Background::Wood and a 1280 x 1024 camera) to
/// measure colour-only initialisation on images like the CloPeMa photographs.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include "image.hpp"
#include "renderer.hpp"
#include "scenario.hpp"

namespace abcm::sim {

/// @brief Scenario options of a colour photograph of a garment of `colour` (RGB in [0, 1]) on a
/// wooden floor (Background::Wood, larger than the view): 1280 x 1024 pixels, focal length
/// `focal` pixels, seen from 1.0 m above the floor for size "child" and 1.5 m for "adult",
/// slightly tilted. Render with Scenario(category, "flat", seed, options), then
/// apply_photo_lighting(). @throws std::invalid_argument for a focal length <= 0.
template <class Scalar>
ScenarioOptions<Scalar> photo_scenario_options(const std::string& size, const Vec3<Scalar>& colour,
                                               Scalar focal = Scalar(1100)) {
  if (!(focal > Scalar(0)))
    throw std::invalid_argument("abcm::sim::photo_scenario_options: focal length must be > 0");
  ScenarioOptions<Scalar> so;
  so.size = size;
  so.background = Background::Wood;
  so.table_half_x = so.table_half_y = Scalar(3);
  so.garment_color = colour;
  Intrinsics<Scalar> k;
  k.width = 1280;
  k.height = 1024;
  k.fx = k.fy = focal;
  k.cx = Scalar(639.5);
  k.cy = Scalar(511.5);
  const Scalar height = size == "adult" ? Scalar(1.5) : Scalar(1);
  so.camera = Camera<Scalar>::look_at(height * Vec3<Scalar>(Scalar(0), Scalar(-0.12), Scalar(1)),
                                      Vec3<Scalar>::Zero(),
                                      Vec3<Scalar>(Scalar(0), Scalar(1), Scalar(0)), k);
  return so;
}

/// @brief The random photograph conditions of apply_photo_lighting(); each is drawn per image
/// (deterministic from the seed) up to the amount given here.
template <class Scalar>
struct PhotoLighting {
  Scalar exposure = Scalar(0.12);  ///< overall brightness factor in [1 - e, 1 + e]
  Scalar vignette = Scalar(0.5);   ///< darkening at the image corners: in [v / 3, v]
  /// the brightest point lies up to this fraction of the image size from the centre
  Scalar light_offset = Scalar(0.3);
  Scalar shadow = Scalar(0.3);  ///< darkening of the floor right beside the garment: [s / 2, s]
  /// 1/e width of the contact shadow, as a fraction of the image diagonal
  Scalar shadow_width = Scalar(0.004);
  /// the shadow's shift away from the light, as a fraction of the image diagonal
  Scalar shadow_offset = Scalar(0.003);
};

/// @brief Applies uneven light and a contact shadow to `color` (RGB, modified in place);
/// `label` (same size, PixelLabel) says where the garment is: the shadow falls on the other
/// pixels near it, on the side away from the light. O(width height).
/// @throws std::invalid_argument when the sizes do not match or an amount is negative or
/// not finite.
template <class Scalar>
void apply_photo_lighting(ColorImage& color, const LabelImage& label, std::uint64_t seed,
                          const PhotoLighting<Scalar>& s = {}) {
  const int w = static_cast<int>(color.width), h = static_cast<int>(color.height);
  if (color.channels != 3 || label.width != w || label.height != h || label.channels != 1 ||
      color.data.size() != std::size_t(w) * std::size_t(h) * 3)
    throw std::invalid_argument("abcm::sim::apply_photo_lighting: image sizes do not match");
  for (Scalar a :
       {s.exposure, s.vignette, s.light_offset, s.shadow, s.shadow_width, s.shadow_offset})
    if (!(a >= Scalar(0)) || !std::isfinite(double(a)))
      throw std::invalid_argument("abcm::sim::apply_photo_lighting: amounts must be >= 0");
  if (w == 0 || h == 0) return;
  std::mt19937_64 rng(detail::mix64(seed ^ 0x5eed0f1a9b7ULL));
  std::uniform_real_distribution<double> u(-1.0, 1.0), u01(0.0, 1.0);
  const double gain = 1.0 + double(s.exposure) * u(rng);
  const double vig = double(s.vignette) * (1.0 / 3.0 + 2.0 / 3.0 * u01(rng));
  const double lx = 0.5 * w * (1.0 + double(s.light_offset) * u(rng));
  const double ly = 0.5 * h * (1.0 + double(s.light_offset) * u(rng));
  const double shadow = double(s.shadow) * (0.5 + 0.5 * u01(rng));
  const double diag = std::hypot(double(w), double(h));
  const double width_px = std::max(0.5, double(s.shadow_width) * diag);
  // distance (chamfer 3-4, in pixels) of every pixel to the nearest garment pixel
  const std::size_t W = std::size_t(w), H = std::size_t(h);
  const float far = std::numeric_limits<float>::max() / 4;
  std::vector<float> dist(W * H, far);
  for (std::size_t p = 0; p < W * H; ++p)
    if (label.data[p] == kLabelGarment) dist[p] = 0;
  auto relax = [&](std::size_t p, std::size_t q, float c) {
    dist[p] = std::min(dist[p], dist[q] + c);
  };
  for (std::size_t v = 0; v < H; ++v)
    for (std::size_t x = 0; x < W; ++x) {
      const std::size_t p = v * W + x;
      if (x > 0) relax(p, p - 1, 1.0f);
      if (v > 0) {
        relax(p, p - W, 1.0f);
        if (x > 0) relax(p, p - W - 1, 1.4142f);
        if (x + 1 < W) relax(p, p - W + 1, 1.4142f);
      }
    }
  for (std::size_t v = H; v-- > 0;)
    for (std::size_t x = W; x-- > 0;) {
      const std::size_t p = v * W + x;
      if (x + 1 < W) relax(p, p + 1, 1.0f);
      if (v + 1 < H) {
        relax(p, p + W, 1.0f);
        if (x + 1 < W) relax(p, p + W + 1, 1.4142f);
        if (x > 0) relax(p, p + W - 1, 1.4142f);
      }
    }
  const double r2 = 0.25 * (double(w) * w + double(h) * h);
  for (int v = 0; v < h; ++v)
    for (int x = 0; x < w; ++x) {
      const std::size_t p = std::size_t(v) * W + std::size_t(x);
      const double dx = x - lx, dy = v - ly;
      double f = gain * (1.0 - vig * std::min(1.0, (dx * dx + dy * dy) / r2));
      if (label.data[p] != kLabelGarment && shadow > 0) {
        // the shadow at p is the garment's distance from p moved towards the light
        const double len = std::hypot(dx, dy);
        const double sx = len > 0 ? -dx / len : 0, sy = len > 0 ? -dy / len : 0;
        const int qx =
            std::clamp(int(std::lround(x + sx * double(s.shadow_offset) * diag)), 0, w - 1);
        const int qy =
            std::clamp(int(std::lround(v + sy * double(s.shadow_offset) * diag)), 0, h - 1);
        const float d = dist[std::size_t(qy) * W + std::size_t(qx)];
        if (d < far) f *= 1.0 - shadow * std::exp(-double(d) / width_px);
      }
      std::uint8_t* c = &color.data[3 * p];
      for (int k = 0; k < 3; ++k)
        c[k] = static_cast<std::uint8_t>(std::clamp(std::lround(double(c[k]) * f), 0L, 255L));
    }
}

}  // namespace abcm::sim
