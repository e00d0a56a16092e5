// SPDX-License-Identifier: BSD-3-Clause
#include <abcm/robot.hpp>
#include <catch2/catch.hpp>
#include <cmath>
#include <limits>
#include <random>

using abcm::Index;
using Iso = abcm::robot::SerialChain<double>::Isometry;

namespace {

Eigen::VectorXd random_joints(const abcm::robot::SerialChain<double>& arm, unsigned seed,
                              double fraction) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  Eigen::VectorXd q(arm.dof());
  for (Index i = 0; i < arm.dof(); ++i)
    q[i] = fraction * u(rng) * arm.upper_limits()[i];
  return q;
}

// Rotation vector of Rb * Ra^T.
Eigen::Vector3d rotation_difference(const Eigen::Matrix3d& Ra, const Eigen::Matrix3d& Rb) {
  const Eigen::AngleAxisd aa(Rb * Ra.transpose());
  return aa.axis() * aa.angle();
}

}  // namespace

TEST_CASE("PA-10 forward kinematics: straight up at zero, link lengths add up", "[robot]") {
  Iso base = Iso::Identity();
  base.translation() << 0.1, -0.2, 0.3;
  const auto arm = abcm::robot::pa10_arm<double>(base);
  REQUIRE(arm.dof() == 7);
  const Iso T = arm.forward(Eigen::VectorXd::Zero(7));
  CHECK((T.translation() - Eigen::Vector3d(0.1, -0.2, 0.3 + 0.317 + 0.45 + 0.48 + 0.07)).norm() <
        1e-12);
  // Elbow at 90 degrees: the forearm and wrist (0.48 + 0.07) swing horizontal.
  Eigen::VectorXd q = Eigen::VectorXd::Zero(7);
  q[3] = EIGEN_PI / 2;
  const Eigen::Vector3d p = arm.forward(q).translation() - base.translation();
  CHECK(std::abs(p.z() - (0.317 + 0.45)) < 1e-12);
  CHECK(std::abs(std::hypot(p.x(), p.y()) - 0.55) < 1e-12);
  CHECK_THROWS_AS(arm.forward(Eigen::VectorXd::Zero(6)), std::invalid_argument);
  Eigen::VectorXd bad = Eigen::VectorXd::Zero(7);
  bad[2] = std::numeric_limits<double>::quiet_NaN();
  CHECK_THROWS_AS(arm.forward(bad), std::invalid_argument);
}

TEST_CASE("PA-10 Jacobian matches finite differences of forward kinematics", "[robot]") {
  const auto arm = abcm::robot::pa10_arm<double>(Iso::Identity(), abcm::robot::rod_tool(0.3));
  for (unsigned seed = 1; seed <= 5; ++seed) {
    const Eigen::VectorXd q = random_joints(arm, seed, 0.8);
    const auto J = arm.jacobian(q);
    const double h = 1e-6;
    for (Index i = 0; i < 7; ++i) {
      Eigen::VectorXd qp = q, qm = q;
      qp[i] += h;
      qm[i] -= h;
      const Iso Tp = arm.forward(qp), Tm = arm.forward(qm);
      const Eigen::Vector3d dv = (Tp.translation() - Tm.translation()) / (2 * h);
      const Eigen::Vector3d dw = rotation_difference(Tm.linear(), Tp.linear()) / (2 * h);
      CHECK((J.block<3, 1>(0, i) - dv).norm() < 1e-6);
      CHECK((J.block<3, 1>(3, i) - dw).norm() < 1e-6);
    }
  }
}

TEST_CASE("damped least-squares IK reaches reachable poses within the joint limits", "[robot]") {
  const auto arm = abcm::robot::pa10_arm<double>();
  int converged = 0;
  for (unsigned seed = 10; seed < 20; ++seed) {
    const Eigen::VectorXd q_true = random_joints(arm, seed, 0.6);
    const Iso T = arm.forward(q_true);
    abcm::robot::IkTarget<double> target;
    target.position = T.translation();
    target.rotation = T.linear();
    const Eigen::VectorXd q0 = q_true + 0.2 * random_joints(arm, seed + 100, 1.0).normalized();
    const auto r = abcm::robot::solve_ik(arm, target, q0);
    CHECK(arm.within_limits(r.q));
    if (r.converged) {
      ++converged;
      const Iso R = arm.forward(r.q);
      CHECK((R.translation() - T.translation()).norm() < 2e-4);
      CHECK(rotation_difference(R.linear(), T.linear()).norm() < 2e-3);
    }
  }
  CHECK(converged >= 9);
}

