// SPDX-License-Identifier: BSD-3-Clause
/// @file sensor.hpp
/// @brief Kinect v1 depth noise (axial noise, disparity quantisation, missing pixels along
/// silhouettes) and conversion of registered depth to an organized point cloud.
///
/// References (docs/simulation.md):
/// - C. V. Nguyen, S. Izadi, D. Lovell, "Modeling Kinect Sensor Noise for Improved 3D
///   Reconstruction and Tracking", 3DIMPVT 2012: axial noise
///   \f$ \sigma_z(z) = 0.0012 + 0.0019 (z - 0.4)^2 \f$ m (z in metres, surfaces facing the camera).
/// - K. Khoshelham, S. O. Elberink, "Accuracy and Resolution of Kinect Depth Data for Indoor
///   Mapping Applications", Sensors 12(2), 2012: depth from disparity \f$ z = f b / d \f$ with
///   disparity measured in 1/8 pixel, so the depth step grows as \f$ z^2 / (8 f b) \f$.
#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <random>
#include <vector>

#include "../io/point_cloud.hpp"
#include "camera.hpp"
#include "image.hpp"
#include "renderer.hpp"

namespace abcm::sim {

/// @brief Parameters of the Kinect v1 depth noise model.
template <class Scalar>
struct KinectNoise {
  bool enabled = true;                      ///< false: the sensor returns the exact rendering
  Scalar sigma_base = Scalar(0.0012);       ///< Nguyen et al.: constant term of sigma_z, metres
  Scalar sigma_quadratic = Scalar(0.0019);  ///< Nguyen et al.: quadratic coefficient, 1/m
  Scalar sigma_offset = Scalar(0.4);        ///< Nguyen et al.: distance of the minimum, metres
  bool quantize = true;                     ///< disparity quantisation (Khoshelham & Elberink)
  Scalar focal_ir = Scalar(580);            ///< IR camera focal length, pixels
  Scalar baseline = Scalar(0.075);          ///< projector-camera baseline, metres
  Scalar disparity_step = Scalar(0.125);    ///< disparity resolution, pixels (1/8)
  Scalar min_range = Scalar(0.45);          ///< nearer surfaces are not measured (NaN), metres
  Scalar max_range = Scalar(4.0);           ///< farther surfaces are not measured (NaN), metres
  Scalar edge_jump = Scalar(0.015);         ///< a neighbour this much nearer makes a silhouette, m
  Scalar edge_dropout = Scalar(0.7);  ///< probability that a pixel behind a silhouette is missing
  Scalar front_edge_dropout = Scalar(0.25);  ///< same for the pixel in front of the silhouette
  Scalar random_dropout = Scalar(0.001);     ///< probability of any pixel missing
  int color_noise = 3;  ///< colour noise: integers in [-color_noise, color_noise] per channel

