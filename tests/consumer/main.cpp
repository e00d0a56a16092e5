// SPDX-License-Identifier: BSD-3-Clause
// Uses only the stable names of DESIGN.md through find_package(abcm).
#include <abcm/abcm.hpp>
#include <cmath>
#include <cstdio>

int main() {
  const int n = 32;
  Eigen::Matrix<double, 3, Eigen::Dynamic> circle(3, n);
  for (int i = 0; i < n; ++i) {
    const double t = 2.0 * EIGEN_PI * i / n;
    circle.col(i) << 0.1 * std::cos(t), 0.1 * std::sin(t), 0.0;
  }
  const double length = abcm::arc_length(circle);
  const double s = abcm::relative_opening_size(circle);
  const Eigen::Vector3d normal = abcm::polygon_normal(circle);
  std::printf("L = %.6f  S = %.6f  n_z = %.6f\n", length, s, normal.z());
  return (s > 0.99 && normal.z() > 0.0 && std::abs(length - 0.2 * EIGEN_PI) < 5e-3) ? 0 : 1;
}
