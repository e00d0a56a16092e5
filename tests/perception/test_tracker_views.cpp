// SPDX-License-Identifier: BSD-3-Clause
// The tracker with several cameras, per-point visibility, the foreign mask's edges and grasps,
// on synthetic ray-cast clouds (synthetic.hpp).
#include <abcm/perception.hpp>
#include <catch2/catch.hpp>
#include <cmath>
#include <limits>
#include <vector>

#include "synthetic.hpp"

namespace ap = abcm::perception;
using abcm_test::circle;
using abcm_test::rim_garment;

namespace {

using Xyz = Eigen::Matrix<double, 3, Eigen::Dynamic>;

// The rim (inner edge of an annulus at depth c.z, 1.1 m table) as the camera at the origin sees it.
Xyz rim_scene(const Eigen::Vector3d& c) {
  return abcm_test::render({{c, Eigen::Vector3d::UnitZ(), 0.08, 0.16}}, 1.1, 640, 480)
      .cast<double>();
}

Xyz nan_scene() {
  Xyz xyz(3, 640 * 480);
  xyz.setConstant(std::numeric_limits<double>::quiet_NaN());
  return xyz;
}

}  // namespace

TEST_CASE("tracker: two cameras fuse their edges; one blind camera alone cannot follow",
          "[perception][tracker][cameras]") {
  // camera 0 sees nothing (no depth), camera 1 (same pose) sees the moving rim
  ap::TrackerSettings<double> s;
  s.more_cameras.push_back(
      ap::TrackerCamera<double>{s.intrinsics, s.camera_rotation, s.camera_translation, s.edges});
  ap::Tracker<double> both(s);
  REQUIRE(both.camera_count() == 2);
  ap::Tracker<double> blind;  // camera 0 only
  Eigen::Vector3d c(0.0, 0.0, 1.0);
  auto g2 = rim_garment(0.08, c), g1 = rim_garment(0.08, c);
  const Xyz dark = nan_scene();
  using Cloud = ap::OrganizedCloud<double>;
  const Cloud dark_cloud = Cloud::from_packed(dark, 640, 480);
  for (int f = 0; f < 12; ++f) {
    c += Eigen::Vector3d(0.005, 0.0, 0.0);
    const Xyz lit = rim_scene(c);
    const Cloud lit_cloud = Cloud::from_packed(lit, 640, 480);
    const ap::CameraFrame<Cloud> frames[2] = {{&dark_cloud, nullptr}, {&lit_cloud, nullptr}};
    const auto& d = both.track(g2, frames, 2);
    CHECK(d.cameras == 2);
    CHECK(d.openings[0].edge_points >= 100);
    blind.track(g1, dark_cloud);
  }
  const auto truth = circle(128, 0.08, c);
  CHECK(ap::boundary_error(g2.opening_points(0), truth) < 0.004);
  CHECK(ap::boundary_error(g1.opening_points(0), truth) > 0.02);  // left 6 cm behind
  // a frame count other than the camera count is a usage error
  const ap::CameraFrame<Cloud> one[1] = {{&dark_cloud, nullptr}};
  CHECK_THROWS_AS(both.track(g2, one, 1), std::invalid_argument);
  CHECK_THROWS_AS(both.track(g2, dark_cloud), std::invalid_argument);
}

TEST_CASE("tracker: each model point is visible, hidden, in free space or unknown",
          "[perception][tracker][visibility]") {
  // a disc 1 m away fills the middle of the image; the table is 1.1 m away
  const Xyz xyz =
      abcm_test::render({{Eigen::Vector3d(0, 0, 1.0), Eigen::Vector3d::UnitZ(), 0.0, 0.2}}, 1.1,
                        640, 480)
          .cast<double>();
  using Cloud = ap::OrganizedCloud<double>;
  const Cloud cloud = Cloud::from_packed(xyz, 640, 480);
  auto run = [&](double z) {
    auto g = rim_garment(0.05, Eigen::Vector3d(0, 0, z));
    ap::TrackerSettings<double> s;
    s.use_icp = s.use_voronoi = false;  // only the classification
    s.free_space_margin = 0;
    ap::Tracker<double> t(s);
    t.track(g, cloud);
    return t.visibility(0);
  };
  const auto all = [](const std::vector<ap::PointVisibility>& v, ap::PointVisibility e) {
    for (auto x : v)
      if (x != e) return false;
    return !v.empty();
  };
  CHECK(all(run(1.0), ap::PointVisibility::Visible));
  CHECK(all(run(1.05), ap::PointVisibility::Hidden));   // behind the disc
  CHECK(all(run(0.9), ap::PointVisibility::Free));      // the camera sees the disc through it
  CHECK(all(run(-1.0), ap::PointVisibility::Unknown));  // behind the camera
}

