// SPDX-License-Identifier: BSD-3-Clause
// Closed-loop dressing in the simulation: the ground-truth success test (linking of the rod
// tip's path with the true loops), the rod as a capsule in the cloth solver, the gripper
// grasping the particles between its fingers, and whole trials (dress_trial.hpp).
#include <abcm/sim/dressing_world.hpp>
#include <catch2/catch.hpp>
#include <cmath>

#include "../../examples/cli/dress_trial.hpp"

using abcm::Index;
using abcm::Points3;

namespace {

constexpr double kPi = 3.14159265358979323846;

/// A loop of radius r about centre c in the plane x = c.x (normal +x by the right hand).
Points3<double> ring(const Eigen::Vector3d& c, double r, int n = 24) {
  Points3<double> p(3, n);
  for (int k = 0; k < n; ++k) {
    const double t = 2 * kPi * k / n;
    p.col(k) = c + r * Eigen::Vector3d(0, std::cos(t), std::sin(t));
  }
  return p;
}

/// A straight path along x at height z and lateral offset y, from x0 to x1.
Points3<double> line_path(double x0, double x1, double y, double z, int n = 30) {
  Points3<double> p(3, n);
  for (int k = 0; k < n; ++k)
    p.col(k) = Eigen::Vector3d(x0 + (x1 - x0) * k / (n - 1), y, z);
  return p;
}

}  // namespace

TEST_CASE("a rod tip path through a loop links it, one beside it does not", "[robot]") {
  const auto loop = ring(Eigen::Vector3d(0.5, 0, 0.2), 0.1);
  const auto through = abcm::sim::loop_passage(line_path(0, 1, 0.02, 0.21), loop);
  CHECK(std::abs(through.linking) == 1);
  CHECK(through.residual < 1e-3);
  CHECK(through.crossings == through.linking);
  CHECK(through.passes());
  CHECK(through.first_crossing == Approx(0.5).margin(1e-9));
  const auto beside = abcm::sim::loop_passage(line_path(0, 1, 0.25, 0.2), loop);
  CHECK(beside.linking == 0);
  CHECK(beside.crossings == 0);
  CHECK_FALSE(beside.passes());
  // a path that stops inside the loop's plane region does not pass it
  const auto short_path = abcm::sim::loop_passage(line_path(0, 0.4, 0, 0.2), loop);
  CHECK_FALSE(short_path.passes());
  // going in and back out again: no net passage
  Points3<double> back(3, 60);
  back << line_path(0, 1, 0, 0.2), line_path(1, 0, 0.05, 0.2);
  CHECK(abcm::sim::loop_passage(back, loop).linking == 0);
}

TEST_CASE("the ground-truth verdict: entry, then target, and no dragging", "[robot]") {
  const auto entry = ring(Eigen::Vector3d(0.3, 0, 0.2), 0.1);
  const auto target = ring(Eigen::Vector3d(0.7, 0, 0.2), 0.06);
  const auto path = line_path(0, 1, 0, 0.2);
  const auto ok = abcm::sim::judge_dressing(path, entry, target, 0.01, 0.03);
  CHECK(ok.success);
  CHECK(ok.failure.empty());
  const auto dragged = abcm::sim::judge_dressing(path, entry, target, 0.05, 0.03);
  CHECK_FALSE(dragged.success);
  CHECK(dragged.failure == "the rod dragged the garment");
  const Points3<double> reversed = path.rowwise().reverse();
  CHECK_FALSE(abcm::sim::judge_dressing(reversed, entry, target, 0.0, 0.03).success);
  const auto missed =
      abcm::sim::judge_dressing(line_path(0, 1, 0.15, 0.2), entry, target, 0.0, 0.03);
  CHECK_FALSE(missed.success);
  CHECK(missed.failure == "the rod did not pass through the entry opening");
}

TEST_CASE("the rod is a capsule the cloth particles cannot enter; it pushes the garment",
          "[robot]") {
  abcm::sim::ScenarioOptions<double> so;
  so.make_cloud = false;
  abcm::sim::DressingWorldSettings<double> ws;
  ws.taper_pieces = 0;  // one capsule
  abcm::sim::DressingWorld<double> world("pants", 4, so, ws), twin("pants", 4, so, ws);
  Eigen::Matrix3d down;
  down << 1, 0, 0, 0, -1, 0, 0, 0, -1;
  const Points3<double> x0 = world.cloth().positions();
  const Eigen::Vector3d c(x0.row(0).mean(), x0.row(1).mean(), 0.005);
  // both garments lifted 45 cm by the middle: the cloth hangs
  for (auto* w : {&world, &twin}) {
    REQUIRE(w->close_gripper(c, down));
    for (int f = 1; f <= 45; ++f) {
      w->move_gripper(c + Eigen::Vector3d(0, 0, 0.01 * f), down);
      w->advance();
    }
  }
  const double z = 0.5 * (c.z() + 0.45);  // half way up the hanging cloth
  world.begin_insertion();
  twin.begin_insertion();
  for (int f = 0; f < 30; ++f) {  // a rod along x sweeps towards +y into the hanging cloth
    world.set_rod(Eigen::Vector3d(c.x() + 0.2, c.y() - 0.3 + 0.01 * f, z),
                  Eigen::Vector3d::UnitX());
    world.advance();
    twin.advance();
  }
  CHECK(world.cloth().contact_count() > 0);
  CHECK(twin.cloth().contact_count() == 0);
  const abcm::sim::CapsuleCollider<double> cap = world.cloth().colliders().front();
  const Points3<double>& x = world.cloth().positions();
  double inside = 0;
  for (Index i = 0; i < x.cols(); ++i) {
    Eigen::Vector3d p = x.col(i);
    inside = std::max(inside, double(cap.push_out(p)));
  }
  CHECK(inside < 1e-9);  // no particle ends a step inside the rod
  CHECK(x.allFinite());
  CHECK(world.drag() > twin.drag() + 0.01);  // the rod pushed the garment along
  CHECK(world.tip_path().cols() == 30);
}

