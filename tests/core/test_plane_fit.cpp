// SPDX-License-Identifier: BSD-3-Clause
// Robust plane fit (RANSAC + least squares) and the table frame of a plane, float and double.
#include <abcm/abcm.hpp>
#include <catch2/catch.hpp>
#include <cmath>
#include <limits>
#include <random>

using abcm::Index;
using abcm::Points3;
using abcm::Vec3;

namespace {
// A plane through (0, 0, 0.8) with normal n (towards the origin), `inliers` points on it with
// Gaussian noise `sigma`, `outliers` points uniformly in a box in front of it, and NaN columns.
template <class S>
Points3<S> scene(const Vec3<S>& n, int inliers, int outliers, double sigma, int nans) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-0.5, 0.5);
  std::normal_distribution<double> g(0.0, sigma);
  const Vec3<S> x = n.unitOrthogonal(), y = n.cross(x), c(S(0), S(0), S(0.8));
  Points3<S> P(3, inliers + outliers + nans);
  Index k = 0;
  for (int i = 0; i < inliers; ++i)
    P.col(k++) = c + S(u(rng)) * x + S(u(rng)) * y + S(g(rng)) * n;
  for (int i = 0; i < outliers; ++i)
    P.col(k++) = Vec3<S>(S(u(rng)), S(u(rng)), S(0.4 + 0.3 * (u(rng) + 0.5)));
  for (int i = 0; i < nans; ++i)
    P.col(k++).setConstant(std::numeric_limits<S>::quiet_NaN());
  return P;
}
}  // namespace

TEMPLATE_TEST_CASE("robust plane fit: the dominant plane despite 40 % outliers and NaN",
                   "[geometry][plane]", float, double) {
  using S = TestType;
  const Vec3<S> n = Vec3<S>(S(0.1), S(-0.6), S(-1)).normalized();  // towards the origin
  const Points3<S> P = scene<S>(n, 3000, 2000, 0.002, 500);
  const auto fit = abcm::robust_plane_fit(P);
  REQUIRE(fit.found);
  CHECK(fit.points == 5000);
  CHECK(fit.inliers > 2600);  // within 4 mm (refine_distance) of the plane: 2 sigma
  CHECK(fit.inliers < 3200);
  const double angle = std::acos(std::min(1.0, double(fit.plane.normal.dot(n))));
  CHECK(angle < 0.01);  // oriented towards the viewpoint (origin), within 0.6 degrees
  CHECK(std::abs(double(fit.plane.signed_distance(Vec3<S>(S(0), S(0), S(0.8))))) < 0.002);
  CHECK(double(fit.plane.rms_distance) < 0.003);
  // a least-squares fit of all points is pulled away by the outliers
  const auto ls = abcm::best_fit_plane(P.leftCols(5000));
  CHECK(std::acos(std::min(1.0, std::abs(double(ls.normal.dot(n))))) > 5 * angle);
  // deterministic; the subsample still finds it
  const auto again = abcm::robust_plane_fit(P);
  CHECK(again.plane.normal == fit.plane.normal);
  abcm::RobustPlaneSettings<S> few;
  few.max_points = 600;
  const auto sub = abcm::robust_plane_fit(P, few);
  REQUIRE(sub.found);
  CHECK(sub.points <= 601);
  CHECK(std::acos(std::min(1.0, double(sub.plane.normal.dot(n)))) < 0.03);
  // the viewpoint decides the orientation
  few.viewpoint = Vec3<S>(S(0), S(0), S(5));
  CHECK(abcm::robust_plane_fit(P, few).plane.normal.dot(n) < S(-0.99));
}

TEMPLATE_TEST_CASE("robust plane fit: too few or collinear points are not a plane",
                   "[geometry][plane]", float, double) {
  using S = TestType;
  Points3<S> two(3, 2);
  two << 0, 1, 0, 0, 1, 1;
  CHECK_FALSE(abcm::robust_plane_fit(two).found);
  Points3<S> line(3, 50);
  for (Index i = 0; i < 50; ++i)
    line.col(i) = Vec3<S>(S(i) * S(0.01), S(0), S(1));
  CHECK_FALSE(abcm::robust_plane_fit(line).found);
  const Points3<S> nan = Points3<S>::Constant(3, 20, std::numeric_limits<S>::quiet_NaN());
  const auto r = abcm::robust_plane_fit(nan);
  CHECK_FALSE(r.found);
  CHECK(r.points == 0);
  CHECK(r.plane.normal.allFinite());
}

TEMPLATE_TEST_CASE("the table frame of a plane puts the plane at z = 0, z along its normal",
                   "[geometry][plane]", float, double) {
  using S = TestType;
  abcm::Plane<S> p{Vec3<S>(S(0.1), S(0.2), S(0.9)), Vec3<S>(S(0), S(-0.6), S(-0.8)), S(0)};
  Eigen::Matrix<S, 3, 3> R;
  Vec3<S> t;
  abcm::table_frame_from_plane(p, R, t);
  CHECK((R * R.transpose() - Eigen::Matrix<S, 3, 3>::Identity()).norm() < S(1e-5));
  CHECK(R.determinant() > S(0.999));
  CHECK((R * p.point + t).norm() < S(1e-5));
  const Vec3<S> q = p.point + S(0.3) * p.normal.unitOrthogonal() + S(0.05) * p.normal;
  CHECK(double((R * q + t).z()) == Approx(0.05).margin(1e-5));
}
