// SPDX-License-Identifier: BSD-3-Clause
// C5 connectedness (Eq. 21-23), C6 alignment (Eq. 24) and the skeleton-internal constraints:
// gradients against finite differences and AutoDiff, and the shared projection properties.
#include <abcm/abcm.hpp>
#include <catch2/catch.hpp>
#include <cmath>

#include "constraint_checks.hpp"

namespace {

using abcm::Index;
using abcm::Points3;
using abcm::Vec3;

constexpr Index kFirst = 1;  // the opening does not start at particle 0
constexpr Index kN = 9;      // boundary points
constexpr Index kQ1 = kFirst + kN;
constexpr Index kQ2 = kQ1 + 1;

/// Particle 0 unrelated, then a perturbed tilted opening, then q1 near its centre and q2
/// about 8 cm inside, off the normal by `tilt` (radians, about the x axis).
template <class S>
Points3<S> scene(unsigned seed, double tilt = 0.7) {
  Points3<S> x(3, kQ2 + 1);
  x.col(0) = Vec3<S>(S(0.5), S(0.5), S(0.5));
  x.middleCols(kFirst, kN) =
      abcm::test::perturbed<S>(abcm::test::circle<S>(kN, S(0.06)), 0.01, seed);
  x.col(kQ1) = Vec3<S>(S(0.004), S(-0.003), S(0.002));
  x.col(kQ2) = x.col(kQ1) + S(0.08) * Vec3<S>(S(0), S(-std::sin(tilt)), S(std::cos(tilt)));
  return x;
}

template <class S>
abcm::ConnectednessConstraint<S> connectedness(S d_c = S(0)) {
  return abcm::ConnectednessConstraint<S>{kFirst, kN, kQ1, d_c, {}};
}

template <class S>
abcm::AlignmentConstraint<S> alignment(S phi = S(0.3)) {
  return abcm::AlignmentConstraint<S>{kFirst, kN, kQ1, kQ2, phi, {}};
}

}  // namespace

TEMPLATE_TEST_CASE("C5 connectedness: value and gradient (Eq. 21-23)", "[skeleton][c5]", float,
                   double) {
  using S = TestType;
  const double h = sizeof(S) == 4 ? 1e-3 : 1e-6;
  const double rel = sizeof(S) == 4 ? 2e-2 : 1e-6;
  for (unsigned seed = 1; seed <= 5; ++seed) {
    const auto x = scene<S>(seed);
    const auto c = connectedness<S>(S(0.01));
    const Vec3<S> m = abcm::mean_point(x.middleCols(kFirst, kN));
    CHECK(double(c.value(x)) ==
          Approx(double((m - Vec3<S>(x.col(kQ1))).norm()) - 0.01).margin(1e-6));
    abcm::test::check_gradient_fd(c, x, h, rel);
    abcm::test::check_rigid_invariance(c, x, seed, sizeof(S) == 4 ? 1e-4 : 1e-10);
    // Eq. (23): every boundary point carries 1/N of the end point's gradient, opposite.
    const auto g = abcm::test::analytic_gradient(c, x);
    for (Index i = 0; i < kN; ++i)
      CHECK(double((g.col(i) * S(kN) + g.col(kN)).norm()) < 1e-5);
  }
}

TEST_CASE("C5 connectedness: AutoDiff gradient", "[skeleton][c5]") {
  for (unsigned seed = 1; seed <= 5; ++seed) {
    const auto x = scene<double>(seed);
    abcm::test::check_gradient_autodiff(connectedness<double>(0.02),
                                        connectedness<abcm::test::AutoDiff>(0.02), x, 1e-10);
  }
}

