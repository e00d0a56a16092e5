// SPDX-License-Identifier: BSD-3-Clause
// Polygon measures, the particle store and boundary components, in float and double.
#include <abcm/abcm.hpp>
#include <catch2/catch.hpp>
#include <cmath>
#include <constraint_checks.hpp>
#include <stdexcept>

namespace t = abcm::test;
using abcm::Index;
using abcm::Points3;

namespace {
/// Axis-aligned rectangle a x b in the z = 0 plane, counter-clockwise.
template <class S>
Points3<S> rectangle(S a, S b) {
  Points3<S> P(3, 4);
  P << 0, a, a, 0, 0, 0, b, b, 0, 0, 0, 0;
  return P;
}
}  // namespace

TEMPLATE_TEST_CASE("arc length, mean point, normal and area", "[geometry]", float, double) {
  using S = TestType;
  const Points3<S> R = rectangle(S(0.3), S(0.1));
  CHECK(double(abcm::arc_length(R)) == Approx(0.8));
  CHECK(abcm::mean_point(R).isApprox(abcm::Vec3<S>(S(0.15), S(0.05), S(0))));
  // Eq. (14): perpendicular, |n_p| = twice the area, right-hand rule.
  const abcm::Vec3<S> n = abcm::polygon_normal(R);
  CHECK(double(n.z()) == Approx(2 * 0.03));
  CHECK(std::abs(double(n.x())) < 1e-7);
  CHECK(double(abcm::polygon_area(R)) == Approx(0.03));
  const Points3<S> reversed = R.rowwise().reverse();
  CHECK(double(abcm::polygon_normal(reversed).z()) == Approx(-0.06));
  // Invariant to translation (the sum is taken about the mean point), covariant to rotation.
  const Eigen::Matrix<S, 3, 3> Rot = t::random_rotation<S>(2u);
  const Points3<S> moved = (Rot * R).colwise() + abcm::Vec3<S>(S(10), S(-20), S(5));
  CHECK((abcm::polygon_normal(moved) - Rot * n).norm() < S(2e-4));
  CHECK(double(abcm::arc_length(moved)) == Approx(0.8).epsilon(1e-5));
  // Any Eigen expression works: a block of a larger matrix, a Map.
  Points3<S> big(3, 6);
  big.setZero();
  big.middleCols(1, 4) = R;
  CHECK(double(abcm::arc_length(big.middleCols(1, 4))) == Approx(0.8));
  const Eigen::Map<const Points3<S>> map(R.data(), 3, 4);
  CHECK(abcm::polygon_normal(map) == n);
  // Fewer than three points: no area.
  CHECK(abcm::polygon_normal(R.leftCols(2)).isZero());
  CHECK(abcm::arc_length(Points3<S>(3, 0)) == S(0));
}

TEMPLATE_TEST_CASE("relative opening size S (Eq. 26)", "[geometry]", float, double) {
  using S = TestType;
  // 1 for a circle (a fine regular polygon approaches it from below).
  const S s256 = abcm::relative_opening_size(t::circle<S>(256));
  CHECK(double(s256) == Approx(1.0).epsilon(1e-3));
  CHECK(s256 <= S(1));
  // Regular N-gon: S = pi / (N tan(pi / N)).
  for (Index n : {3, 4, 8, 32}) {
    const double expected = EIGEN_PI / (double(n) * std::tan(EIGEN_PI / double(n)));
    CHECK(double(abcm::relative_opening_size(t::circle<S>(n))) == Approx(expected).epsilon(1e-4));
  }
  // Square: pi / 4; a flattened ellipse is smaller.
  CHECK(double(abcm::relative_opening_size(rectangle(S(1), S(1)))) == Approx(EIGEN_PI / 4));
  CHECK(abcm::relative_opening_size(rectangle(S(1), S(0.05))) < S(0.2));
  // 0 for a collapsed opening (all points on a line, or all coincident), never NaN.
  Points3<S> line(3, 8);
  for (Index i = 0; i < 8; ++i)
    line.col(i) << S(i < 4 ? i : 8 - i), S(0), S(0);
  CHECK(abcm::relative_opening_size(line) == S(0));
  CHECK(abcm::relative_opening_size(Points3<S>::Zero(3, 5)) == S(0));
  // Orientation does not matter.
  const Points3<S> C = t::circle<S>(16);
  const Points3<S> Cr = C.rowwise().reverse();
  CHECK(abcm::relative_opening_size(Cr) == Approx(abcm::relative_opening_size(C)));
}

