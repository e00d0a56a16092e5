// SPDX-License-Identifier: BSD-3-Clause
// The Eigen-only core through find_package(abcm) without components.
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
  abcm::ParticleStore<double> store;
  const auto opening = abcm::add_boundary_component(store, circle, Eigen::Vector3d::UnitZ());
  abcm::AbcmSolver<double> solver;
  abcm::add_abcm_constraints(solver, store, opening);
  solver.solve(store);
  const double s = abcm::relative_opening_size(opening.points(store));
  const double wr = abcm::writhe(circle);
  std::printf("core: S = %.6f  Wr = %.2e\n", s, wr);
  return s > 0.99 && std::abs(wr) < 1e-9 ? 0 : 1;
}
