// SPDX-License-Identifier: BSD-3-Clause
#include <abcm/abcm.hpp>
#include <catch2/catch.hpp>
#include <cstring>
#include <random>
#include <stdexcept>
#include <type_traits>
#include <vector>

using abcm::Index;
using abcm::Points3;
using abcm::VecX;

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
  for (Eigen::Index i = 0; i < Q.size(); ++i)
    Q.data()[i] += amplitude * S(u(rng));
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

// ---------------------------------------------------------------------------
// A user-defined constraint type, outside namespace abcm, plugs into the solver
// by meeting the requirements of constraint.hpp (no base class, no registration).
// ---------------------------------------------------------------------------
namespace user {

/// Keeps one particle at or above the plane z = height: C = z - height >= 0.
template <class Scalar_>
struct AboveFloor {
  using Scalar = Scalar_;
  static constexpr int arity = 1;
  abcm::Index index = 0;
  Scalar height = Scalar(0);
  abcm::ConstraintSettings<Scalar> settings;

  abcm::ConstraintKind kind() const { return abcm::ConstraintKind::GreaterEqual; }
  abcm::Index size() const { return 1; }
  abcm::Index particle(abcm::Index) const { return index; }
  template <class X>
  Scalar value(const X& x) const {
    return x(2, index) - height;
  }
  template <class X, class G>
  Scalar evaluate(const X& x, G& g) const {
    g.col(0) = abcm::Vec3<Scalar>::UnitZ();
    return value(x);
  }
};

/// Hides the closed-form projections of `C`: the solver then uses the generic
/// path (evaluate() and Eq. 1), the reference the fast paths must reproduce.
template <class C>
struct Generic {
  using Scalar = typename C::Scalar;
  static constexpr int arity = C::arity;
  C inner;
  abcm::ConstraintSettings<Scalar> settings = inner.settings;

  abcm::ConstraintKind kind() const { return inner.kind(); }
  abcm::Index size() const { return inner.size(); }
  abcm::Index particle(abcm::Index k) const { return inner.particle(k); }
  template <class X>
  Scalar value(const X& x) const {
    return inner.value(x);
  }
  template <class X, class G>
  Scalar evaluate(const X& x, G& g) const {
    return inner.evaluate(x, g);
  }
};

/// Keeps project() but hides project_pair(): one projection at a time.
template <class C>
struct Sequential : Generic<C> {
  template <class X, class W>
  abcm::ProjectionResult<typename C::Scalar> project(X& x, const W& w) const {
    return this->inner.project(x, w);
  }
};

}  // namespace user

static_assert(abcm::is_constraint_v<user::AboveFloor<double>>);
static_assert(abcm::is_constraint_v<abcm::PlanarityConstraint<float>>);
static_assert(!abcm::is_constraint_v<abcm::Vec3<double>>);

TEMPLATE_TEST_CASE("a user-defined constraint type plugs into the solver", "[solver]", float,
                   double) {
  using S = TestType;
  abcm::ParticleStore<S> store;
  const auto bc = abcm::add_boundary_component(store, circle<S>(12, S(0.1)));
  abcm::Solver<user::AboveFloor<S>, abcm::DistanceConstraint<S>> solver;
  abcm::add_abcm_constraints(solver, store, bc);  // adds only the kinds the solver holds
  CHECK(solver.template constraints<abcm::DistanceConstraint<S>>().size() == 12);
  for (Index i = 0; i < 12; ++i)
    solver.add(user::AboveFloor<S>{bc.particle(i), S(0), {}});
  CHECK(solver.size() == 24);
  // Push half the chain below the floor.
  for (Index i = 0; i < 6; ++i)
    store.positions()(2, i) = S(-0.05);
  abcm::SolverSettings<S> settings;
  settings.iterations = 100;
  settings.tolerance = S(1e-6);
  const auto stats = solver.solve(store, settings);
  CHECK(double(stats.max_violation_before) == Approx(0.05).epsilon(1e-3));
  CHECK(stats.max_violation_after < S(1e-5));
  CHECK(store.positions().row(2).minCoeff() > S(-1e-5));
}

