// SPDX-License-Identifier: BSD-3-Clause
/// @file cmd_demo.cpp
/// @brief `abcm demo`: the most complete scenario the library runs today.
#include <abcm/abcm.hpp>
#include <cstdio>
#include <random>

#include "command.hpp"

namespace {

int run_demo(const std::vector<std::string>& args) {
  for (std::size_t i = 0; i < args.size(); ++i) {
    if (args[i] == "--help") {
      std::printf("usage: abcm demo [--out DIR]\n");
      return 0;
    }
  }
  // A 32-point waist opening, crumpled by noise, restored by the ABCM constraints.
  const int n = 32;
  abcm::Points3<double> waist(3, n);
  for (int i = 0; i < n; ++i) {
    const double t = 2.0 * EIGEN_PI * i / n;
    waist.col(i) << 0.15 * std::cos(t), 0.08 * std::sin(t), 0.0;
  }
  abcm::ParticleStore<double> store;
  const auto bc = abcm::add_boundary_component(store, waist, Eigen::Vector3d::UnitZ().eval());
  abcm::AbcmSolver<double> solver;
  abcm::add_abcm_constraints(solver, store, bc);
  std::mt19937 rng(1);
  std::normal_distribution<double> noise(0.0, 0.01);
  for (int frame = 0; frame < 10; ++frame) {
    for (Eigen::Index k = 0; k < store.positions().size(); ++k) store.positions().data()[k] += noise(rng);
    const auto stats = solver.solve(store);
    std::printf("frame %2d  violation %.2e -> %.2e  S = %.3f  L = %.4f m\n", frame,
                stats.max_violation_before, stats.max_violation_after,
                abcm::relative_opening_size(bc.points(store)), abcm::arc_length(bc.points(store)));
  }
  return 0;
}

const abcm::cli::Registration reg("demo", "run the main demo", run_demo);

}  // namespace
