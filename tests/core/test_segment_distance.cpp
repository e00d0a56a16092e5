// SPDX-License-Identifier: BSD-3-Clause
// Closest points of two segments, the segment-segment minimum distance constraint (value,
// gradient against central differences and AutoDiff, projection properties), in float and
// double, and the continuous crossing test of two moving segments.
#include <abcm/abcm.hpp>
#include <catch2/catch.hpp>
#include <cmath>
#include <constraint_checks.hpp>
#include <random>

namespace t = abcm::test;
using abcm::Index;
using abcm::Points3;
using abcm::Vec3;

namespace {

template <class S>
struct SegmentTol;
template <>
struct SegmentTol<float> {
  static constexpr double h = 1e-3, fd = 3e-2, closest = 2e-4;
};
template <>
struct SegmentTol<double> {
  static constexpr double h = 1e-6, fd = 1e-6, closest = 1e-9;
};

// Brute force: the smallest distance over a fine grid of (s, t), refined around the best.
double brute_distance(const Vec3<double>& p0, const Vec3<double>& p1, const Vec3<double>& q0,
                      const Vec3<double>& q1) {
  double best = 1e300, bs = 0, bt = 0;
  const int n = 200;
  for (int i = 0; i <= n; ++i)
    for (int j = 0; j <= n; ++j) {
      const double s = double(i) / n, u = double(j) / n;
      const double d = (p0 + s * (p1 - p0) - q0 - u * (q1 - q0)).norm();
      if (d < best) best = d, bs = s, bt = u;
    }
  for (double step = 1.0 / n; step > 1e-12; step *= 0.5)
    for (int di = -1; di <= 1; ++di)
      for (int dj = -1; dj <= 1; ++dj) {
        const double s = std::clamp(bs + di * step, 0.0, 1.0);
        const double u = std::clamp(bt + dj * step, 0.0, 1.0);
        const double d = (p0 + s * (p1 - p0) - q0 - u * (q1 - q0)).norm();
        if (d < best) best = d, bs = s, bt = u;
      }
  return best;
}

// Four points: two crossing, skew segments 0.02 apart (closest points inside both).
template <class S>
Points3<S> skew_pair(double gap = 0.02) {
  Points3<double> x(3, 6);
  x.setRandom();
  x.col(1) << -0.05, 0.0, 0.0;
  x.col(2) << 0.06, 0.01, 0.0;
  x.col(3) << 0.0, -0.04, gap;
  x.col(4) << 0.01, 0.05, gap;
  const Eigen::Matrix3d R = t::random_rotation<double>(7u);
  return ((R * x).colwise() + Eigen::Vector3d(0.3, 0.1, 0.8)).template cast<S>();
}

template <class S>
abcm::SegmentDistanceConstraint<S> pair_constraint(double dmin) {
  return {{1, 2, 3, 4}, S(dmin), {}};
}

}  // namespace

TEMPLATE_TEST_CASE("closest points of two segments", "[core][segment]", float, double) {
  using S = TestType;
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-1, 1);
  for (int trial = 0; trial < 200; ++trial) {
    Vec3<double> p[4];
    for (auto& v : p)
      v << u(rng), u(rng), u(rng);
    if (trial % 4 == 1) p[3] = p[2] + 0.7 * (p[1] - p[0]);  // parallel
    if (trial % 4 == 2) p[1] = p[0];                        // a point
    if (trial % 8 == 3) p[3] = p[2];                        // a point
    const auto cp =
        abcm::closest_points<S>(p[0].cast<S>(), p[1].cast<S>(), p[2].cast<S>(), p[3].cast<S>());
    const double ref = brute_distance(p[0], p[1], p[2], p[3]);
    INFO("trial " << trial);
    REQUIRE(std::isfinite(double(cp.distance_squared)));
    CHECK(cp.s >= S(0));
    CHECK(cp.s <= S(1));
    CHECK(cp.t >= S(0));
    CHECK(cp.t <= S(1));
    CHECK(std::sqrt(double(cp.distance_squared)) == Approx(ref).margin(SegmentTol<S>::closest));
  }
  // coincident and collinear overlapping segments
  const Vec3<S> a(S(0), S(0), S(0)), b(S(1), S(0), S(0)), c(S(0.5), S(0), S(0));
  CHECK(abcm::closest_points<S>(a, b, c, Vec3<S>(S(2), S(0), S(0))).distance_squared == S(0));
  CHECK(abcm::closest_points<S>(a, a, a, a).distance_squared == S(0));
}

