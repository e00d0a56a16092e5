// SPDX-License-Identifier: BSD-3-Clause
// Grasps of a Garment: points held by a gripper whose pose is given per frame
// (Garment::grasp(), grasp_near(), set_grasp_pose(), release()).
#include <abcm/abcm.hpp>
#include <catch2/catch.hpp>
#include <cmath>
#include <stdexcept>
#include <vector>

namespace {

using abcm::GarmentCategory;
using abcm::Index;
using abcm::Vec3;

template <class S>
abcm::RigidMotion<S> pose(S yaw, const Vec3<S>& t) {
  abcm::RigidMotion<S> m;
  m.rotation = Eigen::AngleAxis<S>(yaw, Vec3<S>::UnitZ()).toRotationMatrix();
  m.translation = t;
  return m;
}

// A flat waist of n = 32 points, 20 cm wide, its skeleton towards -y: the top layer at
// z = 0.004 (the first n / 2 points, x rising), the bottom layer at z = bottom(x).
template <class Bottom>
abcm::GarmentGeometry<double> flat_waist(Bottom bottom) {
  abcm::GarmentGeometry<double> geo;
  geo.category = GarmentCategory::Cap;
  const int n = 32;
  abcm::Points3<double> loop(3, n);
  for (int k = 0; k < n; ++k) {
    const double u = double(k) / double(n / 2);  // 0..2
    const double xb = 0.1 - 0.2 * (u - 1.0);
    loop.col(k) =
        k < n / 2 ? Vec3<double>(-0.1 + 0.2 * u, 0.0, 0.004) : Vec3<double>(xb, 0.0, bottom(xb));
  }
  geo.openings.push_back({"rim", loop});
  geo.entry = 0;
  geo.center = Vec3<double>(0.0, -0.2, 0.0);
  abcm::Points3<double> branch(3, 1);
  branch.col(0) = Vec3<double>(0.0, -0.1, 0.0);
  geo.branches.push_back(branch);
  return geo;
}

}  // namespace

TEMPLATE_TEST_CASE("a grasp holds the rim where the gripper takes it, and the opening follows",
                   "[garment][grasp]", float, double) {
  using S = TestType;
  auto g = abcm::make_garment<S>(GarmentCategory::Pants);
  const Index w = g.entry_index();
  const Index first = g.entry().component.first;
  const Vec3<S> grip = g.store().positions().col(first);  // a rim point of the waist
  const auto p0 = pose<S>(S(0), grip);
  abcm::GraspSettings<S> settings;
  settings.radius = S(0.012);
  const std::vector<Index> held = g.grasp_near(7, grip, p0, settings);
  REQUIRE(!held.empty());
  CHECK(g.holds(7));
  CHECK(g.held_points(7) == held);
  for (Index i : held)
    CHECK((g.store().positions().col(i) - grip).norm() <= settings.radius + S(1e-6));

  // lift the gripper 10 cm and turn it: the held points follow exactly, the waist follows
  const Vec3<S> before = g.opening_center(w);
  const auto p1 = pose<S>(S(0.3), Vec3<S>(grip + Vec3<S>(S(0), S(0), S(0.1))));
  std::vector<Vec3<S>> targets;
  for (Index i : held)
    targets.push_back(p1.rotation * (g.store().positions().col(i) - grip) + p1.translation);
  g.set_grasp_pose(7, p1);
  for (std::size_t k = 0; k < held.size(); ++k)
    CHECK((g.store().positions().col(held[k]) - targets[k]).norm() < S(1e-5));
  abcm::SolverSettings<S> ss;
  ss.iterations = 30;
  for (int f = 0; f < 10; ++f)
    g.solve(ss);
  for (std::size_t k = 0; k < held.size(); ++k)
    CHECK((g.store().positions().col(held[k]) - targets[k]).norm() < S(2e-3));
  CHECK(double(g.opening_center(w).z() - before.z()) > 0.02);
  CHECK(g.store().positions().allFinite());

  // grasps survive a rebuild of the constraints; release frees the points
  g.rebuild_constraints();
  CHECK(g.held_points(7) == held);
  g.release(7);
  CHECK(!g.holds(7));
  CHECK(g.held_points(7).empty());
  for (Index i : held)
    CHECK(!g.is_held(i));
}

TEST_CASE("a grasp beside the rim tethers the nearest rim point; one off the garment holds nothing",
          "[garment][grasp]") {
  auto g = abcm::make_garment<double>(GarmentCategory::Pants);
  const Index first = g.entry().component.first;
  const Vec3<double> rim = g.store().positions().col(first);
  // 4 cm beyond the rim, radially out from the opening's centre: rim point `first` is nearest
  const Vec3<double> out = (rim - g.opening_center(g.entry_index())).normalized();
  const Vec3<double> inside = rim + 0.04 * out;
  abcm::GraspSettings<double> s;
  const auto held = g.grasp_near(1, inside, pose(0.0, inside), s);
  REQUIRE(held.size() == 1);
  // the tethered point is the boundary point nearest to the tool point
  Index nearest = -1;
  double best = 1e9;
  for (const auto& o : g.openings())
    for (Index i = o.component.first; i < o.component.first + o.component.count; ++i)
      if ((g.store().positions().col(i) - inside).norm() < best) {
        best = (g.store().positions().col(i) - inside).norm();
        nearest = i;
      }
  CHECK(held[0] == nearest);
  CHECK(best <= 0.04 + 1e-9);
  // the gripper rises 20 cm and turns 90 degrees: the tethered point keeps its offset in the
  // gripper's frame (within the tether slack), not just its distance to the tool point
  const Vec3<double> offset = g.store().positions().col(held[0]) - inside;
  const Vec3<double> up = inside + Vec3<double>(0.0, 0.0, 0.2);
  const auto turned = pose(0.5 * double(EIGEN_PI), up);
  g.set_grasp_pose(1, turned);
  abcm::SolverSettings<double> ss;
  ss.iterations = 30;
  for (int f = 0; f < 10; ++f)
    g.solve(ss);
  const Vec3<double> want = turned.rotation * offset + up;
  CHECK((g.store().positions().col(held[0]) - want).norm() <= s.tether_slack + 2e-3);

  const Vec3<double> far(5.0, 5.0, 5.0);
  CHECK(g.grasp_near(2, far, pose(0.0, far), s).empty());
  CHECK(!g.holds(2));
}

