// SPDX-License-Identifier: BSD-3-Clause
// Every local constraint kind of the core (C1 distance, equality and band; C2
// angle; minimum distance; C4 planarity), in float and double: value against
// a direct formula, gradient against central differences and
// Eigen::AutoDiffScalar, and the projection properties of constraint_checks.hpp.
#include <catch2/catch.hpp>
#include <cmath>
#include <constraint_checks.hpp>

namespace t = abcm::test;
using abcm::Index;
using abcm::Points3;
using abcm::VecX;

namespace {

/// The same constraint with AutoDiff scalars (parameters converted).
template <template <class> class K, class S>
K<t::AutoDiff> to_autodiff(const K<S>& c);

template <>
abcm::DistanceConstraint<t::AutoDiff> to_autodiff(const abcm::DistanceConstraint<float>& c) {
  return abcm::DistanceConstraint<t::AutoDiff>::band(c.particles[0], c.particles[1],
                                                     double(c.min_length), double(c.max_length));
}
template <>
abcm::DistanceConstraint<t::AutoDiff> to_autodiff(const abcm::DistanceConstraint<double>& c) {
  return abcm::DistanceConstraint<t::AutoDiff>::band(c.particles[0], c.particles[1], c.min_length,
                                                     c.max_length);
}
template <class S>
abcm::AngleConstraint<t::AutoDiff> angle_ad(const abcm::AngleConstraint<S>& c) {
  return {c.particles, double(c.min_angle), {}};
}
template <class S>
abcm::MinDistanceConstraint<t::AutoDiff> min_distance_ad(const abcm::MinDistanceConstraint<S>& c) {
  return {c.particles, double(c.min_distance), {}};
}
template <class S>
abcm::PlanarityConstraint<t::AutoDiff> planarity_ad(const abcm::PlanarityConstraint<S>& c) {
  return {c.first, c.count, double(c.max_mean_squared_distance), {}};
}

/// Analytic gradient of `c` (float or double) against the AutoDiff gradient of `c_ad`
/// at the same positions (converted to double).
template <class C, class Cad>
void check_autodiff(const C& c, const Cad& c_ad, const Points3<typename C::Scalar>& x, double rel) {
  const Points3<double> g = t::analytic_gradient(c, x).template cast<double>();
  const Points3<double> gd = t::autodiff_gradient(c_ad, x.template cast<double>());
  const double scale = std::max(1.0, g.cwiseAbs().maxCoeff());
  INFO("analytic:\n" << g << "\nautodiff:\n" << gd);
  CHECK((g - gd).cwiseAbs().maxCoeff() <= rel * scale);
}

/// Tolerances per scalar type: finite-difference step and relative gradient error.
template <class S>
struct Tol;
template <>
struct Tol<float> {
  static constexpr double h = 2e-3, fd = 3e-2, ad = 2e-3, rigid = 2e-3;
};
template <>
struct Tol<double> {
  static constexpr double h = 1e-6, fd = 1e-6, ad = 1e-9, rigid = 1e-9;
};

/// Three points with the internal angle `deg` (degrees) at point 1, arms of
/// length 0.05 and 0.07, in a tilted plane away from the origin.
template <class S>
Points3<S> vertex(double deg) {
  const double a = deg * EIGEN_PI / 180.0;
  Points3<double> P(3, 3);
  P.col(0) << 0.05, 0.0, 0.0;
  P.col(1) << 0.0, 0.0, 0.0;
  P.col(2) << 0.07 * std::cos(a), 0.07 * std::sin(a), 0.0;
  const Eigen::Matrix3d R = t::random_rotation<double>(3u);
  const Points3<double> Q = (R * P).colwise() + Eigen::Vector3d(0.2, -0.1, 0.6);
  return Q.cast<S>();
}

/// A closed chain of n points on a circle of radius 0.1 with out-of-plane waves.
template <class S>
Points3<S> wavy_circle(Index n, double amplitude) {
  Points3<S> P = t::circle<S>(n);
  for (Index i = 0; i < n; ++i)
    P(2, i) = S(amplitude * std::sin(3.0 * 2.0 * EIGEN_PI * double(i) / double(n)));
  return P;
}

}  // namespace