TEST_CASE("fast paths reproduce the generic projection", "[solver]") {
  using S = double;
  abcm::ParticleStore<S> store;
  const auto bc = abcm::add_boundary_component(store, circle<S>(33, S(0.1)));
  using abcm::AngleConstraint;
  using abcm::DistanceConstraint;
  using abcm::MinDistanceConstraint;
  using abcm::PlanarityConstraint;
  abcm::Solver<PlanarityConstraint<S>, AngleConstraint<S>, MinDistanceConstraint<S>,
               DistanceConstraint<S>>
      fast;
  auto p = abcm::AbcmParameters<S>{};
  p.smoothness = S(0.9);  // phi > pi/2: the angle's cheap skip is off for part of the test
  abcm::add_abcm_constraints(fast, store, bc, p);
  auto q = p;
  q.smoothness = S(0.4);
  abcm::add_abcm_constraints(fast, store, bc, q);  // a second set with phi < pi/2
  abcm::Solver<user::Generic<PlanarityConstraint<S>>, user::Generic<AngleConstraint<S>>,
               user::Generic<MinDistanceConstraint<S>>, user::Generic<DistanceConstraint<S>>>
      generic;
  abcm::Solver<user::Sequential<PlanarityConstraint<S>>, user::Sequential<AngleConstraint<S>>,
               user::Sequential<MinDistanceConstraint<S>>, user::Sequential<DistanceConstraint<S>>>
      sequential;
  fast.for_each([&](const auto& c) {
    using C = std::decay_t<decltype(c)>;
    generic.add(user::Generic<C>{c});
    sequential.add(user::Sequential<C>{{c}});
  });
  REQUIRE(generic.size() == fast.size());
  const Points3<S> start = perturbed(store.positions(), S(0.03), 5u);
  VecX<S> w = VecX<S>::Ones(start.cols());
  w[4] = S(0);  // a pinned point
  w[9] = S(3);
  Points3<S> xf = start, xs = start, xg = start;
  for (int it = 0; it < 20; ++it) {
    const S mf = fast.iterate(xf, w);
    const S ms = sequential.iterate(xs, w);
    generic.iterate(xg, w);
    CHECK(mf == ms);
  }
  // The SSE2 pair path is bit-identical to one projection at a time ...
  CHECK(std::memcmp(xf.data(), xs.data(), sizeof(S) * std::size_t(xf.size())) == 0);
  // ... and the closed forms equal Eq. (1) with evaluate() up to rounding.
  CHECK((xf - xg).cwiseAbs().maxCoeff() < 1e-12);
  CHECK(xf.col(4) == start.col(4));
}

TEST_CASE("XPBD compliance: residual alpha~/(1 + alpha~) of the violation, any iteration count",
          "[solver]") {
  using S = double;
  Points3<S> x0(3, 2);
  x0 << 0, 0.15, 0, 0, 0, 0;
  VecX<S> w(2);
  w << 0, 1;  // point 0 pinned: denominator 1
  for (double alpha_tilde : {0.0, 0.5, 1.0, 4.0}) {
    for (int iterations : {1, 10, 100}) {
      abcm::Solver<abcm::DistanceConstraint<S>> solver;
      abcm::SolverSettings<S> settings;
      settings.iterations = iterations;
      settings.time_step = S(0.1);
      auto c = abcm::DistanceConstraint<S>::equality(0, 1, S(0.1));
      c.settings.compliance = alpha_tilde * settings.time_step * settings.time_step;
      solver.add(c);
      Points3<S> x = x0;
      const auto stats = solver.solve(x, w, settings);
      const double residual = (x.col(1) - x.col(0)).norm() - 0.1;
      CHECK(residual == Approx(0.05 * alpha_tilde / (1 + alpha_tilde)).margin(1e-12));
      CHECK(x.col(0) == x0.col(0));
      CHECK(stats.max_violation_before == Approx(0.05));
    }
  }
  // Compliance makes an inequality soft too, but never pulls when satisfied.
  abcm::Solver<abcm::MinDistanceConstraint<S>> solver;
  abcm::MinDistanceConstraint<S> md{{0, 1}, S(0.1), {}};
  md.settings.compliance = S(1e-3);
  solver.add(md);
  Points3<S> x = x0;
  solver.solve(x, w);
  CHECK(x == x0);
  x.col(1) << 0.05, 0, 0;
  solver.solve(x, w);
  CHECK(x(0, 1) > 0.05);
  CHECK(x(0, 1) < 0.1);
}