TEMPLATE_TEST_CASE("segment distance constraint: value and gradient", "[core][segment][constraint]",
                   float, double) {
  using S = TestType;
  const auto c = pair_constraint<S>(0.05);
  const Points3<S> x = skew_pair<S>();
  CHECK(double(c.value(x)) == Approx(0.02 - 0.05).margin(SegmentTol<S>::closest * 10));
  t::check_gradient_fd(c, x, SegmentTol<S>::h, SegmentTol<S>::fd);
  // closest point at an end of one segment (clamped s), and both clamped
  Points3<S> y = x;
  y.col(2) = x.col(1) + S(0.3) * (x.col(2) - x.col(1));
  t::check_gradient_fd(c, y, SegmentTol<S>::h, SegmentTol<S>::fd);
  y.col(4) = y.col(3) - S(0.2) * (x.col(4) - x.col(3));
  t::check_gradient_fd(c, y, SegmentTol<S>::h, SegmentTol<S>::fd);
  t::check_rigid_invariance(c, x, 3u, SegmentTol<S>::fd);
  t::check_projection_reduces_violation(c, x);
  t::check_pinned_never_move(c, x, 3);
  t::check_satisfied_untouched(pair_constraint<S>(0.01), x);
  // far apart: the box test skips the pair, nothing moves
  Points3<S> far = x;
  far.col(3) += Vec3<S>(S(1), S(1), S(1));
  far.col(4) += Vec3<S>(S(1), S(1), S(1));
  t::check_satisfied_untouched(c, far);
}

TEST_CASE("segment distance gradient matches AutoDiff", "[core][segment][constraint]") {
  const Points3<double> x = skew_pair<double>();
  const abcm::SegmentDistanceConstraint<t::AutoDiff> c_ad{{1, 2, 3, 4}, 0.05, {}};
  t::check_gradient_autodiff(pair_constraint<double>(0.05), c_ad, x, 1e-9);
  Points3<double> y = x;
  y.col(2) = x.col(1) + 0.3 * (x.col(2) - x.col(1));
  t::check_gradient_autodiff(pair_constraint<double>(0.05), c_ad, y, 1e-9);
}

TEMPLATE_TEST_CASE("segment distance: degenerate pairs stay finite and separate",
                   "[core][segment][constraint]", float, double) {
  using S = TestType;
  const auto c = pair_constraint<S>(0.05);
  // intersecting segments (distance 0): pushed apart along the common normal
  Points3<S> x = skew_pair<S>(0.0);
  t::check_finite_on(c, x);
  {
    Points3<S> y = x;
    abcm::Solver<abcm::SegmentDistanceConstraint<S>> solver;
    solver.add(c);
    for (int i = 0; i < 5; ++i)
      solver.iterate(y, abcm::VecX<S>::Ones(y.cols()));
    CHECK(double(c.value(y)) > -1e-4);
  }
  // parallel overlapping segments, collinear ones, zero-length ones
  Points3<S> p = x;
  p.col(3) = p.col(1) + Vec3<S>(S(0), S(0), S(0.01));
  p.col(4) = p.col(2) + Vec3<S>(S(0), S(0), S(0.01));
  t::check_finite_on(c, p);
  // (the distance has a kink there: a continuum of closest points; any one gives a valid step)
  const Vec3<double> dir = (p.col(2) - p.col(1)).template cast<double>().normalized();
  const Vec3<double> off(0, 0, 0.01);
  CHECK(double(c.value(p)) == Approx((off - off.dot(dir) * dir).norm() - 0.05).margin(1e-5));
  p.col(3) = p.col(1) + S(0.5) * (p.col(2) - p.col(1));
  p.col(4) = p.col(2) + S(0.5) * (p.col(2) - p.col(1));
  t::check_finite_on(c, p);
  p.col(2) = p.col(1);
  p.col(4) = p.col(3);
  t::check_finite_on(c, p);
  p.col(3) = p.col(1);
  p.col(4) = p.col(1);
  t::check_finite_on(c, p);
}