  /// Axial standard deviation \f$ \sigma_z(z) = 0.0012 + 0.0019 (z - 0.4)^2 \f$ (Nguyen 2012).
  Scalar axial_sigma(Scalar z) const {
    const Scalar d = z - sigma_offset;
    return sigma_base + sigma_quadratic * d * d;
  }
  /// Depth quantisation step \f$ z^2 \delta_d / (f b) \f$ at depth z (Khoshelham & Elberink 2012).
  Scalar quantization_step(Scalar z) const {
    return z * z * disparity_step / (focal_ir * baseline);
  }
  /// Depth after disparity quantisation: \f$ d = f b / z \f$ rounded to `disparity_step`.
  Scalar quantize_depth(Scalar z) const {
    using std::round;
    const Scalar fb = focal_ir * baseline;
    const Scalar d = round(fb / z / disparity_step) * disparity_step;
    return d > Scalar(0) ? fb / d : z;
  }
};

namespace detail {
/// A fixed table of standard normal samples (mean 0, std 1 exactly), for fast per-pixel noise.
inline const std::vector<float>& normal_table() {
  static const std::vector<float> table = [] {
    std::vector<float> t(1 << 12);  // 16 KB: stays in the L1 cache
    std::mt19937 rng(12345);
    std::normal_distribution<double> n(0.0, 1.0);
    double s = 0, s2 = 0;
    std::vector<double> v(t.size());
    for (auto& x : v) {
      x = n(rng);
      s += x;
    }
    const double mean = s / double(v.size());
    for (auto& x : v)
      s2 += (x - mean) * (x - mean);
    const double sd = std::sqrt(s2 / double(v.size()));
    for (std::size_t i = 0; i < v.size(); ++i)
      t[i] = static_cast<float>((v[i] - mean) / sd);
    return t;
  }();
  return table;
}

/// xorshift64* generator: fast, deterministic per frame.
struct FastRng {
  std::uint64_t s;
  explicit FastRng(std::uint64_t seed) : s(mix64(seed) | 1ULL) {}
  std::uint64_t next() {
    s ^= s >> 12;
    s ^= s << 25;
    s ^= s >> 27;
    return s * 2685821657736338717ULL;
  }
  /// A standard normal sample from the top 12 bits of `r`.
  static float normal_of(std::uint64_t r, const float* table) { return table[r >> 52]; }
  /// A uniform sample in [0, 1) from the low 24 bits of `r`.
  static float uniform_of(std::uint64_t r) {
    return static_cast<float>(r & 0xFFFFFFu) * (1.0f / 16777216.0f);
  }
};

/// A fixed random pattern (2 M entries) of integers uniform in [-amp, amp], for colour noise.
inline const std::vector<std::int8_t>& color_noise_pattern(int amp) {
  static thread_local int cached_amp = -1;
  static thread_local std::vector<std::int8_t> pattern;
  if (cached_amp != amp) {
    FastRng rng(777);
    const std::uint64_t range = static_cast<std::uint64_t>(2 * amp + 1);
    pattern.resize(std::size_t(1) << 21);
    for (auto& p : pattern)
      p = static_cast<std::int8_t>(static_cast<int>(((rng.next() >> 32) * range) >> 32) - amp);
    cached_amp = amp;
  }
  return pattern;
}
}  // namespace detail

/// @brief Applies the Kinect noise model to a noise-free rendering, in place (depth +inf, as
/// Renderer::begin() leaves empty pixels, becomes NaN like any out-of-range depth): missing pixels
/// along silhouettes (judged on the clean depth), axial Gaussian noise, disparity
/// quantisation, range limits, random dropouts and colour noise. Deterministic from `seed`.
/// @param scratch reusable work buffer (resized as needed), to avoid a per-frame allocation.
template <class Scalar>
void apply_kinect_noise(RenderBuffers& buffers, const KinectNoise<Scalar>& noise,
                        std::uint64_t seed, std::vector<std::uint8_t>& scratch) {
  if (!noise.enabled) return;
  detail::FastRng rng(seed);
  DepthImage& depth = buffers.depth;
  const Index w = depth.cols(), h = depth.rows();
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const float jump = static_cast<float>(noise.edge_jump);
  // silhouettes on the clean depth: 1 = a neighbour is nearer by > jump (behind the edge),
  // 2 = a neighbour is farther by > jump (in front of it). NaN compares false: no edge.
  scratch.assign(static_cast<std::size_t>(depth.size()), 0);
  std::uint8_t* edge = scratch.data();
  const float* d = depth.data();
  auto mark = [&](Index a, Index b) {  // a and b are neighbours
    const float za = d[a], zb = d[b];
    if (zb < za - jump) {
      edge[a] = 1;
      if (edge[b] == 0) edge[b] = 2;
    } else if (za < zb - jump) {
      edge[b] = 1;
      if (edge[a] == 0) edge[a] = 2;
    }
  };
  for (Index y = 0; y < h; ++y)
    for (Index x = 0; x < w; ++x) {
      const Index i = y * w + x;
      if (x + 1 < w) mark(i, i + 1);
      if (y + 1 < h) mark(i, i + w);
    }
  const float p_back = static_cast<float>(noise.edge_dropout);
  const float p_front = static_cast<float>(noise.front_edge_dropout);
  const float p_keep = 1.0f - static_cast<float>(noise.random_dropout);
  const float zmin = static_cast<float>(noise.min_range),
              zmax = static_cast<float>(noise.max_range);
  const float s0 = static_cast<float>(noise.sigma_base),
              s2 = static_cast<float>(noise.sigma_quadratic);
  const float z0 = static_cast<float>(noise.sigma_offset);
  const float fb = static_cast<float>(noise.focal_ir * noise.baseline);
  const float step = static_cast<float>(noise.disparity_step), inv_step = 1.0f / step;
  const bool quantize = noise.quantize;
  float* z = depth.data();
  const float* table = detail::normal_table().data();
  for (Index i = 0; i < depth.size(); ++i) {
    const float zi = z[i];
    if (!(zi >= zmin && zi <= zmax)) {  // also NaN
      z[i] = nan;
      continue;
    }
    const std::uint64_t r = rng.next();
    const float u = detail::FastRng::uniform_of(r);
    const std::uint8_t e = edge[i];
    if ((e == 1 && u < p_back) || (e == 2 && u < p_front) || u > p_keep) {
      z[i] = nan;
      continue;
    }
    const float dz = zi - z0;
    float zn = zi + (s0 + s2 * dz * dz) * detail::FastRng::normal_of(r, table);
    if (quantize && zn > 0.0f) {
      const float disp = static_cast<float>(static_cast<int>(fb / zn * inv_step + 0.5f)) * step;
      if (disp > 0.0f) zn = fb / disp;
    }
    z[i] = zn;
  }
  const int amp = std::min(noise.color_noise, 127);
  if (amp > 0) {
    // integer noise uniform in [-amp, amp] per channel: a window of a fixed random pattern
    // at a random offset per frame (cheap, and independent enough between frames)
    const std::vector<std::int8_t>& pattern = detail::color_noise_pattern(amp);
    const std::size_t n = buffers.color.data.size();
    const std::size_t span = pattern.size() > n ? pattern.size() - n : 1;
    const std::int8_t* q = pattern.data() + (n < pattern.size() ? rng.next() % span : 0);
    std::uint8_t* c = buffers.color.data.data();
    const std::size_t m = std::min(n, pattern.size());
    for (std::size_t k = 0; k < m; ++k) {
      const int v = static_cast<int>(c[k]) + static_cast<int>(q[k]);
      c[k] = static_cast<std::uint8_t>(v < 0 ? 0 : (v > 255 ? 255 : v));
    }
  }
}

/// @brief apply_kinect_noise() with a temporary work buffer.
template <class Scalar>
void apply_kinect_noise(RenderBuffers& buffers, const KinectNoise<Scalar>& noise,
                        std::uint64_t seed) {
  std::vector<std::uint8_t> scratch;
  apply_kinect_noise(buffers, noise, seed, scratch);
}

/// @brief Back-projects registered depth (and colour) to an organized io::PointCloud in the
/// camera frame (NaN points where the depth is missing), reusing the storage of `cloud`.
/// View it with `abcm::perception::OrganizedCloud<Scalar>::from_packed(cloud.xyz, w, h)`.
template <class Scalar>
void depth_to_cloud(const DepthImage& depth, const ColorImage& color, const Intrinsics<Scalar>& k,
                    io::PointCloud<Scalar>& cloud) {
  const int w = static_cast<int>(depth.cols()), h = static_cast<int>(depth.rows());
  cloud.width = w;
  cloud.height = h;
  if (cloud.xyz.cols() != depth.size()) cloud.xyz.resize(3, depth.size());
  const bool with_colour = color.width == w && color.height == h && color.channels == 3;
  cloud.rgba.resize(with_colour ? static_cast<std::size_t>(4 * depth.size()) : 0);
  const Scalar nan = std::numeric_limits<Scalar>::quiet_NaN();
  const Scalar ifx = Scalar(1) / k.fx, ify = Scalar(1) / k.fy;
  Scalar* p = cloud.xyz.data();
  const float* d = depth.data();
  for (int y = 0; y < h; ++y) {
    const Scalar ry = (Scalar(y) - k.cy) * ify;
    for (int x = 0; x < w; ++x, p += 3, ++d) {
      const Scalar z = Scalar(*d);
      if (!(z == z)) {
        p[0] = p[1] = p[2] = nan;
        continue;
      }
      p[0] = (Scalar(x) - k.cx) * ifx * z;
      p[1] = ry * z;
      p[2] = z;
    }
  }
  if (with_colour) {
    const std::uint8_t* c = color.data.data();
    std::uint8_t* o = cloud.rgba.data();
    for (Index i = 0; i < depth.size(); ++i, c += 3, o += 4) {
      o[0] = c[0];
      o[1] = c[1];
      o[2] = c[2];
      o[3] = 255;
    }
  }
}

/// @brief Back-projects registered depth to a new organized cloud in the camera frame.
template <class Scalar>
io::PointCloud<Scalar> depth_to_cloud(const DepthImage& depth, const ColorImage& color,
                                      const Intrinsics<Scalar>& k) {
  io::PointCloud<Scalar> cloud;
  depth_to_cloud(depth, color, k, cloud);
  return cloud;
}

}  // namespace abcm::sim