TEST_CASE("solver statistics, iterations and tolerance", "[solver]") {
  using S = double;
  abcm::ParticleStore<S> store;
  const auto bc = abcm::add_boundary_component(store, circle<S>(24, S(0.1)));
  abcm::AbcmSolver<S> solver;
  abcm::add_abcm_constraints(solver, store, bc);
  SECTION("a model at rest needs nothing") {
    const Points3<S> rest = store.positions();
    const auto stats = solver.solve(store);
    CHECK(stats.iterations == 1);
    CHECK(stats.projections == 0);
    CHECK(stats.max_violation_before == 0);
    CHECK(stats.max_violation_after == 0);
    CHECK(store.positions() == rest);
  }
  store.positions() = perturbed(store.positions(), S(0.02), 3u);
  SECTION("a fixed number of sweeps without tolerance") {
    abcm::SolverSettings<S> settings;
    settings.iterations = 7;
    const auto stats = solver.solve(store, settings);
    CHECK(stats.iterations == 7);
    CHECK(stats.projections >= 7 * 24);  // every distance equality moves points every sweep
    CHECK(stats.max_violation_after < stats.max_violation_before);
    CHECK(stats.max_violation_after == solver.max_violation(store.positions()));
  }
  SECTION("the tolerance stops early") {
    abcm::SolverSettings<S> settings;
    settings.iterations = 1000;
    settings.tolerance = S(1e-4);
    const auto stats = solver.solve(store, settings);
    CHECK(stats.iterations < 1000);
    CHECK(stats.iterations > 1);
    CHECK(stats.max_violation_after <= S(1e-4));
    abcm::SolverSettings<S> tighter = settings;
    tighter.tolerance = S(1e-8);
    store.positions() = perturbed(store.positions(), S(0.02), 4u);
    const auto stats2 = solver.solve(store, tighter);
    CHECK(stats2.max_violation_after <= S(1e-7));
  }
  SECTION("measure = false reports the sweeps' own maxima") {
    abcm::SolverSettings<S> settings;
    settings.measure = false;
    settings.iterations = 3;
    const S exact_before = solver.max_violation(store.positions());
    const auto stats = solver.solve(store, settings);
    // Met while sweeping, after earlier projections moved points: close, not exact.
    CHECK(stats.max_violation_before > S(0.5) * exact_before);
    CHECK(stats.max_violation_before < S(2) * exact_before);
    CHECK(stats.iterations == 3);
    CHECK(stats.max_violation_after > S(0));
  }
  SECTION("mutable access, for_each order, clear") {
    for (auto& c : solver.constraints<abcm::DistanceConstraint<S>>())
      c.settings.strength = S(0);
    std::size_t counted = 0;
    std::size_t first_distance = 0;
    solver.for_each([&](const auto& c) {
      using C = std::decay_t<decltype(c)>;
      if (std::is_same_v<C, abcm::DistanceConstraint<S>> && first_distance == 0)
        first_distance = counted;
      ++counted;
    });
    CHECK(counted == solver.size());
    CHECK(first_distance == solver.size() - 24);  // types in template order, distances last
    CHECK(solver.particles_needed() == 24);
    solver.clear();
    CHECK(solver.size() == 0);
    CHECK(solver.particles_needed() == 0);
  }
}