TEMPLATE_TEST_CASE("moving segments: crossing test", "[core][segment]", float, double) {
  using S = TestType;
  using V = Vec3<S>;
  const V p0(S(-1), S(0), S(0)), p1(S(1), S(0), S(0));
  const V q0(S(0), S(-1), S(0.5)), q1(S(0), S(1), S(0.5));
  // q moves down through p: crosses at time 0.5 / 0.8
  const V down(S(0), S(0), S(-0.8));
  auto c =
      abcm::segments_cross_during_motion<S>(p0, p1, q0, q1, p0, p1, V(q0 + down), V(q1 + down));
  CHECK(c.crosses);
  CHECK(c.time == Approx(0.625).margin(1e-6));
  // the same motion stopping short, and moving beside p (the lines cross outside p)
  const V shorter(S(0), S(0), S(-0.4));
  CHECK_FALSE(abcm::segments_cross_during_motion<S>(p0, p1, q0, q1, p0, p1, V(q0 + shorter),
                                                    V(q1 + shorter))
                  .crosses);
  const V side(S(3), S(0), S(0));
  CHECK_FALSE(abcm::segments_cross_during_motion<S>(p0, p1, V(q0 + side), V(q1 + side), p0, p1,
                                                    V(q0 + side + down), V(q1 + side + down))
                  .crosses);
  // both move: p up, q down, meeting at time 0.5
  const V up(S(0), S(0), S(0.4));
  c = abcm::segments_cross_during_motion<S>(p0, p1, q0, q1, V(p0 + up), V(p1 + up), V(q0 - up),
                                            V(q1 - up));
  CHECK(c.crosses);
  CHECK(c.time == Approx(0.625).margin(1e-6));
  // a tilting segment that sweeps through p, while p turns (cubic volume)
  const V r0(S(0.2), S(-1), S(0.5)), r1(S(0.2), S(1), S(0.5));
  const V R0(S(0.2), S(-1), S(-0.3)), R1(S(0.2), S(1), S(-0.9));
  const V P0(S(-1), S(-0.2), S(0)), P1(S(1), S(0.2), S(0.05));
  CHECK(abcm::segments_cross_during_motion<S>(p0, p1, r0, r1, P0, P1, R0, R1).crosses);
  CHECK_FALSE(abcm::segments_cross_during_motion<S>(p0, p1, r0, r1, P0, P1, r0, r1).crosses);
  // no motion, parallel motion and motion within one plane away from each other
  CHECK_FALSE(abcm::segments_cross_during_motion<S>(p0, p1, q0, q1, p0, p1, q0, q1).crosses);
  const V a0(S(-1), S(0.5), S(0)), a1(S(1), S(0.5), S(0)), slide(S(0.3), S(0.1), S(0));
  CHECK_FALSE(
      abcm::segments_cross_during_motion<S>(p0, p1, a0, a1, p0, p1, V(a0 + slide), V(a1 + slide))
          .crosses);
  // within one plane: a short segment sliding across p
  const V b0(S(0), S(0.5), S(0)), b1(S(0), S(0.3), S(0)), across(S(0), S(-0.8), S(0));
  CHECK(
      abcm::segments_cross_during_motion<S>(p0, p1, b0, b1, p0, p1, V(b0 + across), V(b1 + across))
          .crosses);
}