TEMPLATE_TEST_CASE("C5 connectedness: projection properties", "[skeleton][c5]", float, double) {
  using S = TestType;
  const auto x = scene<S>(3);
  const auto c = connectedness<S>();
  CHECK(c.kind() == abcm::ConstraintKind::Equality);
  abcm::test::check_projection_reduces_violation(c, x);
  abcm::test::check_pinned_never_move(c, x, kQ1);
  abcm::test::check_pinned_never_move(c, x, kFirst + 2);
  // One projection with d_c = 0 puts the end point on the centre (the constraint is linear).
  Points3<S> y = x;
  abcm::Solver<abcm::ConnectednessConstraint<S>> solver;
  solver.add(c);
  solver.iterate(y, abcm::VecX<S>::Ones(y.cols()));
  CHECK(double(c.value(y)) < (sizeof(S) == 4 ? 1e-6 : 1e-14));
  // Satisfied: the end point exactly on the centre.
  Points3<S> z = x;
  z.col(kQ1) = abcm::mean_point(z.middleCols(kFirst, kN));
  abcm::test::check_satisfied_untouched(c, z);
  // Degenerate: the whole opening collapsed onto the end point.
  Points3<S> d = x;
  for (Index i = 0; i < kN; ++i)
    d.col(kFirst + i) = d.col(kQ1);
  abcm::test::check_finite_on(c, d);
  abcm::test::check_finite_on(connectedness<S>(S(0.05)), d);
}

TEMPLATE_TEST_CASE("C6 alignment: value and gradient through the unit normal (Eq. 18-19, 24)",
                   "[skeleton][c6]", float, double) {
  using S = TestType;
  const double h = sizeof(S) == 4 ? 1e-3 : 1e-6;
  const double rel = sizeof(S) == 4 ? 3e-2 : 1e-6;
  for (unsigned seed = 1; seed <= 5; ++seed) {
    const double tilt = 0.2 + 0.5 * double(seed);  // 0.7 .. 2.7 rad, beyond pi/2 too
    const auto x = scene<S>(seed, tilt);
    const auto c = alignment<S>(S(0.3));
    const Vec3<S> n = abcm::polygon_normal(x.middleCols(kFirst, kN)).normalized();
    const Vec3<S> u = (x.col(kQ2) - x.col(kQ1)).normalized();
    CHECK(double(c.value(x)) == Approx(std::acos(double(n.dot(u))) - 0.3).margin(1e-4));
    abcm::test::check_gradient_fd(c, x, h, rel);
    abcm::test::check_rigid_invariance(c, x, seed, sizeof(S) == 4 ? 1e-3 : 1e-9);
    // The boundary points do carry gradient (through J of the unit normal).
    const auto g = abcm::test::analytic_gradient(c, x);
    CHECK(double(g.leftCols(kN).norm()) > 1e-3);
  }
}

TEST_CASE("C6 alignment: AutoDiff gradient", "[skeleton][c6]") {
  for (unsigned seed = 1; seed <= 5; ++seed) {
    const auto x = scene<double>(seed, 0.3 + 0.4 * double(seed));
    abcm::test::check_gradient_autodiff(alignment<double>(0.2),
                                        alignment<abcm::test::AutoDiff>(0.2), x, 1e-9);
  }
}