TEST_CASE("IK of an unreachable target stays finite and within limits", "[robot]") {
  const auto arm = abcm::robot::pa10_arm<double>();
  abcm::robot::IkTarget<double> target;
  target.position << 3.0, 0.0, 0.5;
  target.mode = abcm::robot::IkMode::PositionAndAxis;
  target.axis = Eigen::Vector3d::UnitX();
  const auto r = abcm::robot::solve_ik(arm, target, Eigen::VectorXd::Zero(7).eval());
  CHECK_FALSE(r.converged);
  CHECK(r.q.allFinite());
  CHECK(arm.within_limits(r.q));
  CHECK(r.position_error > 1.0);
  target.axis.setZero();
  CHECK_THROWS_AS(abcm::robot::solve_ik(arm, target, Eigen::VectorXd::Zero(7).eval()),
                  std::invalid_argument);
}

TEST_CASE("opening monitor: open after confirmation, failure on a sustained drop", "[robot]") {
  abcm::robot::OpeningMonitor<double> m;
  using abcm::robot::OpeningState;
  for (double s : {0.1, 0.3, 0.55, 0.6})
    CHECK(m.update(s) == OpeningState::Closed);
  CHECK(m.update(0.62) == OpeningState::Open);  // third frame above 0.5
  CHECK(m.update(0.2) == OpeningState::Open);   // one noisy frame is not a slip
  CHECK(m.update(std::numeric_limits<double>::quiet_NaN()) == OpeningState::Open);
  CHECK(m.update(0.6) == OpeningState::Open);
  CHECK(m.update(0.3) == OpeningState::Open);
  CHECK(m.update(0.2) == OpeningState::Open);
  CHECK(m.update(0.1) == OpeningState::Failed);
  CHECK(m.peak() == Approx(0.62));
  m.reset();
  CHECK(m.state() == OpeningState::Closed);
  abcm::robot::OpeningMonitorSettings<double> s;
  s.open_timeout_frames = 4;
  abcm::robot::OpeningMonitor<double> t(s);
  for (int i = 0; i < 3; ++i)
    CHECK(t.update(0.2) == OpeningState::Closed);
  CHECK(t.update(0.2) == OpeningState::Failed);
  s.drop_threshold = 0.9;
  CHECK_THROWS_AS(abcm::robot::OpeningMonitor<double>(s), std::invalid_argument);
}

TEST_CASE("dressing task detects a slipped grasp, grasps again and completes", "[robot]") {
  using abcm::robot::DressingPhase;
  abcm::robot::DressingTask<double> task;
  abcm::robot::DressingObservation<double> obs;
  CHECK(task.update(obs) == DressingPhase::Grasp);
  obs.grasped = true;
  CHECK(task.update(obs) == DressingPhase::Lift);
  // First grasp: S rises above 0.5, then the garment slips out of the hand (Fig. 8).
  for (double s : {0.2, 0.4, 0.55, 0.6, 0.65}) {
    obs.opening_size = s;
    task.update(obs);
  }
  CHECK(task.phase() == DressingPhase::Insert);
  for (double s : {0.3, 0.15, 0.1}) {
    obs.opening_size = s;
    task.update(obs);
  }
  CHECK(task.phase() == DressingPhase::Grasp);
  CHECK(task.failures() == 1);
  // Second grasp holds; the rod reaches the leg opening.
  CHECK(task.update(obs) == DressingPhase::Lift);
  for (double s : {0.3, 0.52, 0.58, 0.6}) {
    obs.opening_size = s;
    task.update(obs);
  }
  CHECK(task.phase() == DressingPhase::Insert);
  obs.rod_at_target = true;
  CHECK(task.update(obs) == DressingPhase::Done);
  CHECK(task.grasps() == 2);
}

