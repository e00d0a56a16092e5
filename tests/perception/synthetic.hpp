// SPDX-License-Identifier: BSD-3-Clause
// Synthetic organized clouds ray-cast from a few analytic shapes, for the perception
// tests and benchmarks (independent of abcm/sim, so the algorithms are checked alone).
#pragma once

#include <abcm/perception/organized_cloud.hpp>
#include <cmath>
#include <limits>
#include <random>
#include <vector>

namespace abcm_test {

/// A planar annulus (or disc with inner = 0) centred at `centre`, normal `normal`.
struct Annulus {
  Eigen::Vector3d centre;
  Eigen::Vector3d normal;
  double inner = 0.0, outer = 1.0;
};

/// Packed xyz (3 x w*h) of a scene: a table plane z = table_z plus annuli, NaN where nothing
/// is hit; optional Gaussian depth noise (sigma at 1 m, growing with z^2).
inline Eigen::Matrix<float, 3, Eigen::Dynamic> render(
    const std::vector<Annulus>& shapes, double table_z, int w = 640, int h = 480,
    double noise_sigma = 0.0, unsigned seed = 1,
    const abcm::perception::PinholeIntrinsics<double>& k = {}) {
  Eigen::Matrix<float, 3, Eigen::Dynamic> xyz(3, w * h);
  std::mt19937 rng(seed);
  std::normal_distribution<double> gauss(0.0, 1.0);
  const float nan = std::numeric_limits<float>::quiet_NaN();
  for (int v = 0; v < h; ++v)
    for (int u = 0; u < w; ++u) {
      const Eigen::Vector3d d((u - k.cx) / k.fx, (v - k.cy) / k.fy, 1.0);
      double best = table_z > 0 ? table_z : std::numeric_limits<double>::infinity();
      for (const auto& s : shapes) {
        const double den = s.normal.dot(d);
        if (std::abs(den) < 1e-9) continue;
        const double t = s.normal.dot(s.centre) / den;
        if (!(t > 0) || t >= best) continue;
        const double r = (t * d - s.centre).norm();
        if (r >= s.inner && r <= s.outer) best = t;
      }
      const int i = v * w + u;
      if (!std::isfinite(best)) {
        xyz.col(i).setConstant(nan);
        continue;
      }
      const double z = best * (1.0 + noise_sigma * best * gauss(rng));
      xyz.col(i) = (z * d).cast<float>();
    }
  return xyz;
}

}  // namespace abcm_test
