// SPDX-License-Identifier: BSD-3-Clause
/// @file garment.cpp
/// @brief Micro-benchmarks of whole-garment models (ABCMs + skeleton + attachments).
///
/// - BM_GarmentIteration/<category>: one Gauss-Seidel sweep of the garment's one solver over
///   every constraint of the default model of that category (make_garment(), 32 points per
///   opening, default parameters: per opening planarity, 32 angles, 464 minimum distances,
///   32 distances and, when AbcmSolver holds it, writhe; the skeleton's distances and
///   bending angles; C5 and C6 per opening). Each benchmark iteration restores the same
///   perturbed state (every coordinate moved by uniform noise of +-4 mm, fixed seed) and
///   runs one sweep (Solver::iterate). items_per_second counts constraints visited.
/// - BM_GarmentSolve10/pants: Garment::solve() with 10 iterations (the per-frame budget of
///   the tracker), including the skeleton prediction, from the same perturbed state.
/// - BM_GarmentSolve10Topology/<category>_{on,off}: the same for pants and the cap, side by
///   side with (on, the default) and without (off) what keeps the topology: the
///   segment-segment distances, the continuous non-penetration of the step to the perturbed
///   state and of every sweep, and the uncoiling policy.
#include <benchmark/benchmark.h>

#include <abcm/abcm.hpp>
#include <random>

namespace {

using S = double;

abcm::Points3<S> perturbed(const abcm::Points3<S>& P, S amplitude, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<S> u(-amplitude, amplitude);
  abcm::Points3<S> Q = P;
  for (Eigen::Index i = 0; i < Q.size(); ++i)
    Q.data()[i] += u(rng);
  return Q;
}

void BM_GarmentIteration(benchmark::State& state, abcm::GarmentCategory category) {
  auto garment = abcm::make_garment<S>(category);
  const abcm::Points3<S> start = perturbed(garment.store().positions(), S(0.004), 17u);
  abcm::Points3<S> x = start;
  const abcm::VecX<S>& w = garment.store().inverse_masses();
  auto& solver = garment.solver();
  for (auto _ : state) {
    x = start;
    benchmark::DoNotOptimize(solver.iterate(x, w));
    benchmark::ClobberMemory();
  }
  state.SetItemsProcessed(state.iterations() * static_cast<int64_t>(solver.size()));
  state.counters["constraints"] = static_cast<double>(solver.size());
  state.counters["points"] = static_cast<double>(garment.store().size());
}

void BM_GarmentSolve10(benchmark::State& state, abcm::GarmentCategory category) {
  auto garment = abcm::make_garment<S>(category);
  const abcm::Points3<S> start = perturbed(garment.store().positions(), S(0.004), 17u);
  abcm::SolverSettings<S> settings;
  settings.iterations = 10;
  settings.measure = false;
  for (auto _ : state) {
    garment.store().positions() = start;
    benchmark::DoNotOptimize(garment.solve(settings));
    benchmark::ClobberMemory();
  }
  state.SetItemsProcessed(state.iterations() * 10 * static_cast<int64_t>(garment.solver().size()));
  state.counters["constraints"] = static_cast<double>(garment.solver().size());
}

void BM_GarmentSolve10Topology(benchmark::State& state, abcm::GarmentCategory category,
                               bool topology) {
  abcm::GarmentParameters<S> params;
  params.abcm.use_segment_distance = params.abcm.use_non_penetration = params.abcm.use_uncoiling =
      topology;
  abcm::Garment<S> garment(abcm::default_garment_geometry<S>(category), params);
  const abcm::Points3<S> rest = garment.store().positions();
  const abcm::Points3<S> start = perturbed(rest, S(0.004), 17u);
  abcm::SolverSettings<S> settings;
  settings.iterations = 10;
  settings.measure = false;
  for (auto _ : state) {
    garment.store().positions() = rest;
    garment.reset_reference();
    garment.store().positions() = start;  // the vision step, checked by the non-penetration
    benchmark::DoNotOptimize(garment.solve(settings));
    benchmark::ClobberMemory();
  }
  state.counters["constraints"] = static_cast<double>(garment.solver().size());
}

}  // namespace

BENCHMARK_CAPTURE(BM_GarmentSolve10Topology, pants_on, abcm::GarmentCategory::Pants, true);
BENCHMARK_CAPTURE(BM_GarmentSolve10Topology, pants_off, abcm::GarmentCategory::Pants, false);
BENCHMARK_CAPTURE(BM_GarmentSolve10Topology, cap_on, abcm::GarmentCategory::Cap, true);
BENCHMARK_CAPTURE(BM_GarmentSolve10Topology, cap_off, abcm::GarmentCategory::Cap, false);
BENCHMARK_CAPTURE(BM_GarmentIteration, pants, abcm::GarmentCategory::Pants);
BENCHMARK_CAPTURE(BM_GarmentIteration, leg_warmer, abcm::GarmentCategory::LegWarmer);
BENCHMARK_CAPTURE(BM_GarmentIteration, sweater, abcm::GarmentCategory::Sweater);
BENCHMARK_CAPTURE(BM_GarmentSolve10, pants, abcm::GarmentCategory::Pants);