TEST_CASE("dressing task: a hand that no longer holds the garment fails the lift", "[robot]") {
  using abcm::robot::DressingPhase;
  abcm::robot::DressingTask<double> task;
  abcm::robot::DressingObservation<double> obs;
  obs.grasped = true;
  obs.opening_size = 0.3;
  CHECK(task.update(obs) == DressingPhase::Lift);
  CHECK(task.update(obs) == DressingPhase::Lift);
  // S still looks fine (the model holds the rim up), but the grasp is found empty
  obs.grasped = false;
  CHECK(task.update(obs) == DressingPhase::Grasp);
  CHECK(task.failures() == 1);
  // the same in Insert
  obs.grasped = true;
  CHECK(task.update(obs) == DressingPhase::Lift);
  for (double s : {0.52, 0.58, 0.6}) {
    obs.opening_size = s;
    task.update(obs);
  }
  REQUIRE(task.phase() == DressingPhase::Insert);
  obs.grasped = false;
  CHECK(task.update(obs) == DressingPhase::Grasp);
  CHECK(task.failures() == 2);
}

TEST_CASE("dressing task aborts after the allowed number of failed grasps", "[robot]") {
  using abcm::robot::DressingPhase;
  abcm::robot::OpeningMonitorSettings<double> ms;
  ms.open_timeout_frames = 5;
  abcm::robot::DressingTask<double> task(2, ms);
  abcm::robot::DressingObservation<double> obs;
  obs.grasped = true;
  obs.opening_size = 0.1;
  for (int i = 0; i < 40 && task.phase() != DressingPhase::Aborted; ++i)
    task.update(obs);
  CHECK(task.phase() == DressingPhase::Aborted);
  CHECK(task.grasps() == 2);
  CHECK(task.failures() == 2);
}

TEST_CASE("grasp heuristic picks the highest point behind the opening", "[robot]") {
  // Flat garment on the table z = 0: the waist opening along y at x = 0, the garment at x > 0.
  abcm::Points3<double> waist(3, 4);
  waist << 0, 0, 0, 0,           //
      -0.15, -0.05, 0.05, 0.15,  //
      0.005, 0.01, 0.01, 0.005;
  std::vector<Eigen::Vector3d> pts;
  for (int i = 0; i <= 40; ++i)
    for (int j = -15; j <= 15; ++j) {
      const double x = -0.05 + 0.01 * i, y = 0.01 * j;
      double z = 0.004;
      if (std::abs(x - 0.06) < 0.006 && std::abs(y - 0.02) < 0.006) z = 0.03;  // fold behind
      if (std::abs(x + 0.03) < 0.006 && std::abs(y) < 0.006) z = 0.08;         // in front
      if (std::abs(x - 0.30) < 0.006 && std::abs(y) < 0.006) z = 0.09;         // far away
      pts.emplace_back(x, y, z);
    }
  pts.emplace_back(std::numeric_limits<double>::quiet_NaN(), 0.0, 1.0);
  abcm::Points3<double> P(3, static_cast<Index>(pts.size()));
  for (std::size_t k = 0; k < pts.size(); ++k)
    P.col(static_cast<Index>(k)) = pts[k];
  const auto g =
      abcm::robot::find_grasp(P, waist, Eigen::Vector3d(1, 0, 0), Eigen::Vector3d(0, 0, 1), 0.0);
  REQUIRE(g.has_value());
  CHECK(g->height == Approx(0.03));
  CHECK(std::abs(g->position.x() - 0.06) < 0.011);
  CHECK((g->approach - Eigen::Vector3d(0, 0, -1)).norm() < 1e-12);
  CHECK((g->closing_axis - Eigen::Vector3d(1, 0, 0)).norm() < 1e-12);
  CHECK(std::abs(g->rotation().determinant() - 1.0) < 1e-12);
  // Nothing behind the opening, or an inward direction along the table normal: no grasp.
  CHECK_FALSE(abcm::robot::find_grasp(P, waist, Eigen::Vector3d(-10, 0, 0),
                                      Eigen::Vector3d(0, 0, 1), 0.0,
                                      abcm::robot::GraspRegion<double>{2.0, 3.0, 0.3})
                  .has_value());
  CHECK_FALSE(
      abcm::robot::find_grasp(P, waist, Eigen::Vector3d(0, 0, 1), Eigen::Vector3d(0, 0, 1), 0.0)
          .has_value());
}