TEMPLATE_TEST_CASE("C6 alignment: projection properties and degenerate input", "[skeleton][c6]",
                   float, double) {
  using S = TestType;
  const auto x = scene<S>(4, 0.9);
  const auto c = alignment<S>(S(0.3));
  CHECK(c.kind() == abcm::ConstraintKind::LessEqual);
  abcm::test::check_projection_reduces_violation(c, x);
  abcm::test::check_pinned_never_move(c, x, kQ2);
  abcm::test::check_pinned_never_move(c, x, kFirst);
  abcm::test::check_satisfied_untouched(c, scene<S>(4, 0.1));
  // Repeated projection brings the angle to within the tolerance.
  Points3<S> y = x;
  abcm::Solver<abcm::AlignmentConstraint<S>> solver;
  solver.add(c);
  for (int i = 0; i < 50; ++i)
    solver.iterate(y, abcm::VecX<S>::Ones(y.cols()));
  CHECK(double(c.value(y)) < 1e-3);
  // Zero normal: all boundary points on a line.
  Points3<S> line = x;
  for (Index i = 0; i < kN; ++i)
    line.col(kFirst + i) = Vec3<S>(S(0.01) * S(i), S(0), S(0));
  CHECK(c.value(line) <= S(0));
  abcm::test::check_finite_on(c, line);
  // Zero-length last segment.
  Points3<S> seg = x;
  seg.col(kQ2) = seg.col(kQ1);
  CHECK(c.value(seg) <= S(0));
  abcm::test::check_finite_on(c, seg);
  // Everything coincident.
  Points3<S> all = Points3<S>::Zero(3, x.cols());
  abcm::test::check_finite_on(c, all);
  // Exactly reversed (theta = pi): the deterministic fallback turns it.
  Points3<S> rev(3, kQ2 + 1);
  rev.col(0).setZero();
  rev.middleCols(kFirst, kN) = abcm::test::circle<S>(kN, S(0.06));
  rev.col(kQ1).setZero();
  rev.col(kQ2) = Vec3<S>(S(0), S(0), S(-0.08));
  abcm::test::check_finite_on(c, rev);
  abcm::test::check_projection_reduces_violation(c, rev);
}

TEMPLATE_TEST_CASE("skeleton-internal constraints follow the documented parameters", "[skeleton]",
                   float, double) {
  using S = TestType;
  abcm::ParticleStore<S> store;
  Points3<S> branch(3, 3);
  branch << S(0.1), S(0.2), S(0.3), S(0), S(0.02), S(0.02), S(0), S(0), S(0);
  const auto sk =
      abcm::add_skeleton(store, Vec3<S>::Zero().eval(), {branch, branch.topRows(3).eval()});
  REQUIRE(sk.branch_count() == 2);
  CHECK(sk.size() == 7);
  CHECK(store.size() == 7);
  CHECK(sk.path_size(0) == 4);
  CHECK(sk.path_particle(0, 0) == sk.center);
  CHECK(sk.end_point(1) == 6);
  CHECK(sk.inner_point(1) == 5);
  abcm::SkeletonParameters<S> p;
  p.stretch_tolerance = S(0.2);
  p.bending_tolerance = S(0.1);  // the rest shape bends more at one vertex
  abcm::Solver<abcm::AngleConstraint<S>, abcm::DistanceConstraint<S>> solver;
  abcm::add_skeleton_constraints(solver, store, sk, p);
  const auto& d = solver.template constraints<abcm::DistanceConstraint<S>>();
  const auto& a = solver.template constraints<abcm::AngleConstraint<S>>();
  REQUIRE(d.size() == 6);  // 3 segments per branch
  REQUIRE(a.size() == 4);  // 2 inner vertices per branch
  CHECK(double(d[1].min_length) == Approx(0.8 * std::hypot(0.1, 0.02)).epsilon(1e-5));
  CHECK(double(d[1].max_length) == Approx(1.2 * std::hypot(0.1, 0.02)).epsilon(1e-5));
  const double rest =
      double(EIGEN_PI) - std::atan2(0.02, 0.1);  // internal angle at the first point
  CHECK(double(a[0].min_angle) == Approx(std::min(double(EIGEN_PI) - 0.1, rest)).epsilon(1e-5));
  CHECK(double(a[1].min_angle) == Approx(std::min(double(EIGEN_PI) - 0.1, rest)).epsilon(1e-5));
  CHECK(solver.max_violation(store.positions()) == S(0));
  p.bending_tolerance = S(0);
  CHECK_THROWS_AS(abcm::add_skeleton_constraints(solver, store, sk, p), std::invalid_argument);
  CHECK_THROWS_AS(abcm::add_skeleton(store, Vec3<S>::Zero().eval(), {Points3<S>(3, 0)}),
                  std::invalid_argument);
}
