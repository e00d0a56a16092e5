// SPDX-License-Identifier: BSD-3-Clause
// C3 writhe constraint (Eq. 13) with the shared constraint checks, the ABCM
// builder, and the uncoiling policy of Sec. IV.
#include <abcm/abcm.hpp>
#include <catch2/catch.hpp>
#include <cmath>
#include <constraint_checks.hpp>

#include "math_constants.hpp"

namespace {

namespace t = abcm::test;
using abcm::Index;
using abcm::Points3;
using abcm::test::kPi;

// A coil: a closed chain going twice around, radius 1 +- a, height +- b (|Wr| ~ 1).
template <class S>
Points3<S> coil(int n, double a, double b) {
  Points3<S> P(3, n);
  for (int k = 0; k < n; ++k) {
    const double t = 2 * kPi * k / n, r = 1 + a * std::cos(t);
    P.col(k) << S(r * std::cos(2 * t)), S(r * std::sin(2 * t)), S(b * std::sin(t));
  }
  return P;
}

// Positions with the chain at particles 2 .. 2 + n - 1 (other particles around it).
template <class S>
Points3<S> embedded(const Points3<S>& chain) {
  Points3<S> x(3, chain.cols() + 4);
  x.setRandom();
  x.middleCols(2, chain.cols()) = chain;
  return x;
}

template <class S>
struct Tol;
template <>
struct Tol<float> {
  static constexpr double h = 1e-3, fd = 2e-2, rigid = 1e-4;
};
template <>
struct Tol<double> {
  static constexpr double h = 1e-6, fd = 1e-7, rigid = 1e-9;
};

}  // namespace

TEMPLATE_TEST_CASE("writhe constraint C3 (Eq. 13)", "[writhe][constraint]", float, double) {
  using S = TestType;
  using C = abcm::WritheConstraint<S>;
  const Points3<S> chain = t::perturbed<S>(coil<S>(24, 0.4, 0.3), 0.05, 3u);
  const Points3<S> x = embedded(chain);
  const double wr = double(abcm::writhe(chain));
  REQUIRE(std::abs(wr) > 0.5);
  C c;
  c.first = 2;
  c.count = 24;
  c.max_writhe = S(0.25);
  CHECK(c.kind() == abcm::ConstraintKind::LessEqual);
  CHECK(c.size() == 24);
  CHECK(c.particle(5) == 7);
  CHECK(std::abs(double(c.value(x)) - (std::abs(wr) - 0.25)) < 1e-5);
  t::check_gradient_fd(c, x, Tol<S>::h, Tol<S>::fd);
  t::check_rigid_invariance(c, x, 4u, Tol<S>::rigid);
  t::check_projection_reduces_violation(c, x);
  t::check_pinned_never_move(c, x, 9);
  C loose = c;
  loose.max_writhe = S(5);
  t::check_satisfied_untouched(loose, x);
  // Mirror image: same value, mirrored gradient (C3 uses |Wr|).
  Points3<S> mirrored = x;
  mirrored.row(2) *= S(-1);
  CHECK(std::abs(double(c.value(mirrored) - c.value(x))) < 1e-5);
  // Degenerate chains: finite, and the solver keeps them finite.
  Points3<S> collapsed = x;
  collapsed.middleCols(2, 24).setConstant(S(0.5));
  t::check_finite_on(c, collapsed);
  Points3<S> flat = x;
  flat.middleCols(2, 24) = t::circle<S>(24, S(1));
  S v;
  const auto g = t::analytic_gradient(c, flat, &v);
  CHECK(double(v) == Approx(-0.25));
  CHECK(g.isZero());  // Wr = 0: C3 < 0 and no direction
}

TEST_CASE("writhe constraint gradient matches AutoDiff", "[writhe][constraint]") {
  const Points3<double> x = embedded(t::perturbed<double>(coil<double>(20, 0.4, 0.3), 0.05, 5u));
  abcm::WritheConstraint<double> c{2, 20, 0.25, {}};
  abcm::WritheConstraint<t::AutoDiff> c_ad{2, 20, t::AutoDiff(0.25), {}};
  t::check_gradient_autodiff(c, c_ad, x, 1e-9);
}

TEST_CASE("rigid projection of C3 limits the step and never passes strands",
          "[writhe][constraint]") {
  Points3<double> x = coil<double>(32, 0.4, 0.12);
  abcm::WritheConstraint<double> c{0, 32, 0.25, {}};
  const double k0 = (abcm::writhe(x) - abcm::writhe_mod2(x)) / 2;
  const abcm::VecX<double> w = abcm::VecX<double>::Ones(32);
  for (int it = 0; it < 200; ++it) {
    const Points3<double> before = x;
    const double mean = abcm::arc_length(before) / 32;
    c.project(x, w);
    CHECK((x - before).colwise().norm().maxCoeff() <= 0.1 * mean * (1 + 1e-9) + 1e-12);
    // No strand passage: writhe minus Fuller's local part stays the same even integer.
    CHECK(std::abs((abcm::writhe(x) - abcm::writhe_mod2(x)) / 2 - k0) < 1e-6);
  }
  CHECK(std::abs(abcm::writhe(x)) <= 0.25 + 1e-6);
}

