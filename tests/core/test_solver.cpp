// SPDX-License-Identifier: BSD-3-Clause
#include <abcm/abcm.hpp>
#include <catch2/catch.hpp>
#include <cstring>
#include <random>

namespace {

template <class S>
abcm::Points3<S> circle(int n, S radius) {
  abcm::Points3<S> P(3, n);
  for (int i = 0; i < n; ++i) {
    const S t = S(2) * S(EIGEN_PI) * S(i) / S(n);
    P.col(i) << radius * std::cos(t), radius * std::sin(t), S(0);
  }
  return P;
}

template <class S>
abcm::Points3<S> perturbed(const abcm::Points3<S>& P, S amplitude, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  abcm::Points3<S> Q = P;
  for (Eigen::Index i = 0; i < Q.size(); ++i) Q.data()[i] += amplitude * S(u(rng));
  return Q;
}

}  // namespace

TEMPLATE_TEST_CASE("solver converges on a randomly perturbed circle", "[solver]", float, double) {
  using S = TestType;
  abcm::ParticleStore<S> store;
  const auto bc = abcm::add_boundary_component(store, circle<S>(32, S(0.1)));
  abcm::AbcmSolver<S> solver;
  abcm::add_abcm_constraints(solver, store, bc);
  store.positions() = perturbed(store.positions(), S(0.02), 7u);
  abcm::SolverSettings<S> settings;
  settings.iterations = 200;
  settings.tolerance = S(1e-5);
  const auto stats = solver.solve(store, settings);
  CHECK(stats.max_violation_before > S(1e-3));
  CHECK(stats.max_violation_after < S(1e-4));
  CHECK(stats.iterations <= 200);
  CHECK(store.positions().allFinite());
}

TEST_CASE("solver is deterministic to the bit", "[solver]") {
  auto run = [] {
    abcm::ParticleStore<double> store;
    const auto bc = abcm::add_boundary_component(store, circle<double>(24, 0.1));
    abcm::AbcmSolver<double> solver;
    abcm::add_abcm_constraints(solver, store, bc);
    store.positions() = perturbed(store.positions(), 0.03, 11u);
    solver.solve(store);
    return store.positions();
  };
  const auto a = run();
  const auto b = run();
  REQUIRE(a.size() == b.size());
  CHECK(std::memcmp(a.data(), b.data(), sizeof(double) * static_cast<std::size_t>(a.size())) == 0);
}