TEST_CASE("with a height tolerance the grasp on a flat garment is centred behind the rim",
          "[robot]") {
  // a waist from (0, -0.1) to (0, 0.1), the garment at x > 0 lying flat (4 mm +- 0.5 mm of
  // noise); the highest noisy point lies 8 cm to the side
  abcm::Points3<double> waist(3, 4);
  waist << 0, 0, 0, 0, -0.1, -0.03, 0.03, 0.1, 0.004, 0.004, 0.004, 0.004;
  std::vector<Eigen::Vector3d> pts;
  for (int i = 0; i <= 20; ++i)
    for (int j = -10; j <= 10; ++j) {
      const double x = 0.005 * i, y = 0.01 * j;
      pts.emplace_back(x, y, 0.004 + 0.0005 * std::sin(37.0 * i + 11.0 * j));
    }
  pts.emplace_back(0.03, 0.08, 0.006);
  abcm::Points3<double> P(3, static_cast<Index>(pts.size()));
  for (std::size_t k = 0; k < pts.size(); ++k)
    P.col(static_cast<Index>(k)) = pts[k];
  abcm::robot::GraspRegion<double> region;
  region.min_depth = 0.0199;  // the grid row x = 0.02 inside the region
  region.max_depth = 0.05;
  region.half_width_fraction = 0.45;
  const Eigen::Vector3d inward(1, 0, 0), up(0, 0, 1);
  const auto highest = abcm::robot::find_grasp(P, waist, inward, up, 0.0, region);
  REQUIRE(highest.has_value());
  CHECK(highest->height == Approx(0.006));
  CHECK(highest->position.y() == Approx(0.08));
  region.height_tolerance = 0.003;
  const auto centred = abcm::robot::find_grasp(P, waist, inward, up, 0.0, region);
  REQUIRE(centred.has_value());
  CHECK(std::abs(centred->position.y()) < 1e-9);
  CHECK(centred->position.x() == Approx(0.02));
  // a tolerance smaller than the gap to the next highest point keeps the highest one
  region.height_tolerance = 0.001;
  const auto strict = abcm::robot::find_grasp(P, waist, inward, up, 0.0, region);
  REQUIRE(strict.has_value());
  CHECK(strict->position.y() == Approx(0.08));
}

TEST_CASE("rod waypoints follow a pant leg's dressing path and the arm can slide along it",
          "[robot]") {
  abcm::Garment<double> pants(abcm::default_garment_geometry<double>(abcm::GarmentCategory::Pants));
  const auto targets = pants.target_indices();
  REQUIRE(!targets.empty());
  const auto path = abcm::dressing_path(pants, targets.front());
  const auto wps = abcm::robot::rod_waypoints(path, 0.02, 0.08);
  REQUIRE(wps.size() >= 3);
  CHECK((wps[1].tip - path.points.col(0)).norm() < 1e-12);
  CHECK((wps.back().tip - path.points.col(path.points.cols() - 1)).norm() < 1e-12);
  for (std::size_t k = 1; k < wps.size(); ++k) {
    CHECK((wps[k].tip - wps[k - 1].tip).norm() <= 0.08 + 1e-9);
    CHECK(std::abs(wps[k].axis.norm() - 1.0) < 1e-12);
  }
  CHECK((wps.back().axis - path.end_tangent).norm() < 1e-9);
  // Lay the pants on a table 0.25 m above the arm bases, in front of the right arm and
  // 0.3 m to its side (waist towards the robot: the garment's +y becomes the world -x),
  // where the whole 0.7 m rod path lies inside the PA-10's workspace (the elbow limit of
  // 137 degrees rules out targets close to the base), and plan the rod motion.
  auto arms = abcm::robot::DualArm<double>::side_by_side();
  Eigen::Matrix3d R;
  R << 0, -1, 0, 1, 0, 0, 0, 0, 1;  // garment +y -> world -x
  const Eigen::Vector3d offset(0.42, -0.1, 0.25);
  std::vector<abcm::robot::RodWaypoint<double>> placed;
  for (const auto& w : wps)
    placed.push_back({R * w.tip + offset, R * w.axis});
  Eigen::VectorXd q0 = Eigen::VectorXd::Zero(7);
  q0[1] = 0.6;
  q0[3] = 1.2;
  q0[5] = 0.8;
  const auto plan = abcm::robot::plan_rod_motion(arms.right, placed, q0);
  INFO("max tip error " << plan.max_position_error << " m, axis error " << plan.max_axis_error);
  CHECK(plan.complete());
  CHECK(plan.max_position_error < 1e-3);
  for (std::size_t k = 0; k < plan.joints.size(); ++k) {
    CHECK(arms.right.within_limits(plan.joints[k]));
    const auto T = arms.right.forward(plan.joints[k]);
    CHECK((T.translation() - placed[k].tip).norm() < 1e-3);
    CHECK(T.linear().col(2).dot(placed[k].axis) > 0.999);
  }
  CHECK_THROWS_AS(abcm::robot::rod_waypoints(path, 0.0), std::invalid_argument);
}