TEMPLATE_TEST_CASE("ABCM builder: the paper's constraint set and its parameters", "[builder]",
                   float, double) {
  using S = TestType;
  const abcm::AbcmParameters<S> defaults;
  CHECK(defaults.smoothness == S(0.5));       // k_s, Sec. VIII-B
  CHECK(defaults.planarity == S(0.85));       // k_Pl
  CHECK(defaults.stretch_tolerance == S(0));  // no stretching
  CHECK(defaults.max_writhe == S(0.25));      // d_Wr

  const Index n = 32;
  abcm::ParticleStore<S> store;
  const auto bc =
      abcm::add_boundary_component(store, perturbed(circle<S>(n, S(0.1)), S(0.002), 1u));
  const S length = abcm::arc_length(bc.points(store));
  abcm::AbcmSolver<S> solver;
  abcm::add_abcm_constraints(solver, store, bc);

  SECTION("constraint counts and parameters (Eq. 2, 10, 20)") {
    const auto& pl = solver.template constraints<abcm::PlanarityConstraint<S>>();
    const auto& an = solver.template constraints<abcm::AngleConstraint<S>>();
    const auto& md = solver.template constraints<abcm::MinDistanceConstraint<S>>();
    const auto& di = solver.template constraints<abcm::DistanceConstraint<S>>();
    REQUIRE(pl.size() == 1);
    CHECK(an.size() == std::size_t(n));
    CHECK(md.size() == std::size_t(n * (n - 3) / 2));
    CHECK(di.size() == std::size_t(n));
    CHECK(pl[0].max_mean_squared_distance == abcm::planarity_bound(length, S(0.85)));
    CHECK(an[0].min_angle == abcm::smoothness_angle(n, S(0.5)));
    for (const auto& c : di) {
      CHECK(c.min_length == c.max_length);  // equality at the initial length
      CHECK(c.value(store.positions()) == S(0));
    }
    for (const auto& c : md) {
      const Index gap = std::abs(c.particles[0] - c.particles[1]);
      CHECK(gap >= 2);
      CHECK(gap <= n - 2);
      CHECK(double(c.min_distance) == Approx(0.5 * double(length) / double(n)));
    }
    // Two-colour order: consecutive distances share no particle (what the pair path needs).
    for (std::size_t k = 0; k + 1 < di.size(); ++k) {
      for (Index a : di[k].particles)
        for (Index b : di[k + 1].particles)
          CHECK(a != b);
    }
    // Every segment (i, i + 1 mod N) exactly once.
    std::vector<int> seen(std::size_t(n), 0);
    for (const auto& c : di) {
      const Index lo = std::min(c.particles[0], c.particles[1]);
      const Index hi = std::max(c.particles[0], c.particles[1]);
      ++seen[std::size_t(lo == 0 && hi == n - 1 ? n - 1 : lo)];
    }
    for (int s : seen)
      CHECK(s == 1);
  }
  SECTION("a flattened opening: the guard never exceeds the initial distances") {
    // A 20 cm x 4 mm ellipse: front and back rims 4 mm apart, far less than half a segment
    // (~1.3 cm). The guard must not push the layers apart (S stays put under solve()).
    abcm::ParticleStore<S> flat_store;
    Points3<S> flat(3, n);
    for (Index i = 0; i < n; ++i) {
      const double a = 2 * EIGEN_PI * double(i) / double(n);
      flat.col(i) = abcm::Vec3<S>(S(0.1 * std::cos(a)), S(0), S(0.002 * std::sin(a)));
    }
    const auto fb = abcm::add_boundary_component(flat_store, flat);
    abcm::AbcmSolver<S> fs;
    abcm::AbcmParameters<S> p;
    p.smoothness = S(0);  // the ends of a flat ellipse are sharper than k_s = 0.5 allows
    abcm::add_abcm_constraints(fs, flat_store, fb, p);
    for (const auto& c : fs.template constraints<abcm::MinDistanceConstraint<S>>()) {
      const S d = (flat.col(c.particles[0]) - flat.col(c.particles[1])).norm();
      CHECK(double(c.min_distance) <= double(d) + 1e-6);
      CHECK(double(c.min_distance) <= 0.5 * double(abcm::arc_length(flat)) / double(n) + 1e-6);
    }
    const double s0 = double(abcm::relative_opening_size(fb.points(flat_store)));
    fs.solve(flat_store);
    CHECK(double(abcm::relative_opening_size(fb.points(flat_store))) == Approx(s0).margin(2e-3));
  }
  SECTION("stretch tolerance band") {
    abcm::AbcmSolver<S> loose;
    abcm::AbcmParameters<S> p;
    p.stretch_tolerance = S(0.5);
    abcm::add_abcm_constraints(loose, store, bc, p);
    for (const auto& c : loose.template constraints<abcm::DistanceConstraint<S>>()) {
      const S d = c.value(store.positions()) + (c.min_length + c.max_length) / S(2);
      CHECK(double(c.min_length) == Approx(0.5 * double(d)).epsilon(1e-5));
      CHECK(double(c.max_length) == Approx(1.5 * double(d)).epsilon(1e-5));
    }
    // A chain stretched by 30 % is left alone with 50 % tolerance, restored without.
    abcm::ParticleStore<S> stretched = store;
    stretched.positions() *= S(1.3);
    abcm::Solver<abcm::DistanceConstraint<S>> dl, dt;
    abcm::add_abcm_constraints(dl, store, bc, p);
    abcm::add_abcm_constraints(dt, store, bc);
    abcm::ParticleStore<S> a = stretched, b = stretched;
    abcm::SolverSettings<S> settings;
    settings.iterations = 200;
    dl.solve(a, settings);
    dt.solve(b, settings);
    CHECK(a.positions() == stretched.positions());
    CHECK(double(abcm::arc_length(bc.points(b))) == Approx(double(length)).epsilon(1e-3));
    // Tolerance >= 1 means no lower bound.
    p.stretch_tolerance = S(2);
    abcm::Solver<abcm::DistanceConstraint<S>> d2;
    abcm::add_abcm_constraints(d2, store, bc, p);
    CHECK(d2.template constraints<abcm::DistanceConstraint<S>>()[0].min_length == S(0));
  }
  SECTION("k_s and k_Pl change the restored shape") {
    const Points3<S> crumpled = perturbed(store.positions(), S(0.03), 9u);
    auto min_angle_after = [&](S k_s) {
      abcm::AbcmSolver<S> s;
      abcm::AbcmParameters<S> p;
      p.smoothness = k_s;
      abcm::add_abcm_constraints(s, store, bc, p);
      Points3<S> x = crumpled;
      abcm::SolverSettings<S> settings;
      settings.iterations = 100;
      s.solve(x, store.inverse_masses(), settings);
      return abcm::internal_angles(x).minCoeff();
    };
    const S low = min_angle_after(S(0.2));
    const S high = min_angle_after(S(0.8));
    CHECK(high > low);
    CHECK(double(high) > 0.8 * double(abcm::smoothness_angle(n, S(0.8))) - 0.05);
    auto rms_after = [&](S k_pl) {
      abcm::Solver<abcm::PlanarityConstraint<S>, abcm::DistanceConstraint<S>> s;
      abcm::AbcmParameters<S> p;
      p.planarity = k_pl;
      abcm::add_abcm_constraints(s, store, bc, p);
      Points3<S> x = crumpled;
      abcm::SolverSettings<S> settings;
      settings.iterations = 100;
      s.solve(x, store.inverse_masses(), settings);
      return abcm::best_fit_plane(x).rms_distance;
    };
    const S rms_loose = rms_after(S(0.0));
    const S rms_flat = rms_after(S(0.95));
    CHECK(rms_flat < rms_loose);
    CHECK(double(rms_flat) < 1.2 * double(length) / 16 * 0.05);
  }
  SECTION("strengths, switches, presets and errors") {
    abcm::AbcmParameters<S> p;
    p.distance_settings.strength = S(0.3);
    p.use_min_distance = false;
    abcm::AbcmSolver<S> s;
    abcm::add_abcm_constraints(s, store, bc, p);
    CHECK(s.template constraints<abcm::MinDistanceConstraint<S>>().empty());
    for (const auto& c : s.template constraints<abcm::DistanceConstraint<S>>())
      CHECK(c.settings.strength == S(0.3));
    abcm::AbcmSolver<S> none;
    abcm::add_abcm_constraints(none, store, bc, abcm::AbcmParameters<S>::unconstrained());
    CHECK(none.size() == 0);
    abcm::AbcmSolver<S> no_ent;
    abcm::add_abcm_constraints(no_ent, store, bc,
                               abcm::AbcmParameters<S>::without_entanglement_constraints());
    CHECK(no_ent.template constraints<abcm::PlanarityConstraint<S>>().empty());
    CHECK(no_ent.template constraints<abcm::AngleConstraint<S>>().size() == std::size_t(n));
    abcm::AbcmParameters<S> bad;
    bad.smoothness = S(1.5);
    CHECK_THROWS_AS(abcm::add_abcm_constraints(s, store, bc, bad), std::invalid_argument);
    bad = {};
    bad.stretch_tolerance = S(-0.1);
    CHECK_THROWS_AS(abcm::add_abcm_constraints(s, store, bc, bad), std::invalid_argument);
    abcm::BoundaryComponent outside{store.size() - 2, 8};
    CHECK_THROWS_AS(abcm::add_abcm_constraints(s, store, outside), std::invalid_argument);
  }
  SECTION("N = 3 works") {
    abcm::ParticleStore<S> tri;
    const auto t3 = abcm::add_boundary_component(tri, circle<S>(3, S(0.1)));
    abcm::AbcmSolver<S> s;
    abcm::add_abcm_constraints(s, tri, t3);
    CHECK(s.template constraints<abcm::MinDistanceConstraint<S>>().empty());
    tri.positions() = perturbed(tri.positions(), S(0.03), 2u);
    s.solve(tri);
    CHECK(tri.positions().allFinite());
  }
}