TEMPLATE_TEST_CASE("distance constraint C1 (Eq. 2-4)", "[constraints][distance]", float, double) {
  using S = TestType;
  using C = abcm::DistanceConstraint<S>;
  const Points3<S> x = t::perturbed(t::circle<S>(8), 0.01, 1u);
  const S len = (x.col(1) - x.col(2)).norm();

  SECTION("value and gradient of the equality") {
    const C c = C::equality(1, 2, S(0.05));
    CHECK(c.kind() == abcm::ConstraintKind::Equality);
    CHECK(double(c.value(x)) == Approx(double(len) - 0.05).margin(1e-6));
    S v;
    const auto g = t::analytic_gradient(c, x, &v);
    CHECK(v == c.value(x));
    const Eigen::Matrix<S, 3, 1> n = (x.col(1) - x.col(2)) / len;
    CHECK((g.col(0) - n).norm() < S(1e-6));
    CHECK((g.col(1) + n).norm() < S(1e-6));
    t::check_gradient_fd(c, x, Tol<S>::h, Tol<S>::fd);
    check_autodiff(c, to_autodiff<abcm::DistanceConstraint>(c), x, Tol<S>::ad);
  }
  SECTION("band: zero inside, distance to the nearer bound outside") {
    const C inside = C::band(1, 2, len * S(0.8), len * S(1.2));
    CHECK(inside.value(x) == S(0));
    const auto g = t::analytic_gradient(inside, x);
    CHECK(g.isZero());
    const C below = C::band(1, 2, len * S(1.5), len * S(2));
    CHECK(double(below.value(x)) == Approx(-0.5 * double(len)).epsilon(1e-4));
    const C above = C::band(1, 2, len * S(0.25), len * S(0.5));
    CHECK(double(above.value(x)) == Approx(0.5 * double(len)).epsilon(1e-4));
    t::check_gradient_fd(below, x, Tol<S>::h, Tol<S>::fd);
    t::check_gradient_fd(above, x, Tol<S>::h, Tol<S>::fd);
    check_autodiff(above, to_autodiff<abcm::DistanceConstraint>(above), x, Tol<S>::ad);
    t::check_satisfied_untouched(inside, x);
    t::check_projection_reduces_violation(below, x);
    t::check_projection_reduces_violation(above, x);
  }
  SECTION("projection properties") {
    const C c = C::equality(1, 2, S(0.05));
    t::check_projection_reduces_violation(c, x);
    // One rigid projection of a two-point equality with c_s = 1 restores the length.
    Points3<S> y = x;
    abcm::Solver<C> solver;
    solver.add(c);
    solver.iterate(y, VecX<S>::Ones(y.cols()));
    CHECK(double((y.col(1) - y.col(2)).norm()) == Approx(0.05).epsilon(1e-5));
    // Equal masses move both ends by the same amount, along the segment.
    CHECK(double((y.col(1) - x.col(1)).norm()) ==
          Approx(double((y.col(2) - x.col(2)).norm())).epsilon(1e-3));
    // Exactly at rest length: untouched.
    t::check_satisfied_untouched(C::equality(1, 2, len), x);
    t::check_pinned_never_move(c, x, 1);
    t::check_pinned_never_move(c, x, 2);
    t::check_rigid_invariance(c, x, 5u, Tol<S>::rigid);
  }
  SECTION("strength scales the correction") {
    C c = C::equality(1, 2, S(0.05));
    c.settings.strength = S(0.5);
    Points3<S> y = x;
    abcm::Solver<C> solver;
    solver.add(c);
    solver.iterate(y, VecX<S>::Ones(y.cols()));
    CHECK(double((y.col(1) - y.col(2)).norm()) == Approx(0.5 * (double(len) + 0.05)).epsilon(1e-4));
  }
  SECTION("degenerate: coincident points") {
    Points3<S> y = x;
    y.col(2) = y.col(1);
    const C c = C::equality(1, 2, S(0.05));
    CHECK(c.value(y) == S(-0.05));
    t::check_finite_on(c, y);
    t::check_projection_reduces_violation(c, y);  // separated along a fixed direction
    t::check_finite_on(C::band(1, 2, S(0), S(0.1)), y);
  }
}