TEMPLATE_TEST_CASE("internal angles", "[geometry]", float, double) {
  using S = TestType;
  const Points3<S> R = rectangle(S(0.3), S(0.1));
  const auto a = abcm::internal_angles(R);
  REQUIRE(a.size() == 4);
  for (Index i = 0; i < 4; ++i)
    CHECK(double(a[i]) == Approx(EIGEN_PI / 2));
  // Regular N-gon: (N - 2) / N pi everywhere, the k_s = 1 angle of Eq. (10).
  const auto h = abcm::internal_angles(t::circle<S>(6));
  for (Index i = 0; i < 6; ++i)
    CHECK(double(h[i]) == Approx(4.0 / 6.0 * EIGEN_PI));
  // A vertex coinciding with a neighbour counts as straight; a fold is 0.
  Points3<S> D(3, 4);
  D << 0, 0, 1, 2, 0, 0, 0, 0, 0, 0, 0, 0;
  const auto d = abcm::internal_angles(D);
  CHECK(double(d[0]) == Approx(EIGEN_PI));
  CHECK(double(d[1]) == Approx(EIGEN_PI));
  CHECK(double(d[3]) == Approx(0.0).margin(1e-6));
  CHECK(d.allFinite());
}

TEMPLATE_TEST_CASE("best-fit plane", "[geometry]", float, double) {
  using S = TestType;
  // Points on a tilted plane: the normal is recovered, oriented like Eq. (14).
  const Eigen::Matrix<S, 3, 3> Rot = t::random_rotation<S>(8u);
  const abcm::Vec3<S> offset(S(0.5), S(0.2), S(1.0));
  const Points3<S> P = (Rot * t::circle<S>(20)).colwise() + offset;
  const auto plane = abcm::best_fit_plane(P);
  CHECK((plane.normal - Rot.col(2)).norm() < S(1e-4));
  CHECK(double(plane.normal.norm()) == Approx(1.0));
  CHECK((plane.point - offset).norm() < S(1e-5));
  CHECK(double(plane.rms_distance) < 1e-5);
  CHECK(std::abs(double(plane.signed_distance(offset + S(0.3) * Rot.col(2)))) ==
        Approx(0.3).epsilon(1e-4));
  const Points3<S> Pr = P.rowwise().reverse();
  CHECK((abcm::best_fit_plane(Pr).normal + Rot.col(2)).norm() < S(1e-4));
  // Out-of-plane noise shows in rms_distance.
  Points3<S> Q = t::circle<S>(40);
  for (Index i = 0; i < 40; ++i)
    Q(2, i) = (i % 2 ? S(0.01) : S(-0.01));
  const auto noisy = abcm::best_fit_plane(Q);
  CHECK(double(noisy.rms_distance) == Approx(0.01).epsilon(1e-3));
  // Collinear and coincident points: a unit normal, never NaN.
  Points3<S> line(3, 5);
  for (Index i = 0; i < 5; ++i)
    line.col(i) << S(i), S(2 * i), S(0);
  const auto pl = abcm::best_fit_plane(line);
  CHECK(pl.normal.allFinite());
  CHECK(double(pl.normal.norm()) == Approx(1.0));
  CHECK(std::abs(double(pl.normal.dot(abcm::Vec3<S>(S(1), S(2), S(0)).normalized()))) < 1e-4);
  const auto pc = abcm::best_fit_plane(Points3<S>::Zero(3, 4));
  CHECK(pc.normal.allFinite());
  CHECK(double(pc.normal.norm()) == Approx(1.0));
  CHECK(pc.rms_distance == S(0));
}

