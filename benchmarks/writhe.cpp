// SPDX-License-Identifier: BSD-3-Clause
// Writhe benchmarks (issue 3): exact value, value + gradient, and the CWF route,
// on a (2,3) torus knot with N points. items_per_second counts segment pairs; and the
// continuous non-penetration step (issue 11).
#include <benchmark/benchmark.h>

#include <abcm/abcm.hpp>
#include <cmath>

namespace {

abcm::Points3<double> torus_knot(int n) {
  abcm::Points3<double> P(3, n);
  for (int k = 0; k < n; ++k) {
    const double t = 2.0 * EIGEN_PI * k / n;
    const double r = 2.0 + 0.8 * std::cos(3.0 * t);
    P.col(k) << r * std::cos(2.0 * t), r * std::sin(2.0 * t), 0.8 * std::sin(3.0 * t);
  }
  return P;
}

void set_pairs(benchmark::State& state, int n) {
  state.SetItemsProcessed(static_cast<int64_t>(state.iterations()) * n * (n - 3) / 2);
}

void BM_Writhe(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  const auto P = torus_knot(n);
  for (auto _ : state)
    benchmark::DoNotOptimize(abcm::writhe(P));
  set_pairs(state, n);
}
BENCHMARK(BM_Writhe)->RangeMultiplier(2)->Range(16, 1024);

void BM_WritheGradient(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  const auto P = torus_knot(n);
  abcm::Points3<double> G(3, n);
  for (auto _ : state) {
    benchmark::DoNotOptimize(abcm::writhe_and_gradient(P, G));
    benchmark::ClobberMemory();
  }
  set_pairs(state, n);
}
BENCHMARK(BM_WritheGradient)->RangeMultiplier(2)->Range(16, 1024);

void BM_WritheFloat(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  const abcm::Points3<float> P = torus_knot(n).cast<float>();
  for (auto _ : state)
    benchmark::DoNotOptimize(abcm::writhe(P));
  set_pairs(state, n);
}
BENCHMARK(BM_WritheFloat)->Arg(32)->Arg(256);

void BM_WritheWithStatus(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  const auto P = torus_knot(n);
  for (auto _ : state)
    benchmark::DoNotOptimize(abcm::writhe_with_status(P).value);
  set_pairs(state, n);
}
BENCHMARK(BM_WritheWithStatus)->Arg(32)->Arg(256);

void BM_WritheCwf(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  const auto P = torus_knot(n);
  for (auto _ : state)
    benchmark::DoNotOptimize(abcm::writhe_cwf(P).writhe);
  set_pairs(state, n);
}
BENCHMARK(BM_WritheCwf)->Arg(32)->Arg(256);

}  // namespace

namespace {

// Exact writhe of a moving chain with WritheTracker (O(N) per update, exact
// O(N^2) resync every 16 updates): the amortised cost per frame.
void BM_WritheTracked(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  auto P = torus_knot(n);
  abcm::WritheTracker<double> tracker(16);
  double sign = 1e-6;
  for (auto _ : state) {
    P(2, 0) += sign;  // a small motion
    sign = -sign;
    benchmark::DoNotOptimize(tracker.update(P));
  }
  set_pairs(state, n);
}
BENCHMARK(BM_WritheTracked)->RangeMultiplier(4)->Range(16, 1024);

}  // namespace

// NonPenetration::resolve() for one step of a torus knot of N points: every point moved by
// up to 2 % of the mean segment length (fixed pattern), no passage to stop; the broad phase
// and the narrow tests of the nearby pairs. items_per_second counts segments.
void BM_NonPenetrationStep(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  const auto before = torus_knot(n);
  const double step = 0.02 * abcm::arc_length(before) / n;
  abcm::Points3<double> after = before;
  for (int k = 0; k < n; ++k)
    after.col(k) += step * Eigen::Vector3d(std::sin(k), std::cos(3.0 * k), std::sin(7.0 * k));
  abcm::NonPenetration<double> guard({abcm::BoundaryComponent{0, n}});
  const abcm::VecX<double> w = abcm::VecX<double>::Ones(n);
  abcm::Points3<double> x = after;
  for (auto _ : state) {
    x = after;
    benchmark::DoNotOptimize(guard.resolve(before, x, w));
    benchmark::ClobberMemory();
  }
  state.SetItemsProcessed(static_cast<int64_t>(state.iterations()) * n);
}
BENCHMARK(BM_NonPenetrationStep)->RangeMultiplier(2)->Range(16, 1024);
