// SPDX-License-Identifier: BSD-3-Clause
/// @file core.cpp
/// @brief Micro-benchmarks of the core solver: constraint projections per second.
///
/// Every benchmark projects a closed chain of N points (a circle of radius 0.1 m,
/// perturbed by uniform noise with a fixed seed). items_per_second counts
/// constraint projections (one constraint visited by a Gauss-Seidel sweep,
/// whether or not it turns out to be violated).
///
/// - BM_ChainDistance/N: N distance constraints (C1, Eq. 2), two-colour order;
///   each benchmark iteration restores the perturbed chain and runs 10 sweeps.
/// - BM_ChainAngle/N: N smoothness constraints (C2, Eq. 5, k_s = 0.5), 10 sweeps.
/// - BM_Planarity/N: one planarity constraint (C4, Eq. 15) over N points, 10 sweeps;
///   the counter points_per_second counts points.
/// - BM_AbcmIteration/N: one sweep over the full local constraint set of one ABCM
///   built with the default parameters (planarity, N angles, N(N-3)/2 minimum
///   distances, N distances; the writhe bound C3 is benchmarked separately),
///   starting from the perturbed chain.
#include <benchmark/benchmark.h>

#include <abcm/abcm.hpp>
#include <cmath>
#include <random>

namespace {

using S = double;

abcm::Points3<S> perturbed_circle(Eigen::Index n, S noise_fraction, unsigned seed) {
  abcm::Points3<S> P(3, n);
  const S radius = S(0.1);
  const S segment = S(2) * S(EIGEN_PI) * radius / S(n);
  std::mt19937 rng(seed);
  std::uniform_real_distribution<S> u(S(-1), S(1));
  for (Eigen::Index i = 0; i < n; ++i) {
    const S t = S(2) * S(EIGEN_PI) * S(i) / S(n);
    P.col(i) << radius * std::cos(t), radius * std::sin(t), S(0);
    for (int r = 0; r < 3; ++r)
      P(r, i) += noise_fraction * segment * u(rng);
  }
  return P;
}

abcm::Points3<S> circle(Eigen::Index n) {
  return perturbed_circle(n, S(0), 1u);
}

constexpr int kSweeps = 10;

/// The local constraint set of one ABCM (Sec. IV without the writhe bound, which
/// has its own benchmarks in benchmarks/writhe.cpp).
using LocalSolver = abcm::Solver<abcm::PlanarityConstraint<S>, abcm::AngleConstraint<S>,
                                 abcm::MinDistanceConstraint<S>, abcm::DistanceConstraint<S>>;

// Restores the perturbed chain, then runs kSweeps Gauss-Seidel sweeps.
template <class SolverT>
void run_sweeps(benchmark::State& state, SolverT& solver, const abcm::Points3<S>& start,
                const abcm::VecX<S>& w) {
  abcm::Points3<S> x = start;
  for (auto _ : state) {
    x = start;
    for (int k = 0; k < kSweeps; ++k)
      benchmark::DoNotOptimize(solver.iterate(x, w));
    benchmark::ClobberMemory();
  }
  state.SetItemsProcessed(state.iterations() * kSweeps * static_cast<int64_t>(solver.size()));
}

void BM_ChainDistance(benchmark::State& state) {
  const Eigen::Index n = state.range(0);
  abcm::ParticleStore<S> store;
  const auto bc = abcm::add_boundary_component(store, circle(n));
  abcm::Solver<abcm::DistanceConstraint<S>> solver;
  auto p = abcm::AbcmParameters<S>::unconstrained();
  p.use_distance = true;
  abcm::add_abcm_constraints(solver, store, bc, p);
  run_sweeps(state, solver, perturbed_circle(n, S(0.2), 3u), store.inverse_masses());
}

void BM_ChainAngle(benchmark::State& state) {
  const Eigen::Index n = state.range(0);
  abcm::ParticleStore<S> store;
  const auto bc = abcm::add_boundary_component(store, circle(n));
  abcm::Solver<abcm::AngleConstraint<S>> solver;
  auto p = abcm::AbcmParameters<S>::unconstrained();
  p.use_angle = true;
  abcm::add_abcm_constraints(solver, store, bc, p);
  run_sweeps(state, solver, perturbed_circle(n, S(1.0), 5u), store.inverse_masses());
}

void BM_Planarity(benchmark::State& state) {
  const Eigen::Index n = state.range(0);
  abcm::ParticleStore<S> store;
  const auto bc = abcm::add_boundary_component(store, circle(n));
  abcm::Solver<abcm::PlanarityConstraint<S>> solver;
  auto p = abcm::AbcmParameters<S>::unconstrained();
  p.use_planarity = true;
  abcm::add_abcm_constraints(solver, store, bc, p);
  run_sweeps(state, solver, perturbed_circle(n, S(1.0), 9u), store.inverse_masses());
  state.counters["points_per_second"] =
      benchmark::Counter(static_cast<double>(state.iterations()) * kSweeps * static_cast<double>(n),
                         benchmark::Counter::kIsRate);
}

void BM_AbcmIteration(benchmark::State& state) {
  const Eigen::Index n = state.range(0);
  abcm::ParticleStore<S> store;
  const auto bc = abcm::add_boundary_component(store, circle(n));
  LocalSolver solver;
  abcm::add_abcm_constraints(solver, store, bc);
  const abcm::Points3<S> start = perturbed_circle(n, S(0.5), 11u);
  abcm::Points3<S> x = start;
  const abcm::VecX<S>& w = store.inverse_masses();
  for (auto _ : state) {
    x = start;
    benchmark::DoNotOptimize(solver.iterate(x, w));
    benchmark::ClobberMemory();
  }
  state.SetItemsProcessed(state.iterations() * static_cast<int64_t>(solver.size()));
  state.counters["constraints"] = static_cast<double>(solver.size());
}

}  // namespace

BENCHMARK(BM_ChainDistance)->RangeMultiplier(2)->Range(16, 1024);
BENCHMARK(BM_ChainAngle)->RangeMultiplier(2)->Range(16, 1024);
BENCHMARK(BM_Planarity)->RangeMultiplier(2)->Range(16, 1024);
BENCHMARK(BM_AbcmIteration)->RangeMultiplier(2)->Range(16, 1024);