TEMPLATE_TEST_CASE("angle constraint C2 (Eq. 5-10, corrected derivative)", "[constraints][angle]",
                   float, double) {
  using S = TestType;
  using C = abcm::AngleConstraint<S>;
  const S phi = S(60.0 * EIGEN_PI / 180.0);
  const C c{{0, 1, 2}, phi, {}};
  CHECK(c.kind() == abcm::ConstraintKind::GreaterEqual);

  SECTION("value is arccos of the normalised dot product minus phi") {
    for (double deg : {10.0, 45.0, 90.0, 135.0, 179.0}) {
      const Points3<S> x = vertex<S>(deg);
      CHECK(double(c.value(x)) == Approx(deg * EIGEN_PI / 180.0 - double(phi)).margin(1e-4));
    }
  }
  SECTION("gradient against finite differences and AutoDiff") {
    for (double deg : {20.0, 59.0, 100.0, 160.0}) {
      const Points3<S> x = vertex<S>(deg);
      t::check_gradient_fd(c, x, Tol<S>::h, Tol<S>::fd);
      check_autodiff(c, angle_ad(c), x, Tol<S>::ad);
    }
  }
  SECTION("projection properties") {
    const Points3<S> sharp = vertex<S>(30.0);
    t::check_projection_reduces_violation(c, sharp);
    t::check_satisfied_untouched(c, vertex<S>(120.0));
    t::check_satisfied_untouched(c, vertex<S>(70.0));  // acute but above phi: the atan2 path
    t::check_pinned_never_move(c, sharp, 0);
    t::check_pinned_never_move(c, sharp, 1);
    t::check_pinned_never_move(c, sharp, 2);
    t::check_rigid_invariance(c, vertex<S>(40.0), 7u, 10 * Tol<S>::rigid);
    // Repeated projections open the vertex to phi.
    Points3<S> x = sharp;
    abcm::Solver<C> solver;
    solver.add(c);
    for (int i = 0; i < 50; ++i)
      solver.iterate(x, VecX<S>::Ones(3));
    CHECK(double(c.value(x)) > -1e-4);
  }
  SECTION("smoothness angle phi from k_s (Eq. 10)") {
    CHECK(double(abcm::smoothness_angle<S>(4, S(1))) == Approx(EIGEN_PI / 2));
    CHECK(double(abcm::smoothness_angle<S>(32, S(0.5))) == Approx(30.0 / 32.0 * EIGEN_PI * 0.5));
    CHECK(abcm::smoothness_angle<S>(12, S(0)) == S(0));
    CHECK(abcm::smoothness_angle<S>(2, S(1)) == S(0));
    // A regular N-gon meets the k_s = 1 bound with equality (up to rounding).
    const Points3<S> P = t::circle<S>(12);
    const C regular{{0, 1, 2}, abcm::smoothness_angle<S>(12, S(1)), {}};
    CHECK(std::abs(double(regular.value(P))) < 1e-5);
  }
  SECTION("degenerate input stays finite") {
    Points3<S> x = vertex<S>(50.0);
    x.col(0) = x.col(1);  // coincident with the vertex
    CHECK(double(c.value(x)) == Approx(EIGEN_PI - double(phi)).margin(1e-5));
    t::check_finite_on(c, x);
    t::check_finite_on(c, vertex<S>(180.0));   // straight
    const Points3<S> folded = vertex<S>(0.0);  // collinear, both arms on the same side
    t::check_finite_on(c, folded);
    t::check_projection_reduces_violation(c, folded);  // opened in a fixed direction
    t::check_finite_on(c, vertex<S>(1e-5));
    Points3<S> all = Points3<S>::Zero(3, 3);
    t::check_finite_on(c, all);
  }
}