TEST_CASE("the ABCM builder adds C3 with d_Wr = 0.25", "[writhe][builder]") {
  abcm::ParticleStore<double> store;
  const auto bc = abcm::add_boundary_component(store, coil<double>(32, 0.4, 0.3));
  abcm::AbcmSolver<double> solver;
  abcm::add_abcm_constraints(solver, store, bc);
  const auto& writhes = solver.constraints<abcm::WritheConstraint<double>>();
  REQUIRE(writhes.size() == 1);
  CHECK(writhes[0].first == bc.first);
  CHECK(writhes[0].count == bc.count);
  CHECK(writhes[0].max_writhe == 0.25);
  abcm::AbcmSolver<double> without;
  abcm::add_abcm_constraints(without, store, bc,
                             abcm::AbcmParameters<double>::without_entanglement_constraints());
  CHECK(without.constraints<abcm::WritheConstraint<double>>().empty());
  abcm::AbcmParameters<double> bad;
  bad.max_writhe = -1;
  CHECK_THROWS_AS(abcm::add_abcm_constraints(without, store, bc, bad), std::invalid_argument);
}

namespace {

struct UncoilRun {
  double final_writhe = 0;
  double min_clearance = 1e9;
  bool strand_passage = false;    // writhe jumped by 2 (Fuller's integer changed)
  bool planarity_nominal = true;  // planarity strength back to nominal at the end
  double max_violation = 0;
};

// A coiled chain (|Wr| ~ 0.98, nearly flat, planarity satisfied) in an ABCM with
// k_Pl = 0.95, solved for `frames` frames of 10 iterations, with or without the
// uncoiling policy.
UncoilRun run_uncoiling(bool with_policy, int frames) {
  abcm::ParticleStore<double> store;
  const auto bc = abcm::add_boundary_component(store, coil<double>(32, 0.4, 0.12));
  abcm::AbcmSolver<double> solver;
  abcm::AbcmParameters<double> params;
  params.planarity = 0.95;
  // without the segment guard, which keeps the squeezed strands apart by itself
  params.use_segment_distance = false;
  abcm::add_abcm_constraints(solver, store, bc, params);
  abcm::UncoilingPolicy<double> policy(bc);
  abcm::SolverSettings<double> settings;
  settings.iterations = 10;
  UncoilRun run;
  auto integer = [&] {
    const auto P = bc.points(store);
    return std::round((abcm::writhe(P) - abcm::writhe_mod2(P)) / 2);
  };
  const double k0 = integer();
  for (int f = 0; f < frames; ++f) {
    if (with_policy)
      policy.solve(solver, store, settings);
    else
      solver.solve(store, settings);
    const auto r = abcm::writhe_with_status(bc.points(store));
    run.min_clearance = std::min(run.min_clearance, double(r.clearance));
    if (integer() != k0) run.strand_passage = true;
  }
  run.final_writhe = abcm::writhe(bc.points(store));
  run.planarity_nominal =
      solver.constraints<abcm::PlanarityConstraint<double>>()[0].settings.strength == 1.0;
  run.max_violation = solver.max_violation(store.positions());
  return run;
}

}  // namespace

TEST_CASE("uncoiling policy: a coiled chain is brought under d_Wr", "[writhe][uncoiling]") {
  {
    abcm::ParticleStore<double> store;
    const auto bc = abcm::add_boundary_component(store, coil<double>(32, 0.4, 0.12));
    const double wr0 = abcm::writhe(bc.points(store));
    REQUIRE(std::abs(wr0) > 0.95);
    abcm::AbcmSolver<double> solver;
    abcm::AbcmParameters<double> params;
    params.planarity = 0.95;
    abcm::add_abcm_constraints(solver, store, bc, params);
    auto& planarity = solver.constraints<abcm::PlanarityConstraint<double>>()[0];
    REQUIRE(planarity.value(store.positions()) < 0.01);  // nearly flat
    abcm::UncoilingPolicy<double> policy(bc);
    CHECK(policy.update(solver, store.positions()));  // entangled: planarity lowered
    CHECK(planarity.settings.strength == 0.0);
  }
  const UncoilRun with = run_uncoiling(true, 60);
  const UncoilRun without = run_uncoiling(false, 60);
  INFO("with policy: Wr " << with.final_writhe << ", clearance " << with.min_clearance
                          << "; without: Wr " << without.final_writhe << ", clearance "
                          << without.min_clearance);
  // With the policy: uncoiled without any strand passage, planarity restored, all
  // constraints met.
  CHECK(std::abs(with.final_writhe) <= 0.25 + 1e-3);
  CHECK_FALSE(with.strand_passage);
  CHECK(with.min_clearance > 0.1);
  CHECK(with.planarity_nominal);
  CHECK(with.max_violation < 1e-2);
  // Without it the full-strength planarity constraint squeezes the coil flat
  // instead: the strands are pressed together until one passes through the
  // other (the writhe jumps by 2) and the chain is still entangled.
  CHECK(without.strand_passage);
  CHECK(without.min_clearance < 0.05);
  CHECK(std::abs(without.final_writhe) > 0.25);
}
