// SPDX-License-Identifier: BSD-3-Clause
// Uses the stable names (docs/integration.md) through find_package(abcm):
// every umbrella header and the documented free functions.
#include <abcm/abcm.hpp>
#include <abcm/init.hpp>
#include <abcm/io.hpp>
#include <abcm/perception.hpp>
#include <abcm/robot.hpp>
#include <abcm/sim.hpp>
#include <cmath>
#include <cstdio>

int main() {
  const int n = 32;
  Eigen::Matrix<double, 3, Eigen::Dynamic> circle(3, n);
  Eigen::Matrix<double, 2, Eigen::Dynamic> square(2, 4), rotated(2, 4);
  for (int i = 0; i < n; ++i) {
    const double t = 2.0 * EIGEN_PI * i / n;
    circle.col(i) << 0.1 * std::cos(t), 0.1 * std::sin(t), 0.0;
  }
  square << 0, 1, 1, 0, 0, 0, 1, 1;
  rotated << 0, 0, -1, -1, 0, 1, 1, 0;
  const double length = abcm::arc_length(circle);
  const double s = abcm::relative_opening_size(circle);
  const Eigen::Vector3d normal = abcm::polygon_normal(circle);
  const double wr = abcm::writhe(circle);
  Eigen::Matrix<double, 3, Eigen::Dynamic> grad(3, n);
  abcm::writhe_gradient(circle, grad);
  const auto match = abcm::turning_function_distance(square, rotated);
  std::printf("L = %.6f  S = %.6f  n_z = %.6f  Wr = %.2e  |dWr| = %.2e  turning = %.2e\n", length,
              s, normal.z(), wr, grad.norm(), match.distance);
  // The shipped templates are found where this copy of abcm was installed (no macro needed).
  const auto pants = abcm::sim::load_shipped_template<double>("pants", "adult");
  std::printf("templates: %s (pants outline: %d vertices)\n",
              abcm::sim::template_directory().c_str(), static_cast<int>(pants.outline.cols()));
  const bool ok = pants.outline.cols() > 3 && abcm::sim::template_problem(pants).empty() &&
                  s > 0.99 && normal.z() > 0.0 && std::abs(length - 0.2 * EIGEN_PI) < 5e-3 &&
                  std::abs(wr) < 1e-9 && grad.allFinite() && match.distance < 1e-6;
  return ok ? 0 : 1;
}