TEST_CASE("tracker: an opening mostly outside the image takes no edges (out of view)",
          "[perception][tracker][visibility]") {
  // the rim centred at x = 0.66 m, 1 m away, runs out of the image at x = 0.61 m; the model,
  // 2 cm to the left, has 38 % of its points in the image, on the cloth (Visible) and within
  // `range` of the rim's visible part
  const Xyz xyz =
      abcm_test::render({{Eigen::Vector3d(0.66, 0, 1.0), Eigen::Vector3d::UnitZ(), 0.08, 0.16}},
                        1.1, 640, 480)
          .cast<double>();
  using Cloud = ap::OrganizedCloud<double>;
  const Cloud cloud = Cloud::from_packed(xyz, 640, 480);
  auto run = [&](double fraction, ap::OpeningDiagnostics<double>& od) {
    auto g = rim_garment(0.08, Eigen::Vector3d(0.64, 0, 1.0));
    const abcm::Points3<double> before = g.opening_points(0);
    ap::TrackerSettings<double> s;
    s.min_in_view_fraction = fraction;
    ap::Tracker<double> t(s);
    for (int f = 0; f < 3; ++f)
      od = t.track(g, cloud).openings[0];
    return (g.opening_points(0) - before).colwise().norm().maxCoeff();
  };
  ap::OpeningDiagnostics<double> od;
  const double still = run(0.5, od);  // the default
  CHECK(od.out_of_view);
  CHECK(od.edge_points == 0);
  CHECK_FALSE(od.moved);
  CHECK(still < 1e-6);
  const double pulled = run(0.0, od);  // off: the edges of the visible part pull it
  CHECK_FALSE(od.out_of_view);
  CHECK(od.edge_points >= 20);
  CHECK(pulled > 0.005);
  CHECK(run(0.3, od) > 0.005);  // 38 % in view is enough for a threshold of 30 %
  ap::TrackerSettings<double> bad;
  bad.min_in_view_fraction = 1.5;
  CHECK_THROWS_AS(ap::Tracker<double>(bad), std::invalid_argument);
}

TEST_CASE("tracker: edges on the foreign mask (a hand) do not pull the model",
          "[perception][tracker][mask]") {
  const Eigen::Vector3d c(0.0, 0.0, 1.0), moved = c + Eigen::Vector3d(0.01, 0.0, 0.0);
  const Xyz xyz = rim_scene(moved);
  using Cloud = ap::OrganizedCloud<double>;
  const Cloud cloud = Cloud::from_packed(xyz, 640, 480);
  // everything the camera sees is "hand" (but nothing is in front of the rim: no occlusion)
  std::vector<std::uint8_t> mask(640 * 480, 1);
  auto g_masked = rim_garment(0.08, c), g_free = rim_garment(0.08, c);
  ap::Tracker<double> t1, t2;
  const auto& d = t1.track(g_masked, cloud, mask.data());
  CHECK_FALSE(d.openings[0].occluded);
  CHECK(d.openings[0].edge_points == 0);
  CHECK(t2.track(g_free, cloud).openings[0].edge_points >= 100);
  ap::TrackerSettings<double> s;
  s.foreign_edge_margin = -1;  // off: the mask's edges count
  ap::Tracker<double> t3(s);
  auto g3 = rim_garment(0.08, c);
  CHECK(t3.track(g3, cloud, mask.data()).openings[0].edge_points >= 100);
}