TEMPLATE_TEST_CASE("resample_closed", "[geometry]", float, double) {
  using S = TestType;
  const Points3<S> R = rectangle(S(0.3), S(0.1));  // L = 0.8
  const Points3<S> Q = abcm::resample_closed(R, 16);
  REQUIRE(Q.cols() == 16);
  CHECK(Q.col(0) == R.col(0));
  for (Index i = 0; i < 16; ++i) {
    const S seg = (Q.col((i + 1) % 16) - Q.col(i)).norm();
    // Spacing 0.05 along the arc; a chord around a corner is shorter.
    CHECK(double(seg) <= 0.05 + 1e-5);
    CHECK(double(seg) >= 0.05 / std::sqrt(2.0) - 1e-5);
  }
  CHECK(double(abcm::arc_length(Q)) == Approx(0.8).epsilon(0.02));
  CHECK(double(abcm::polygon_normal(Q).z()) > 0);  // orientation preserved
  // Every output point lies on the rectangle's boundary.
  for (Index i = 0; i < 16; ++i) {
    const S x = Q(0, i), y = Q(1, i);
    const bool on = std::abs(double(x)) < 1e-5 || std::abs(double(x) - 0.3) < 1e-5 ||
                    std::abs(double(y)) < 1e-5 || std::abs(double(y) - 0.1) < 1e-5;
    CHECK(on);
  }
  // A fine circle resampled to fewer points keeps the radius; duplicates are harmless.
  Points3<S> Cd(3, 65);
  Cd.leftCols(64) = t::circle<S>(64);
  Cd.col(64) = Cd.col(63);
  const Points3<S> C8 = abcm::resample_closed(Cd, 8);
  for (Index i = 0; i < 8; ++i)
    CHECK(double(C8.col(i).norm()) == Approx(0.1).epsilon(2e-3));
  CHECK(abcm::resample_closed(R, 1).col(0) == R.col(0));
  // Errors.
  CHECK_THROWS_AS(abcm::resample_closed(R, 0), std::invalid_argument);
  CHECK_THROWS_AS(abcm::resample_closed(Points3<S>(3, 0), 4), std::invalid_argument);
  CHECK_THROWS_AS(abcm::resample_closed(Points3<S>::Zero(3, 5), 4), std::invalid_argument);
  Points3<S> bad = R;
  bad(1, 2) = std::numeric_limits<S>::quiet_NaN();
  CHECK_THROWS_AS(abcm::resample_closed(bad, 4), std::invalid_argument);
  CHECK_THROWS_AS(
      abcm::resample_closed(Eigen::Matrix<S, Eigen::Dynamic, Eigen::Dynamic>::Zero(2, 4), 4),
      std::invalid_argument);
}

TEMPLATE_TEST_CASE("particle store and boundary components", "[geometry][models]", float, double) {
  using S = TestType;
  abcm::ParticleStore<S> store;
  CHECK(store.size() == 0);
  const Index first = store.append(Points3<S>::Zero(3, 2), S(2));
  CHECK(first == 0);
  CHECK(store.inverse_masses()[1] == S(2));
  // Oriented along the requested direction by the right-hand rule, point 0 kept first.
  const Points3<S> C = t::circle<S>(10);
  const auto up = abcm::add_boundary_component(store, C, abcm::Vec3<S>::UnitZ());
  CHECK(up.first == 2);
  CHECK(up.size() == 10);
  CHECK(abcm::polygon_normal(up.points(store)).z() > S(0));
  const auto down = abcm::add_boundary_component(store, C, abcm::Vec3<S>(S(0), S(0), S(-1)));
  CHECK(down.first == 12);
  CHECK(abcm::polygon_normal(down.points(store)).z() < S(0));
  CHECK(store.positions().col(down.particle(0)) == C.col(0));
  CHECK(store.positions().col(down.particle(1)) == C.col(9));
  // Cyclic particle indices.
  CHECK(up.particle(-1) == up.first + 9);
  CHECK(up.particle(10) == up.first);
  CHECK(up.particle(23) == up.first + 3);
  // N = 3 is allowed; fewer points or bad input are errors.
  CHECK(abcm::add_boundary_component(store, C.leftCols(3)).count == 3);
  CHECK_THROWS_AS(abcm::add_boundary_component(store, C.leftCols(2)), std::invalid_argument);
  Points3<S> bad = C;
  bad(0, 4) = std::numeric_limits<S>::infinity();
  CHECK_THROWS_AS(abcm::add_boundary_component(store, bad), std::invalid_argument);
  CHECK_THROWS_AS(store.append(Points3<S>::Zero(3, 1), S(-1)), std::invalid_argument);
  // Pins and masses.
  store.pin(3);
  CHECK(store.inverse_masses()[3] == S(0));
  store.set_inverse_mass(3, S(0.5));
  CHECK(store.inverse_masses()[3] == S(0.5));
  CHECK_THROWS_AS(store.set_inverse_mass(3, S(-1)), std::invalid_argument);
  CHECK(store.size() == 25);
  CHECK(store.positions().allFinite());
}
