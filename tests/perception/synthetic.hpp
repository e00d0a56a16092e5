// SPDX-License-Identifier: BSD-3-Clause
// Synthetic organized clouds ray-cast from a few analytic shapes and a one-opening garment,
// for the perception tests and benchmarks (independent of abcm/sim, so the algorithms are
// checked alone).
#pragma once

#include <abcm/core/models/garment.hpp>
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

/// N points of a circle of radius r centred at c in the plane z = c.z.
inline abcm::Points3<double> circle(int n, double r, const Eigen::Vector3d& c) {
  abcm::Points3<double> P(3, n);
  for (int i = 0; i < n; ++i) {
    const double t = 2 * EIGEN_PI * i / n;
    P.col(i) = c + Eigen::Vector3d(r * std::cos(t), r * std::sin(t), 0.0);
  }
  return P;
}

/// A one-opening garment (a cap rim) of radius r centred at c, in the camera frame.
inline abcm::Garment<double> rim_garment(double r, const Eigen::Vector3d& c) {
  abcm::GarmentGeometry<double> g;
  g.category = abcm::GarmentCategory::Cap;
  g.openings.push_back({"rim", circle(32, r, c)});
  g.entry = 0;
  g.center = c + Eigen::Vector3d(0, 0, 0.1);  // the crown, behind the rim seen from the camera
  abcm::Points3<double> branch(3, 1);
  branch.col(0) = c;
  g.branches.push_back(branch);
  return abcm::Garment<double>(g);
}

}  // namespace abcm_test