TEST_CASE("tracker: a grasped opening follows the gripper where the camera sees nothing",
          "[perception][tracker][grasp]") {
  Eigen::Vector3d c(0.0, 0.0, 1.0);
  auto g = rim_garment(0.08, c);
  const Eigen::Vector3d tool = g.opening_points(0).col(0);
  abcm::RigidMotion<double> pose{Eigen::Matrix3d::Identity(), tool};
  REQUIRE(!g.grasp_near(0, tool, pose).empty());
  ap::Tracker<double> tracker;
  const Xyz dark = nan_scene();
  const auto cloud = ap::OrganizedCloud<double>::from_packed(dark, 640, 480);
  for (int f = 0; f < 10; ++f) {
    pose.translation += Eigen::Vector3d(0.0, 0.004, -0.004);
    g.set_grasp_pose(0, pose);
    const auto& d = tracker.track(g, cloud);
    CHECK(d.openings[0].held_points >= 1);
  }
  CHECK((g.opening_points(0).col(0) - pose.translation).norm() < 1e-3);
  CHECK(g.opening_center(0).z() < c.z() - 0.005);  // the opening came along (one point held)
  CHECK(g.store().positions().allFinite());
}

TEST_CASE("tracker: nothing of the garment is left below the table (table support)",
          "[perception][tracker][table]") {
  // the camera looks down +z at a table 1.1 m away; the model was put 5 cm beyond it
  const Xyz dark = nan_scene();
  const auto cloud = ap::OrganizedCloud<double>::from_packed(dark, 640, 480);
  auto run = [&](bool support) {
    auto g = rim_garment(0.08, Eigen::Vector3d(0.0, 0.0, 1.15));
    ap::TrackerSettings<double> s;
    s.edges.use_table = true;
    s.edges.table.point = Eigen::Vector3d(0.0, 0.0, 1.1);
    s.edges.table.normal = Eigen::Vector3d::UnitZ();  // either sign: up is toward the camera
    s.table_support = support;
    ap::Tracker<double> t(s);
    t.track(g, cloud);
    return abcm::Points3<double>(g.opening_points(0));
  };
  // the support comes before the solve, which keeps the last word (here the crown, also put
  // on the table, pulls the rim back by up to 1.5 cm): the rim ends on the table, give or take
  const abcm::Points3<double> supported = run(true), unsupported = run(false);
  CHECK(supported.row(2).maxCoeff() <= 1.1 + 0.02);
  CHECK(std::abs(supported.row(2).mean() - 1.1) < 0.02);
  CHECK(unsupported.row(2).minCoeff() > 1.14);
}

TEST_CASE("tracker: near the fingers a held opening trusts its grasp over the edges",
          "[perception][tracker][grasp]") {
  // the rim the camera sees is 1 cm beside the model; a gripper holds model point 0 still
  const Eigen::Vector3d c(0.0, 0.0, 1.0);
  const Xyz xyz = rim_scene(c + Eigen::Vector3d(0.01, 0.0, 0.0));
  const auto cloud = ap::OrganizedCloud<double>::from_packed(xyz, 640, 480);
  auto run = [&](double trust, ap::OpeningDiagnostics<double>& d) {
    auto g = rim_garment(0.08, c);
    const Eigen::Vector3d tool = g.opening_points(0).col(8);  // on the rim, at +y
    REQUIRE(g.grasp_near(0, tool, {Eigen::Matrix3d::Identity(), tool}).size() == 1);
    ap::TrackerSettings<double> s;
    s.grasp_trust_length = trust;
    ap::Tracker<double> t(s);
    const abcm::Points3<double> before = g.opening_points(0);
    d = t.track(g, cloud).openings[0];
    return abcm::Points3<double>(g.opening_points(0) - before);
  };
  ap::OpeningDiagnostics<double> trusted, untrusted;
  const abcm::Points3<double> near = run(0.05, trusted), far = run(0.0, untrusted);
  CHECK_FALSE(trusted.icp_accepted);  // the grasp, not ICP, moves a held opening rigidly
  CHECK(untrusted.icp_accepted);
  // the neighbours of the held point stay; the far side (point 24, 16 cm away) follows the edges
  CHECK(near.col(9).norm() < 0.5 * near.col(24).norm());
  CHECK(near.col(24).norm() > 0.001);
  CHECK(far.col(9).norm() > near.col(9).norm());
}