TEST_CASE("the gripper holds the top layer between its fingers; off the cloth it holds nothing",
          "[robot]") {
  abcm::sim::ScenarioOptions<double> so;
  so.make_cloud = false;
  abcm::sim::DressingWorld<double> world("pants", 2, so);
  Eigen::Matrix3d down;
  down << 1, 0, 0, 0, -1, 0, 0, 0, -1;
  CHECK_FALSE(world.close_gripper(Eigen::Vector3d(0.6, 0.5, 0.005), down));
  CHECK_FALSE(world.holding());
  const Points3<double>& x = world.cloth().positions();
  const Eigen::Vector3d c(x.row(0).mean(), x.row(1).mean(), 0.005);
  REQUIRE(world.close_gripper(c, down));
  const auto held = world.cloth().grasped();
  REQUIRE(!held.empty());
  for (Index i : held)  // no back-panel particle (back 0.5 mm, seams 2.5 mm, front 4.5 mm)
    CHECK(x(2, i) > 0.002);
  for (int f = 0; f < 15; ++f) {
    world.move_gripper(c + Eigen::Vector3d(0, 0, 0.01 * (f + 1)), down);
    world.advance();
  }
  CHECK(world.cloth().positions()(2, held.front()) > 0.1);
  world.open_gripper();
  CHECK_FALSE(world.holding());
}

// Whole closed-loop trials judged by the ground truth, with the true model as perception
// (oracle: the robot layer, the world and the verdict, not the tracker, are under test; the
// tracked runs are measured by `abcm dress`, docs/robot.md). Child pants with a slip: the slip
// is detected within 0.5 s, the robot grasps the cloth again as it lies, lifts until the waist
// is open, and the rod goes through the true waist and then the true left leg.
TEST_CASE(
    "a dressing trial: slip detected, grasp again from the cloth as it lies, rod through "
    "the waist and the leg",
    "[robot]") {
  abcm::cli::DressTrialOptions t;
  t.seed = 3;
  t.slip = true;
  t.oracle = true;
  t.max_time = 12;
  const auto r = abcm::cli::run_dress_trial(t);
  INFO("seed " << t.seed << ", failure: " << r.failure);
  CHECK(r.success);
  CHECK(r.slips == 1);
  CHECK(r.slips_detected == 1);
  REQUIRE(r.slip_detection_delay_s.size() == 1);
  CHECK(r.slip_detection_delay_s[0] <= 0.5);
  CHECK(r.grasps == 2);
  CHECK(r.empty_grasps == 0);
  CHECK(r.insert_true_s >= 0.45);
  CHECK(r.insertions == 2);  // the slip came while the rod was going in
  CHECK(r.insert_true_s_min >= 0.45);
  CHECK(std::abs(r.entry_linking) == 1);
  CHECK(std::abs(r.target_linking) == 1);
  CHECK(r.drag <= t.drag_bound);
  CHECK(r.contacts > 0);
  CHECK(r.snapshots.size() == 4);
}

TEST_CASE("a dressing trial without a slip grasps once and reports no slip", "[robot]") {
  abcm::cli::DressTrialOptions t;
  t.seed = 5;
  t.oracle = true;
  t.max_time = 8;
  const auto r = abcm::cli::run_dress_trial(t);
  INFO("failure: " << r.failure);
  CHECK(r.success);
  CHECK(r.slips == 0);
  CHECK(r.slips_detected == 0);
  CHECK(r.grasps == 1);
}