TEMPLATE_TEST_CASE("minimum distance between non-adjacent points", "[constraints][min_distance]",
                   float, double) {
  using S = TestType;
  using C = abcm::MinDistanceConstraint<S>;
  const Points3<S> x = t::perturbed(t::circle<S>(8), 0.01, 2u);
  const S dist = (x.col(0) - x.col(3)).norm();

  SECTION("value and gradient") {
    const C c{{0, 3}, dist * S(1.5), {}};
    CHECK(c.kind() == abcm::ConstraintKind::GreaterEqual);
    CHECK(double(c.value(x)) == Approx(-0.5 * double(dist)).epsilon(1e-4));
    t::check_gradient_fd(c, x, Tol<S>::h, Tol<S>::fd);
    check_autodiff(c, min_distance_ad(c), x, Tol<S>::ad);
  }
  SECTION("projection properties") {
    const C violated{{0, 3}, dist * S(1.5), {}};
    t::check_projection_reduces_violation(violated, x);
    Points3<S> y = x;
    abcm::Solver<C> solver;
    solver.add(violated);
    solver.iterate(y, VecX<S>::Ones(y.cols()));
    CHECK(double((y.col(0) - y.col(3)).norm()) == Approx(1.5 * double(dist)).epsilon(1e-4));
    t::check_satisfied_untouched(C{{0, 3}, dist * S(0.5), {}}, x);
    // The squared-distance skip must agree with the exact test at the boundary.
    t::check_satisfied_untouched(C{{0, 3}, dist, {}}, x);
    t::check_pinned_never_move(violated, x, 0);
    t::check_pinned_never_move(violated, x, 3);
    t::check_rigid_invariance(violated, x, 9u, Tol<S>::rigid);
  }
  SECTION("coincident points are pushed apart, never NaN") {
    Points3<S> y = x;
    y.col(3) = y.col(0);
    const C c{{0, 3}, S(0.02), {}};
    t::check_finite_on(c, y);
    t::check_projection_reduces_violation(c, y);
  }
}

TEMPLATE_TEST_CASE("planarity constraint C4 (Eq. 15-20)", "[constraints][planarity]", float,
                   double) {
  using S = TestType;
  using C = abcm::PlanarityConstraint<S>;
  const Index n = 12;
  const Points3<S> x = t::perturbed(wavy_circle<S>(n, 0.02), 0.003, 4u);

  SECTION("value: mean squared distance to the shoelace plane minus d_Pl") {
    const C c{0, n, S(1e-5), {}};
    CHECK(c.kind() == abcm::ConstraintKind::LessEqual);
    const Points3<double> X = x.template cast<double>();
    const Eigen::Vector3d nh = abcm::polygon_normal(X).normalized();
    const Eigen::Vector3d m = abcm::mean_point(X);
    double ms = 0;
    for (Index i = 0; i < n; ++i)
      ms += std::pow(nh.dot(X.col(i) - m), 2);
    ms /= double(n);
    CHECK(double(c.value(x)) == Approx(ms - 1e-5).epsilon(1e-3));
  }
  SECTION("gradient (DESIGN.md form of Eq. 16-19) against finite differences and AutoDiff") {
    const C c{0, n, S(1e-5), {}};
    t::check_gradient_fd(c, x, Tol<S>::h * 0.1, Tol<S>::fd);
    check_autodiff(c, planarity_ad(c), x, Tol<S>::ad);
    // Particles away from the first one: a chain stored after other particles.
    Points3<S> shifted(3, n + 3);
    shifted.leftCols(3) = Points3<S>::Random(3, 3);
    shifted.rightCols(n) = x;
    const C c2{3, n, S(1e-5), {}};
    CHECK(double(c2.value(shifted)) == Approx(double(c.value(x))).epsilon(1e-5));
    check_autodiff(c2, planarity_ad(c2), shifted, Tol<S>::ad);
  }
  SECTION("bound d_Pl from k_Pl (Eq. 20)") {
    CHECK(double(abcm::planarity_bound(S(1.6), S(0.85))) == Approx(std::pow(0.1 * 0.15, 2)));
    CHECK(abcm::planarity_bound(S(1), S(1)) == S(0));
  }
  SECTION("projection properties") {
    const C c{0, n, S(1e-5), {}};
    t::check_projection_reduces_violation(c, x);
    t::check_satisfied_untouched(C{0, n, S(1e-2), {}}, x);
    t::check_satisfied_untouched(c, t::circle<S>(n));
    t::check_pinned_never_move(c, x, 0);
    t::check_pinned_never_move(c, x, 5);
    t::check_rigid_invariance(c, x, 11u, 10 * Tol<S>::rigid);
    // Repeated projections flatten the chain below the bound.
    Points3<S> y = x;
    abcm::Solver<C> solver;
    solver.add(c);
    for (int i = 0; i < 100; ++i)
      solver.iterate(y, VecX<S>::Ones(n));
    CHECK(double(c.value(y)) < 1e-6);
  }
  SECTION("degenerate input stays finite") {
    const C c{0, 3, S(1e-6), {}};
    const Points3<S> tri = t::perturbed(t::circle<S>(3), 0.01, 6u);  // N = 3: always planar
    CHECK(double(c.value(tri)) == Approx(-1e-6).margin(1e-7));
    t::check_finite_on(c, tri);
    Points3<S> line(3, 6);
    for (Index i = 0; i < 6; ++i)
      line.col(i) << S(0.01) * S(i), S(0.02) * S(i), S(0);
    const C c6{0, 6, S(1e-6), {}};
    CHECK(c6.value(line) == S(-1e-6));  // collinear: zero shoelace normal
    t::check_finite_on(c6, line);
    t::check_finite_on(c6, Points3<S>::Zero(3, 6));  // coincident
    Points3<S> bowtie(3, 4);                         // zero net area
    bowtie << 0, 1, 1, 0, 0, 1, 0, 1, 0, 0, 0, 0;
    bowtie *= S(0.1);
    t::check_finite_on(C{0, 4, S(1e-6), {}}, bowtie);
  }
}