TEST_CASE("tracker: edges above a rim that rests on the table do not lift it (table contact)",
          "[perception][tracker][table]") {
  // the model's rim lies on the table (1.1 m from the camera, which looks down +z); the rim
  // the camera sees is that of a layer 2 cm above it, 5 mm beside it
  const Eigen::Vector3d on_table(0.0, 0.0, 1.1);
  const Xyz xyz = rim_scene(Eigen::Vector3d(0.005, 0.0, 1.08));
  const auto cloud = ap::OrganizedCloud<double>::from_packed(xyz, 640, 480);
  auto run = [&](double contact) {
    auto g = rim_garment(0.08, on_table);
    ap::TrackerSettings<double> s;
    s.edges.use_table = true;
    s.edges.table.point = on_table;
    s.edges.table.normal = Eigen::Vector3d::UnitZ();
    s.table_contact = contact;
    // the synthetic garment's crown lies beyond the table: supported onto it, it would tilt
    // the rim through the skeleton's alignment (see the table support test above)
    s.table_support = false;
    ap::Tracker<double> t(s);
    for (int f = 0; f < 5; ++f)
      t.track(g, cloud);
    return abcm::Points3<double>(g.opening_points(0));
  };
  const abcm::Points3<double> resting = run(0.005), free = run(0.0);
  // without the contact the rim is pulled up toward the layer above; with it, only along
  // the table (toward the seen rim's centre, 5 mm in +x)
  CHECK(free.row(2).mean() < 1.1 - 0.005);
  CHECK(resting.row(2).maxCoeff() <= 1.1 + 1e-6);
  CHECK(resting.row(2).minCoeff() > 1.1 - 0.002);
  CHECK(resting.row(0).mean() > 0.001);
}

TEST_CASE("tracker: a grasp whose points the camera sees through is let go (empty grasp)",
          "[perception][tracker][grasp]") {
  // the model's rim is held 10 cm in front of the table (1.1 m from the camera, which looks
  // down +z); in `empty` the camera sees only the table there (the cloth slipped out), in
  // `holding` it sees the held rim where the model has it
  const Eigen::Vector3d held_at(0.0, 0.0, 1.0);
  const Xyz empty_xyz = abcm_test::render({}, 1.1, 640, 480).cast<double>();
  const Xyz holding_xyz = rim_scene(held_at);
  using Cloud = ap::OrganizedCloud<double>;
  const Cloud empty = Cloud::from_packed(empty_xyz, 640, 480);
  const Cloud holding = Cloud::from_packed(holding_xyz, 640, 480);
  // frames until the grasp was let go (0: never, within 8 frames)
  auto released_after = [&](const Cloud& cloud, int frames_needed) {
    auto g = rim_garment(0.08, held_at);
    const abcm::RigidMotion<double> pose{Eigen::Matrix3d::Identity(), Eigen::Vector3d::Zero()};
    REQUIRE(!g.grasp_near(7, g.opening_points(0).col(0), pose).empty());
    ap::TrackerSettings<double> s;
    s.empty_grasp_frames = frames_needed;
    ap::Tracker<double> t(s);
    for (int f = 1; f <= 8; ++f) {
      g.set_grasp_pose(7, pose);
      const auto& d = t.track(g, cloud);
      if (!d.released_grasps.empty()) {
        CHECK(d.released_grasps == std::vector<int>{7});
        CHECK_FALSE(g.holds(7));
        return f;
      }
      CHECK(g.holds(7));
    }
    return 0;
  };
  CHECK(released_after(empty, 3) == 3);
  CHECK(released_after(empty, 1) == 1);
  CHECK(released_after(empty, 0) == 0);    // off
  CHECK(released_after(holding, 3) == 0);  // the cloth is where the grasp holds it
  ap::TrackerSettings<double> bad;
  bad.empty_grasp_frames = -1;
  CHECK_THROWS_AS(ap::Tracker<double>(bad), std::invalid_argument);
}