TEST_CASE("a rod path laid out by table_pose_for_path is fully reachable by the rod arm",
          "[robot]") {
  abcm::Garment<double> pants(abcm::default_garment_geometry<double>(abcm::GarmentCategory::Pants));
  const Index leg = pants.find_opening("left_leg");
  REQUIRE(leg >= 0);
  const auto flat = abcm::dressing_path(pants, leg);
  // The path of the lifted waist (as in `abcm dress`): the entry raised above the table.
  auto lifted = flat;
  lifted.points(2, 0) += 0.08;
  lifted.points(2, 1) += 0.04;
  lifted.start_tangent = (lifted.points.col(1) - lifted.points.col(0)).normalized();
  const auto arms = abcm::robot::DualArm<double>::side_by_side();
  Eigen::VectorXd q0 = Eigen::VectorXd::Zero(7);
  q0[1] = 0.6;
  q0[3] = 1.2;
  q0[5] = 0.8;
  auto plan_for = [&](const abcm::DressingPath<double>& path, const Eigen::Vector3d& entry,
                      std::vector<abcm::robot::RodWaypoint<double>>& placed) {
    const Iso world = abcm::robot::table_pose_for_path(path, entry);
    // the table stays horizontal, the path start goes to the entry position
    CHECK((world.linear().col(2) - Eigen::Vector3d::UnitZ()).norm() < 1e-12);
    const Eigen::Vector3d s = world * Eigen::Vector3d(path.points.col(0));
    CHECK((s.head<2>() - entry.head<2>()).norm() < 1e-12);
    const Eigen::Vector3d e = world * Eigen::Vector3d(path.points.col(path.points.cols() - 1));
    CHECK(e.x() > s.x() + 0.3);  // the path runs away from the robot
    placed.clear();
    for (const auto& w : abcm::robot::rod_waypoints(path, 0.01, 0.08))
      placed.push_back({world * w.tip, world.linear() * w.axis});
    return abcm::robot::plan_rod_motion(arms.right, placed, q0);
  };
  const Eigen::Vector3d entry(0.10, 0.0, 0.25);  // the default placement
  const abcm::DressingPath<double>* paths[] = {&flat, &lifted};
  for (const auto* path : paths) {
    std::vector<abcm::robot::RodWaypoint<double>> placed;
    const auto plan = plan_for(*path, entry, placed);
    INFO("max tip error " << plan.max_position_error << " m, axis error " << plan.max_axis_error);
    CHECK(plan.complete());
    CHECK(plan.max_position_error < 1e-3);
    CHECK(plan.max_axis_error < 1e-2);
    for (std::size_t k = 0; k < plan.joints.size(); ++k) {
      CHECK(arms.right.within_limits(plan.joints[k]));
      const auto T = arms.right.forward(plan.joints[k]);
      CHECK((T.translation() - placed[k].tip).norm() < 1e-3);
      CHECK(T.linear().col(2).dot(placed[k].axis) > 0.999);
    }
  }
  // The former placement (waist 0.95 m in front of the bases) puts the far end of the path
  // out of the arm's reach: the IK stops short there.
  std::vector<abcm::robot::RodWaypoint<double>> placed;
  const auto far = plan_for(flat, Eigen::Vector3d(0.40, -0.1, 0.25), placed);
  CHECK_FALSE(far.complete());
  CHECK(far.max_position_error > 0.01);
  CHECK_THROWS_AS(abcm::robot::table_pose_for_path(abcm::DressingPath<double>{}),
                  std::invalid_argument);
}
