// SPDX-License-Identifier: BSD-3-Clause
// widest_point(): the point of an opening farthest from its rim, in its best-fit plane.
#include <abcm/abcm.hpp>
#include <catch2/catch.hpp>
#include <cmath>
#include <limits>
#include <vector>

using abcm::Index;
using abcm::Points3;
using abcm::Vec3;

namespace {

// the closed polyline through `corners`, each edge cut into `per_edge` pieces
Points3<double> polyline(const std::vector<Vec3<double>>& corners, int per_edge) {
  const Index n = Index(corners.size());
  Points3<double> P(3, n * per_edge);
  for (Index c = 0; c < n; ++c)
    for (int k = 0; k < per_edge; ++k)
      P.col(c * per_edge + k) =
          corners[std::size_t(c)] +
          (corners[std::size_t((c + 1) % n)] - corners[std::size_t(c)]) * (double(k) / per_edge);
  return P;
}

}  // namespace

TEST_CASE("widest_point: the centre of a rectangle, and the incentre of a tilted triangle",
          "[geometry]") {
  // a 0.1 x 0.1 square in the x-z plane: the widest point is its centre, 5 cm from the rim
  const auto square = polyline({{0, 0, 0}, {0.1, 0, 0}, {0.1, 0, 0.1}, {0, 0, 0.1}}, 8);
  const auto q = abcm::widest_point(square);
  CHECK(q.clearance == Approx(0.05).margin(1e-4));
  CHECK((q.point - Vec3<double>(0.05, 0, 0.05)).norm() < 1e-3);
  // a 0.2 x 0.1 rectangle: any point of its middle line's inner part is as wide
  const auto rect = polyline({{0, 0, 0}, {0.2, 0, 0}, {0.2, 0, 0.1}, {0, 0, 0.1}}, 8);
  const auto r = abcm::widest_point(rect);
  CHECK(r.clearance == Approx(0.05).margin(1e-4));
  CHECK(r.point.z() == Approx(0.05).margin(1e-3));
  CHECK(r.point.x() >= 0.05 - 1e-3);
  CHECK(r.point.x() <= 0.15 + 1e-3);
  CHECK(std::abs(r.point.y()) < 1e-9);

  // a lifted opening: a tent over a flat base (half its points on the base), turned in space;
  // its widest point is the triangle's incentre, radius 2 A / perimeter, well above the mean
  const Vec3<double> a(-0.15, 0, 0), b(0.15, 0, 0), c(0, 0, 0.2);
  const Eigen::Matrix3d R =
      Eigen::AngleAxisd(0.7, Vec3<double>(1, 2, 3).normalized()).toRotationMatrix();
  Points3<double> tent(3, 32);
  for (int k = 0; k < 16; ++k)
    tent.col(k) = a + (b - a) * (k / 16.0);  // the base
  for (int k = 0; k < 8; ++k)
    tent.col(16 + k) = b + (c - b) * (k / 8.0);
  for (int k = 0; k < 8; ++k)
    tent.col(24 + k) = c + (a - c) * (k / 8.0);
  const Points3<double> turned = R * tent;
  const double la = (c - b).norm(), lb = (a - c).norm(), lc = (b - a).norm();
  const Vec3<double> incentre = (la * a + lb * b + lc * c) / (la + lb + lc);
  const double inradius = 0.5 * 0.3 * 0.2 * 2.0 / (la + lb + lc);
  const auto w = abcm::widest_point(turned);
  CHECK(w.clearance == Approx(inradius).epsilon(1e-3));
  CHECK((w.point - R * incentre).norm() < 1e-3);
  CHECK((R.transpose() * abcm::mean_point(turned)).z() < incentre.z() - 0.02);
}

TEST_CASE("widest_point: nothing inside gives the mean point, clearance 0, never NaN",
          "[geometry]") {
  // a flat two-layer opening with both layers on one line
  const auto flat = polyline({{0, 0, 0}, {0.3, 0, 0}}, 10);
  const auto f = abcm::widest_point(flat);
  CHECK(f.clearance == 0.0);
  CHECK((f.point - abcm::mean_point(flat)).norm() < 1e-12);
  // coincident points, too few points, a non-finite point
  const auto same = abcm::widest_point(Points3<double>(Points3<double>::Ones(3, 5)));
  CHECK(same.clearance == 0.0);
  CHECK(same.point.allFinite());
  CHECK(abcm::widest_point(Points3<double>(Points3<double>::Zero(3, 2))).clearance == 0.0);
  Points3<double> bad = polyline({{0, 0, 0}, {0.2, 0, 0}, {0.1, 0.2, 0}}, 4);
  bad(1, 3) = std::numeric_limits<double>::quiet_NaN();
  const auto nb = abcm::widest_point(bad);
  CHECK(nb.clearance == 0.0);
  CHECK(nb.point.allFinite());
}