TEST_CASE("the robot stands where the rod arm follows the whole path through adult pants",
          "[robot]") {
  using Iso = abcm::cli::detail::Iso;
  abcm::sim::ScenarioOptions<double> so;
  so.size = "adult";
  so.show_hand = false;
  so.make_cloud = false;
  const abcm::sim::DressingWorld<double> world("pants", 11, so);
  const auto garment = abcm::cli::garment_from_truth(
      world.ground_truth(), abcm::cli::garment_parameters("constrained"), 32);
  const auto path = abcm::dressing_path(garment, garment.find_opening("left_leg"));
  const auto arms = abcm::robot::DualArm<double>::side_by_side();
  const auto tips = abcm::cli::detail::rod_path(path, 0.08, 0.08, 0.025);
  REQUIRE(tips.size() > 100);  // an adult's pant leg: more than a metre of rod path
  Eigen::VectorXd q0(7);
  q0 << 0, 0.6, 0, 1.2, 0, 0.8, 0;
  auto worst_error = [&](const Iso& T) {
    std::vector<abcm::robot::RodWaypoint<double>> wp;
    for (const auto& w : tips)
      wp.push_back({T * w.tip, T.linear() * w.axis});
    return abcm::robot::plan_rod_motion(arms.right, wp, q0).max_position_error;
  };
  // from the default placement (the waist 0.65 m in front of the bases) the leg's end is out
  // of reach; the chosen placement brings the waist closer and the arm follows every waypoint
  const Iso fixed = abcm::robot::table_pose_for_path(path);
  CHECK(worst_error(fixed) > 0.1);
  const Iso placed = abcm::cli::detail::robot_placement(arms.right, path, 0.08, 0.08);
  CHECK(worst_error(placed) < 0.002);
  const Eigen::Vector3d entry = placed * Eigen::Vector3d(path.points.col(0));
  CHECK(entry.x() < 0.10);
  CHECK(entry.x() >= -0.40);
  CHECK(std::abs(entry.z() - 0.25 - path.points(2, 0)) < 1e-9);  // the table stays level
}

TEST_CASE("the lift rolls the grasped rim up and back over the garment", "[robot]") {
  using Iso = abcm::cli::detail::Iso;
  const auto arms = abcm::robot::DualArm<double>::side_by_side();
  // the gripper pointing down 0.45 m in front of the left arm's base, fingers closing along +x
  Iso grasp = Iso::Identity();
  grasp.linear() << 1, 0, 0, 0, -1, 0, 0, 0, -1;
  grasp.translation() = Eigen::Vector3d(-0.1, 0.1, 0.26);
  abcm::robot::IkTarget<double> t;
  t.position = grasp.translation();
  t.rotation = grasp.linear();
  Eigen::VectorXd q0(7);
  q0 << 0.4, 0.6, 0, 1.4, 0, 1.1, 0;
  const auto start = abcm::robot::solve_ik(arms.left, t, q0);
  REQUIRE(start.converged);
  const double height = 0.3, roll_height = 0.155, roll = 1.6;
  const auto m = abcm::cli::detail::plan_lift(arms.left, arms.left.forward(start.q), start.q,
                                              height, roll_height, roll);
  CHECK(m.reached);
  // waypoints at most 1 cm apart (one Cartesian speed): 16 while rolling, 15 above
  REQUIRE(m.q.size() == 32);
  const Iso mid = arms.left.forward(m.q[16]), end = arms.left.forward(m.q.back());
  CHECK((mid.translation() - grasp.translation() - Eigen::Vector3d(0, 0, roll_height)).norm() <
        2e-3);
  CHECK((end.translation() - grasp.translation() - Eigen::Vector3d(0, 0, height)).norm() < 2e-3);
  // rolled by `roll` about the axis across the fingers: the side of the fingers towards the
  // opening (-closing axis, -x) now points up and the fingertips out of the garment (-x)
  CHECK(std::acos(std::min(1.0, end.linear().col(2).dot(grasp.linear().col(2)))) ==
        Approx(roll).margin(0.01));
  CHECK(-end.linear().col(0).z() == Approx(std::sin(roll)).margin(0.01));
  CHECK(end.linear().col(2).x() == Approx(-std::sin(roll)).margin(0.01));
  CHECK((mid.linear() - end.linear()).norm() < 0.01);  // no more roll after roll_height
}

// The other garments and the adult size (oracle perception, a slip each): the lift scaled by
// the opening, the rolled rim and the placement for a long leg make each of them succeed.
TEST_CASE("adult pants, a leg warmer and adult shorts: slip detected, rod through both openings",
          "[robot]") {
  struct Case {
    const char* category;
    const char* size;
    std::uint64_t seed;
  };
  const Case cases[] = {
      {"pants", "adult", 11}, {"leg_warmer", "child", 12}, {"shorts", "adult", 13}};
  for (const auto& c : cases) {
    abcm::cli::DressTrialOptions t;
    t.category = c.category;
    t.size = c.size;
    t.seed = c.seed;
    t.slip = true;
    t.oracle = true;
    t.max_time = 15;
    const auto r = abcm::cli::run_dress_trial(t);
    INFO(c.category << " " << c.size << " seed " << c.seed << ", failure: " << r.failure);
    CHECK(r.success);
    CHECK(r.slips == 1);
    CHECK(r.slips_detected == 1);
    REQUIRE(r.slip_detection_delay_s.size() == 1);
    CHECK(r.slip_detection_delay_s[0] <= 0.5);
    CHECK(r.insert_true_s_min >= 0.45);
    CHECK(r.drag <= t.drag_bound);
  }
}
