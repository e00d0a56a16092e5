// SPDX-License-Identifier: BSD-3-Clause
// A Kinect-like view (640 x 480, f = 525) of an annulus (inner radius 8 cm) lying 10 cm above
// a table, as a downstream project's test would make one, and the one-opening garment of its
// rim for the adapter consumers.
#pragma once

#include <abcm/abcm.hpp>
#include <cmath>
#include <limits>

namespace consumer {

/// Calls f(u, v, x, y, z) for every pixel (NaN where nothing is seen).
template <class F>
void render_rim(const Eigen::Vector3d& c, F&& f) {
  for (int v = 0; v < 480; ++v)
    for (int u = 0; u < 640; ++u) {
      const Eigen::Vector3d d((u - 319.5) / 525.0, (v - 239.5) / 525.0, 1.0);
      const double t = c.z();
      const double r = (t * d - c).norm();
      const double z = (r >= 0.08 && r <= 0.16) ? t : 1.1;
      f(u, v, float(z * d.x()), float(z * d.y()), float(z));
    }
}

/// The rim (radius 8 cm, 32 points) around c, the crown behind it.
inline abcm::Garment<double> rim_garment(const Eigen::Vector3d& c) {
  abcm::GarmentGeometry<double> g;
  g.category = abcm::GarmentCategory::Cap;
  abcm::Points3<double> loop(3, 32);
  for (int i = 0; i < 32; ++i) {
    const double a = 2 * EIGEN_PI * i / 32;
    loop.col(i) = c + Eigen::Vector3d(0.08 * std::cos(a), 0.08 * std::sin(a), 0);
  }
  g.openings.push_back({"rim", loop});
  g.center = c + Eigen::Vector3d(0, 0, 0.1);
  g.branches.push_back(abcm::Points3<double>(c));
  return abcm::Garment<double>(g);
}

/// Mean distance of the rim's points to the true circle around c.
inline double rim_error(const abcm::Garment<double>& g, const Eigen::Vector3d& c) {
  const auto P = g.opening_points(0);
  double sum = 0;
  for (abcm::Index i = 0; i < P.cols(); ++i) {
    const Eigen::Vector3d q = P.col(i) - c;
    sum += std::hypot(std::hypot(q.x(), q.y()) - 0.08, q.z());
  }
  return sum / double(P.cols());
}

}  // namespace consumer