TEST_CASE("grasps reject bad input", "[garment][grasp]") {
  auto g = abcm::make_garment<double>(GarmentCategory::Pants);
  const auto p = pose(0.0, Vec3<double>(Vec3<double>::Zero()));
  CHECK_THROWS_AS(g.grasp(0, {-1}, p), std::invalid_argument);
  CHECK_THROWS_AS(g.grasp(0, {g.store().size()}, p), std::invalid_argument);
  auto bad = p;
  bad.translation.x() = std::nan("");
  CHECK_THROWS_AS(g.grasp(0, {0}, bad), std::invalid_argument);
  CHECK_THROWS_AS(g.set_grasp_pose(0, bad), std::invalid_argument);
  abcm::GraspSettings<double> s;
  s.strength = 0;
  CHECK_THROWS_AS(g.grasp(0, {0}, p, s), std::invalid_argument);
  CHECK_THROWS_AS(g.grasp_near(0, Vec3<double>::Constant(std::nan("")), p), std::invalid_argument);
  g.set_grasp_pose(42, p);  // unknown grasp: nothing happens
  g.release(42);
  CHECK(g.store().positions().allFinite());
}

TEST_CASE("a grasp at a flat opening's rim holds one layer, not the one under it",
          "[garment][grasp]") {
  // a flat waist: two layers 4 mm apart (top z = 0.004, bottom z = 0), 20 cm wide
  const int n = 32;
  abcm::Garment<double> g(flat_waist([](double) { return 0.0; }));
  // the fingers close on the top layer in the middle; the bottom layer is 4 mm under them
  const Vec3<double> tool(0.0, 0.0, 0.006);
  const auto held = g.grasp_near(0, tool, pose(0.0, tool));
  REQUIRE(!held.empty());
  for (Index i : held)
    CHECK(g.store().positions()(2, i) > 0.002);  // only top-layer points
  // it is one contiguous run of the chain
  for (std::size_t j = 1; j < held.size(); ++j)
    CHECK((held[j] - held[j - 1] + n) % n == 1);
}

TEST_CASE("a grasp from above holds the layer facing the fingers, even where the other is nearer",
          "[garment][grasp]") {
  // a flat waist, top layer z = 0.004; the model's bottom layer (z = 0) is pushed up to
  // z = 0.007 by noise in the middle, nearer to the fingers than the top layer there
  const int n = 32;
  const auto geo = flat_waist([](double x) { return std::abs(x) < 0.03 ? 0.007 : 0.0; });
  const auto top_layer = [](const abcm::Garment<double>& g, Index i) {
    return std::abs(g.store().positions()(2, i) - 0.004) < 1e-9;
  };
  const Vec3<double> tool(0.0, 0.0, 0.009);
  abcm::GraspSettings<double> s;
  s.radius = 0.02;

  // not told where the fingers come from: the nearest layer, here the wrong one
  abcm::Garment<double> blind(geo);
  const auto nearest = blind.grasp_near(0, tool, pose(0.0, tool), s);
  REQUIRE(!nearest.empty());
  for (Index i : nearest)
    CHECK_FALSE(top_layer(blind, i));

  // from above: the top layer, one contiguous run of it
  s.facing = Vec3<double>(0.0, 0.0, 2.0);  // any length
  abcm::Garment<double> g(geo);
  const auto held = g.grasp_near(0, tool, pose(0.0, tool), s);
  REQUIRE(held.size() >= 2);
  for (Index i : held)
    CHECK(top_layer(g, i));
  for (std::size_t j = 1; j < held.size(); ++j)
    CHECK((held[j] - held[j - 1] + n) % n == 1);

  // lifted, the opening opens with its normal into the garment (towards the skeleton, -y)
  abcm::SolverSettings<double> ss;
  ss.iterations = 20;
  for (int f = 1; f <= 10; ++f) {
    const Vec3<double> up = tool + Vec3<double>(0.0, 0.0, 0.01 * f);
    g.set_grasp_pose(0, pose(0.0, up));
    g.solve(ss);
  }
  CHECK(g.opening_normal(0).y() < -0.7);
  CHECK(g.store().positions().allFinite());

  // a non-finite side is refused
  s.facing = Vec3<double>::Constant(std::nan(""));
  CHECK_THROWS_AS(g.grasp_near(1, tool, pose(0.0, tool), s), std::invalid_argument);
}