TEMPLATE_TEST_CASE("grasp constraint: a particle held at a point of a moving gripper frame",
                   "[constraints][grasp]", float, double) {
  using S = TestType;
  using C = abcm::GraspConstraint<S>;
  using M3 = Eigen::Matrix<S, 3, 3>;
  using V3 = abcm::Vec3<S>;
  Points3<S> x = t::perturbed(t::circle<S>(8), 0.01, 3u);
  const M3 R0 = t::random_rotation<S>(5u);
  const V3 t0(S(0.1), S(-0.2), S(0.3));
  const C rigid = C::hold(2, x.col(2), R0, t0);
  const C slack = C::hold(2, x.col(2), R0, t0, S(0.01));

  SECTION("held where it was grasped: satisfied, zero gradient") {
    CHECK(std::abs(double(rigid.value(x))) < 1e-6);
    t::check_satisfied_untouched(rigid, x);
    CHECK(t::analytic_gradient(rigid, x).isZero());
  }
  SECTION("the target moves with the gripper pose") {
    const M3 R1 = t::random_rotation<S>(9u);
    const V3 t1(S(-0.05), S(0.02), S(0.4));
    C c = rigid;
    c.set_pose(R1, t1);
    const V3 expected = R1 * (R0.transpose() * (V3(x.col(2)) - t0)) + t1;
    CHECK((c.target - expected).norm() < S(1e-5));
    CHECK(double(c.value(x)) == Approx(double((V3(x.col(2)) - expected).norm())).epsilon(1e-4));
    t::check_gradient_fd(c, x, Tol<S>::h, Tol<S>::fd);
    t::check_projection_reduces_violation(c, x);
    t::check_finite_on(c, x);
    // one rigid projection of a free particle puts it on the target
    abcm::VecX<S> w = abcm::VecX<S>::Ones(x.cols());
    Points3<S> y = x;
    abcm::project_pbd(c, y, w, t::analytic_gradient(c, y), c.value(y));
    CHECK((V3(y.col(2)) - expected).norm() < S(1e-5));
    // a pinned particle (inverse mass 0) is never moved
    t::check_pinned_never_move(c, x, 2);
  }
  SECTION("slack: free inside the ball, pulled to its surface outside") {
    x.col(2) += V3(S(0.005), S(0), S(0));
    CHECK(slack.value(x) == S(0));
    CHECK(t::analytic_gradient(slack, x).isZero());
    x.col(2) += V3(S(0.015), S(0), S(0));
    CHECK(double(slack.value(x)) == Approx(0.01).margin(1e-5));
    t::check_gradient_fd(slack, x, Tol<S>::h, Tol<S>::fd);
  }
  SECTION("never NaN on its target or on non-finite input") {
    Points3<S> y = x;
    y.col(2) = rigid.target;
    S v;
    const auto g = t::analytic_gradient(rigid, y, &v);
    CHECK(v == S(0));
    CHECK(g.allFinite());
  }
  SECTION("autodiff gradient") {
    C c = rigid;
    c.set_pose(t::random_rotation<S>(11u), V3(S(0.2), S(0.1), S(0)));
    abcm::GraspConstraint<t::AutoDiff> ad;
    ad.particle_index = c.particle_index;
    ad.local = c.local.template cast<double>().template cast<t::AutoDiff>();
    ad.target = c.target.template cast<double>().template cast<t::AutoDiff>();
    ad.slack = double(c.slack);
    check_autodiff(c, ad, x, Tol<S>::ad);
  }
}
