// SPDX-License-Identifier: BSD-3-Clause
/// @file dress_trial.hpp
/// @brief One closed-loop dressing trial (Sec. VIII-C) in the simulation: two PA-10 arms
/// act on a sim::DressingWorld. The left gripper, at the pose its forward kinematics gives,
/// grasps where the grasp heuristic chose on the perceived model and lifts along an IK-planned
/// line; the opening monitor watches S; once open, the right arm slides the rod (a capsule in
/// the cloth solver) along the perceived dressing path. A slip releases the cloth; the
/// monitor's failure sends the robot back to grasp the cloth as it lies. The ground truth
/// (sim::judge_dressing) says whether the rod went through the garment.
#pragma once

#include <abcm/robot.hpp>
#include <abcm/sim/dressing_world.hpp>
#include <cmath>
#include <functional>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include "track_session.hpp"

namespace abcm::cli {

/// Options of one dressing trial.
struct DressTrialOptions {
  std::string category = "pants";  ///< garment template
  std::string size = "child";      ///< child or adult
  std::uint64_t seed = 3;          ///< garment variation and placement, sensor noise
  bool slip = false;               ///< the first grasp slips
  /// Seconds after the first lift that opened the entry stopped that the cloth slips out of
  /// the gripper (a grasp that fails before then passes the slip on to the next one).
  double slip_after = 0.2;
  bool oracle = false;  ///< perception: the true model instead of the tracker
  /// Tracked perception: the tracker is told the left gripper's pose while the robot holds
  /// the cloth (its forward kinematics; Garment::grasp_near(),
  /// TrackerSettings::grasp_trust_length).
  bool tracker_knows_grasp = true;
  double bend_compliance = 2e-4;  ///< cloth stiffness (ClothSettings::bend_compliance)
  double rod_radius = 0.025;      ///< m
  double rod_speed = 0.30;        ///< m/s along the path
  /// The lift, scaled by the perceived entry opening's arc length L when the grasp is planned:
  /// straight up to `lift_height` x L above the grasp point, the wrist rolling the grasped rim
  /// up and back over the garment by `lift_roll` (rad, about the axis across the opening) over
  /// the first `roll_height` x L, run at `lift_speed` and stopped as soon as the monitor
  /// reports the entry open. The rolled rim faces the rod: the waist opens wider than with the
  /// fingers kept level (docs/robot.md).
  double lift_height = 0.45;
  double roll_height = 0.25;      ///< of L (see lift_height)
  double lift_roll = 1.6;         ///< rad (see lift_height)
  double lift_speed = 0.10;       ///< m/s of the gripper
  double grasp_depth = 0.0;       ///< m: the grasp region starts this far behind the entry centre
  double approach_length = 0.08;  ///< m the rod tip starts in front of the entry opening
  double exit_length = 0.08;      ///< m the rod tip goes on past the target opening
  double drag_bound = 0.03;       ///< m: the ground truth's bound on garment displacement
  double max_time = 25.0;         ///< s of simulated time
  int max_grasps = 3;             ///< grasps before the task aborts
  /// s the robot waits after letting go before it plans the next grasp (the cloth falls back
  /// onto the table; planned at once, the grasp went for cloth still in the air)
  double settle_time = 1.0;
  /// A lift the monitor failed while the gripper still holds the cloth (no slip: the entry did
  /// not open, or closed again) is run back down before the gripper opens, so the next grasp
  /// finds the garment lying as before instead of dropped and crumpled.
  bool lower_before_release = true;
  /// Render the gripper and the rod into the camera images. Off by default: the tracker as
  /// it is now loses a lifted opening hidden under the gripper (as `abcm track` without the
  /// hand); the robot's own pixels are masked for the tracker and the grasp heuristic.
  bool render_robot = false;
  /// Tracked perception: after a failed grasp, once the cloth has settled, the model restarts
  /// from the one the robot perceived of the garment lying on the table before that grasp
  /// (the cloth falls back near where it lay; the model that followed it down is unreliable:
  /// a rim rolled over the garment by the lift stays there in the model), and is tracked for
  /// `restore_track_time` s before the next grasp is planned.
  bool restore_after_failure = true;
  double restore_track_time = 0.3;  ///< s (see restore_after_failure)
  /// The camera is set up to see the entry opening and up to this height (m) above the table
  /// (detail::camera_seeing): the lift happens in view.
  double camera_headroom = 0.25;
  bool verbose = false;  ///< a line per frame on stdout
};

/// What the pictures of a trial show at one moment (table frame).
struct DressSnapshot {
  std::string label;                         ///< grasp, lift, insert, done
  double time = 0;                           ///< s
  Points3<double> cloth;                     ///< cloth particles
  std::vector<Points3<double>> true_loops;   ///< true openings
  std::vector<Points3<double>> model_loops;  ///< perceived openings
  Points3<double> left_arm, right_arm;       ///< joint origins, base to tool
  Vec3<double> rod_tip = Vec3<double>::Zero(), rod_end = Vec3<double>::Zero();  ///< the rod
  Points3<double> path;      ///< planned rod tip waypoints (empty before)
  Points3<double> tip_path;  ///< the rod tip's path so far
};

/// The result of one trial.
struct DressTrialResult {
  bool success = false;                        ///< by the ground truth
  std::string failure;                         ///< empty on success
  int grasps = 0;                              ///< grasps that closed on cloth
  int empty_grasps = 0;                        ///< grasps that closed on nothing
  int slips = 0;                               ///< slips injected
  int slips_detected = 0;                      ///< of them, detected by the monitor
  std::vector<double> slip_detection_delay_s;  ///< per detected slip
  double insert_true_s = std::numeric_limits<double>::quiet_NaN();   ///< true S at insertion
  double insert_model_s = std::numeric_limits<double>::quiet_NaN();  ///< perceived S then
  /// the lowest true S at the start of any insertion (a slip makes a second one; NaN: none)
  double insert_true_s_min = std::numeric_limits<double>::quiet_NaN();
  int insertions = 0;  ///< insertions started
  long contacts = 0;   ///< rod-cloth contacts (particle-steps) while inserting
  double drag = 0;     ///< garment displacement by the rod, m (0 without an insertion)
  long entry_linking = 0, target_linking = 0;  ///< of the tip path with the true loops
  double sim_time = 0;                         ///< s simulated
  std::vector<double> time, s_model, s_true;   ///< S of b_0 per frame (Fig. 8)
  std::vector<int> phase;                      ///< DressingPhase per frame
  std::vector<DressSnapshot> snapshots;        ///< grasp, lift, insert, done
  /// the robot's world from the table frame (x away from the robot, z up)
  Eigen::Matrix4d world_from_table = Eigen::Matrix4d::Identity();
};

namespace detail {

using Iso = robot::SerialChain<double>::Isometry;

/// A joint-space motion through IK waypoints, executed at a constant Cartesian speed.
struct ArmMotion {
  std::vector<VecX<double>> q;  ///< joint waypoints
  double step = 0.01;           ///< Cartesian distance between waypoints, m
  double progress = 0;          ///< in waypoints
  bool reached = true;          ///< every waypoint converged
  bool done() const { return q.empty() || progress >= double(q.size() - 1); }
  /// Joints at the current progress (linear in joint space between waypoints).
  VecX<double> at() const {
    const double p = std::min(progress, double(q.size() - 1));
    const std::size_t i = std::size_t(std::floor(p));
    if (i + 1 >= q.size()) return q.back();
    const double f = p - double(i);
    return (1 - f) * q[i] + f * q[i + 1];
  }
  void advance(double speed, double dt) {
    if (!q.empty()) progress = std::min(double(q.size() - 1), progress + speed * dt / step);
  }
};

/// Straight tool line from `from` to `to` (world), IK every `step` from `q0`.
inline ArmMotion plan_line(const robot::SerialChain<double>& arm, const Iso& from, const Iso& to,
                           const VecX<double>& q0, robot::IkMode mode, double step = 0.01) {
  ArmMotion m;
  m.step = step;
  const double len = (to.translation() - from.translation()).norm();
  const int pieces = std::max(1, int(std::ceil(len / step)));
  m.step = std::max(len / pieces, 1e-6);
  const Eigen::Quaterniond qa(from.linear()), qb(to.linear());
  VecX<double> q = q0;
  m.q.push_back(q0);
  for (int k = 1; k <= pieces; ++k) {
    const double f = double(k) / pieces;
    robot::IkTarget<double> t;
    t.mode = mode;
    t.position = from.translation() + f * (to.translation() - from.translation());
    t.rotation = qa.slerp(f, qb).toRotationMatrix();
    t.axis = t.rotation.col(2);
    const auto r = robot::solve_ik(arm, t, q);
    q = r.q;
    m.reached = m.reached && r.converged;
    m.q.push_back(q);
  }
  return m;
}

/// @brief The lift (world frame): from the grasp pose `from` straight up by `height`, the
/// gripper turning about its y axis (across the opening: approach x closing axis) by `roll`
/// over the first `roll_height` of it, so that the grasped rim is rolled up and back over the
/// garment (its front faces away from the garment, towards the rod); then on up with that
/// orientation. IK every 1 cm from `q0`.
inline ArmMotion plan_lift(const robot::SerialChain<double>& arm, const Iso& from,
                           const VecX<double>& q0, double height, double roll_height, double roll) {
  roll_height = std::min(std::max(roll_height, 0.0), height);
  Iso rolled = from;
  rolled.translation() += Vec3<double>(0, 0, roll_height);
  // a negative angle about y = approach x closing axis lifts the side of the fingers that
  // faces the opening (-closing axis) and lowers the side behind it
  rolled.linear() =
      Eigen::AngleAxisd(-roll, from.linear().col(1)).toRotationMatrix() * from.linear();
  ArmMotion m = plan_line(arm, from, rolled, q0, robot::IkMode::Pose);
  if (height > roll_height + 1e-6) {
    Iso top = rolled;
    top.translation() += Vec3<double>(0, 0, height - roll_height);
    const ArmMotion rest = plan_line(arm, rolled, top, m.q.back(), robot::IkMode::Pose);
    // same spacing (1 cm) in both pieces: the motion runs at one Cartesian speed
    m.q.insert(m.q.end(), rest.q.begin() + 1, rest.q.end());
    m.reached = m.reached && rest.reached;
  }
  return m;
}

/// @brief The rod tip's path (table frame): `approach` in front of the entry opening, along
/// the dressing `path` every 1 cm and `exit` on past its end, the rod's axis at least
/// `rod_radius` + 1 mm above the table (its lower side just above it: the tapered tip slides
/// between the layers of a garment lying flat).
inline std::vector<robot::RodWaypoint<double>> rod_path(const DressingPath<double>& path,
                                                        double approach, double exit,
                                                        double rod_radius) {
  auto wp = robot::rod_waypoints(path, 0.01, approach);
  const Vec3<double> a = wp.back().axis;
  const Vec3<double> end = wp.back().tip;
  for (int k = 1; k <= int(std::ceil(exit / 0.01)); ++k)
    wp.push_back({Vec3<double>(end + 0.01 * k * a), a});
  for (auto& w : wp)
    w.tip.z() = std::max(w.tip.z(), rod_radius + 0.001);
  return wp;
}

/// @brief Where the robot stands (the table's pose in the robot's world): the dressing
/// `path` laid out in front of the rod arm (robot::table_pose_for_path), the entry opening
/// 0.65 m in front of the arms' bases and, when the rod arm cannot follow the whole rod path
/// from there (an adult's pant leg is longer than the arm's reach along it), moved towards
/// the robot in 5 cm steps (down to 0.15 m in front of the bases) until it can: the first
/// placement from which the IK follows every waypoint within 2 mm and 0.02 rad, else the one
/// with the smallest worst tip error.
inline Iso robot_placement(const robot::SerialChain<double>& rod_arm,
                           const DressingPath<double>& path, double approach, double exit) {
  const auto tips = rod_path(path, approach, exit, 0.0);
  Iso best = robot::table_pose_for_path(path);
  double best_error = std::numeric_limits<double>::infinity();
  VecX<double> q0(7);
  q0 << 0, 0.6, 0, 1.2, 0, 0.8, 0;
  for (int k = 0; k <= 10; ++k) {
    const Iso T = robot::table_pose_for_path(path, Vec3<double>(0.10 - 0.05 * k, 0.0, 0.25));
    std::vector<robot::RodWaypoint<double>> wp;
    for (const auto& w : tips)
      wp.push_back({Vec3<double>(T * w.tip), T.linear() * w.axis});
    const auto plan = robot::plan_rod_motion(rod_arm, wp, q0);
    if (plan.max_position_error < 0.002 && plan.max_axis_error < 0.02) return T;
    if (plan.max_position_error < best_error) {
      best_error = plan.max_position_error;
      best = T;
    }
  }
  return best;
}

/// @brief The sensor set up to see the work: the box `lo`..`hi` (table frame; the entry
/// opening and the space its lift needs) must project at least 10 pixels inside the image.
/// `cam` is kept when it does; else it is moved, its orientation kept, toward the box's centre
/// along the table in 2 cm steps (up to 0.6 m: the view keeps its resolution), and if that is
/// not enough it is also moved back along its line of sight in 5 % steps (up to twice as far).
/// An adult's pants (1 m long) do not fit the view of the default overhead Kinect 0.9 m above
/// the table, and their lifted waist left it.
inline sim::Camera<double> camera_seeing(const sim::Camera<double>& cam, const Vec3<double>& lo,
                                         const Vec3<double>& hi) {
  const auto& K = cam.intrinsics;
  const auto sees = [&](const sim::Camera<double>& c) {
    for (int corner = 0; corner < 8; ++corner) {
      const Vec3<double> p(corner & 1 ? hi.x() : lo.x(), corner & 2 ? hi.y() : lo.y(),
                           corner & 4 ? hi.z() : lo.z());
      const auto uv = c.project(c.to_camera(p));
      if (!(uv.allFinite() && uv.x() >= 10 && uv.x() <= K.width - 11 && uv.y() >= 10 &&
            uv.y() <= K.height - 11))
        return false;
    }
    return true;
  };
  if (sees(cam)) return cam;
  Vec3<double> toward = 0.5 * (lo + hi) - cam.translation;
  toward.z() = 0;
  if (toward.norm() > 1e-9) toward.normalize();
  for (int back = 0; back <= 20; ++back)
    for (int shift = 0; shift <= 30; ++shift) {
      sim::Camera<double> c = cam;
      c.translation = (1.0 + 0.05 * back) * cam.translation + 0.02 * shift * toward;
      if (sees(c)) return c;
    }
  return cam;
}

/// Joint origins of `arm` at `q`, base to tool centre point (world).
inline Points3<double> joint_origins(const robot::SerialChain<double>& arm, const VecX<double>& q) {
  Points3<double> p(3, arm.dof() + 2);
  Iso T = arm.base();
  p.col(0) = T.translation();
  for (Index i = 0; i < arm.dof(); ++i) {
    std::vector<robot::DhJoint<double>> js(arm.joints().begin(), arm.joints().begin() + i + 1);
    const robot::SerialChain<double> sub(js, arm.base());
    p.col(i + 1) = sub.forward(q.head(i + 1)).translation();
  }
  p.col(arm.dof() + 1) = arm.forward(q).translation();
  return p;
}

}  // namespace detail

/// @brief Runs one closed-loop dressing trial (see the file comment).
inline DressTrialResult run_dress_trial(const DressTrialOptions& opt) {
  using detail::Iso;
  using robot::DressingPhase;
  DressTrialResult res;
  sim::ScenarioOptions<double> so;
  so.size = opt.size;
  so.show_hand = false;
  so.cloth.bend_compliance = opt.bend_compliance;
  sim::DressingWorldSettings<double> ws;
  ws.rod_radius = opt.rod_radius;
  ws.render_robot = opt.render_robot;
  {  // the sensor sees the garment and its lifted entry (camera_seeing)
    const auto truth = sim::DressingWorld<double>(opt.category, opt.seed, so, ws).ground_truth();
    std::size_t e = 0;
    while (e + 1 < truth.openings.size() && !truth.openings[e].entry)
      ++e;
    const auto& loop = truth.openings.at(e).loop_table;
    Vec3<double> lo = loop.rowwise().minCoeff().array() - 0.05, hi = loop.rowwise().maxCoeff();
    hi.head<2>().array() += 0.05;
    lo.z() = 0;
    hi.z() = std::max(hi.z(), opt.camera_headroom);
    so.camera = detail::camera_seeing(so.camera, lo, hi);
  }
  sim::DressingWorld<double> world(opt.category, opt.seed, so, ws);
  const auto& cam = world.scenario().camera();
  const double dt = 1.0 / so.frame_rate;
  sim::Frame<double> frame;
  world.render(frame);

  // Perception, in one place: the model of the garment from the current frame.
  auto garment = garment_from_truth(frame.truth, garment_parameters("constrained"), 32);
  // The robot's grasp: its pose is known, the fingers close behind the rim, and the layer
  // under the lifted one lies on the table (measured in docs/robot.md).
  auto track_settings = tracker_settings(cam);
  track_settings.grasp_trust_length = 0.05;
  track_settings.table_contact = 0.005;
  // a slip shows as held points the camera sees through: the tracker lets go after 3 frames
  track_settings.empty_grasp_frames = 3;
  perception::Tracker<double> tracker(track_settings);
  const GraspSettings<double> robot_grasp = grasp_from_above();
  std::vector<std::uint8_t> mask;  // the robot's own pixels (self-filter)
  // the tracker found the robot's grasp empty (the cloth slipped out): not grasped again in
  // the model until the gripper has opened and closed again
  bool grasp_empty = false;
  // `gripper`: the left gripper's pose (table frame) while the robot holds the cloth, else null
  auto perceive = [&](const RigidMotion<double>* gripper) {
    hand_mask(frame, mask);
    if (opt.oracle) {
      garment = garment_from_truth(frame.truth, garment_parameters("constrained"), 32);
      return;
    }
    if (!opt.tracker_knows_grasp) gripper = nullptr;
    if (!gripper) grasp_empty = false;
    if (gripper && !garment.holds(0) && !grasp_empty)
      garment.grasp_near(0, gripper->translation, *gripper, robot_grasp);
    if (!gripper && garment.holds(0)) garment.release(0);
    if (gripper && garment.holds(0)) garment.set_grasp_pose(0, *gripper);
    const auto cloud = perception::OrganizedCloud<double>::from_packed(
        frame.cloud.xyz, frame.cloud.width, frame.cloud.height);
    const auto& diag = tracker.track(garment, cloud, mask.data());
    for (int id : diag.released_grasps)
      grasp_empty = grasp_empty || id == 0;
  };
  auto at_rest = garment;  // the model of the garment lying before the last grasp
  double restore_at = std::numeric_limits<double>::infinity();  // restore_after_failure
  const Index entry = garment.entry_index();
  Index target = garment.find_opening("left_leg");
  if (target < 0) target = garment.target_indices().front();

  // The robot stands at the entry side of the table: the table pose in the robot's world
  // from the first perceived dressing path (the robot positions itself once per garment).
  auto arms = robot::DualArm<double>::side_by_side();
  Iso gripper_tool = Iso::Identity();
  gripper_tool.translation() = Vec3<double>(0, 0, 0.10);
  arms.left.set_tool(gripper_tool);
  const Iso world_table = detail::robot_placement(arms.right, dressing_path(garment, target),
                                                  opt.approach_length, opt.exit_length);
  const Iso table_world = world_table.inverse();
  res.world_from_table = world_table.matrix();
  auto to_table = [&](const Iso& T) { return Iso(table_world * T); };

  // Home poses: the gripper 25 cm above the entry opening, pointing down; the rod 20 cm
  // above and 15 cm before the entry, along the first path direction.
  const Vec3<double> entry_w = world_table * garment.opening_center(entry);
  Iso g_home = Iso::Identity();
  g_home.linear() << 1, 0, 0, 0, -1, 0, 0, 0, -1;  // tool z down
  g_home.translation() = entry_w + Vec3<double>(0.08, 0.0, 0.25);
  VecX<double> q_left = VecX<double>::Zero(7), q_right = VecX<double>::Zero(7);
  {
    robot::IkTarget<double> t;
    t.position = g_home.translation();
    t.rotation = g_home.linear();
    VecX<double> q0 = VecX<double>::Zero(7);
    q0 << 0.4, 0.6, 0, 1.4, 0, 1.1, 0;
    q_left = robot::solve_ik(arms.left, t, q0).q;
    robot::IkTarget<double> r;
    r.mode = robot::IkMode::PositionAndAxis;
    r.position = entry_w + Vec3<double>(-0.15, 0.0, 0.20);
    r.axis = Vec3<double>(1, 0, -0.3).normalized();
    q0 << 0, 0.6, 0, 1.2, 0, 0.8, 0;
    q_right = robot::solve_ik(arms.right, r, q0).q;
  }
  detail::ArmMotion left_motion, rod_motion;
  std::vector<robot::RodWaypoint<double>> rod_path;  // table frame

  robot::OpeningMonitorSettings<double> ms;
  ms.peak_drop = 0.15;
  ms.open_timeout_frames = int(4.0 / dt);  // a lift that does not open the entry fails too
  robot::DressingTask<double> task(opt.max_grasps, ms);
  bool holding = false;          // what the robot believes: its gripper closed on cloth
  bool lowering = false;         // putting the garment back down before letting go
  bool slip_pending = opt.slip;  // the first grasp that opens the entry will slip
  double slip_time = std::numeric_limits<double>::infinity();
  bool lifting = false;  // the lift runs until the entry is open
  // after letting go, the next grasp is planned once the cloth has fallen back on the table
  double settle_until = 0;
  double last_slip = std::numeric_limits<double>::quiet_NaN();
  bool rod_out = false;  // retracting the rod
  bool inserted = false, insert_pictured = false, want_insert = false;
  Iso grasp_w = Iso::Identity();
  double lift_scale = 0;  // the perceived entry opening's arc length when the grasp was planned
  enum class GripStep { Plan, Approach, Descend, Lift } grip = GripStep::Plan;

  auto snapshot = [&](const std::string& label) {
    DressSnapshot s;
    s.label = label;
    s.time = frame.time;
    s.cloth = world.cloth().positions();
    for (const auto& o : frame.truth.openings)
      s.true_loops.push_back(o.loop_table);
    for (Index k = 0; k < garment.opening_count(); ++k)
      s.model_loops.push_back(garment.opening_points(k));
    auto to_t = [&](const Points3<double>& p) {
      return Points3<double>((table_world.linear() * p).colwise() + table_world.translation());
    };
    s.left_arm = to_t(detail::joint_origins(arms.left, q_left));
    s.right_arm = to_t(detail::joint_origins(arms.right, q_right));
    s.rod_tip = world.rod_tip();
    s.rod_end = world.rod_tip() - ws.rod_length * world.rod_axis();
    s.path.resize(3, Index(rod_path.size()));
    for (std::size_t i = 0; i < rod_path.size(); ++i)
      s.path.col(Index(i)) = rod_path[i].tip;
    s.tip_path = world.tip_path();
    // the latest of each: a second grasp replaces the first one's picture
    for (auto it = res.snapshots.begin(); it != res.snapshots.end(); ++it)
      if (it->label == label) {
        res.snapshots.erase(it);
        break;
      }
    res.snapshots.push_back(std::move(s));
  };

  const int max_frames = int(std::ceil(opt.max_time / dt));
  DressingPhase phase = task.phase();
  for (int f = 1; f <= max_frames; ++f) {
    // 1. the arms where their joints put them (forward kinematics), in the table frame
    const Iso g_t = to_table(arms.left.forward(q_left));
    world.move_gripper(g_t.translation(), g_t.linear());
    const Iso r_t = to_table(arms.right.forward(q_right));
    world.set_rod(r_t.translation(), r_t.linear().col(2));
    // 2. a slip lets the cloth go
    if (slip_pending && world.holding() && frame.time + dt >= slip_time) {
      world.open_gripper();
      slip_pending = false;
      ++res.slips;
      last_slip = frame.time + dt;
    }
    // 3. simulate, sense, perceive
    world.advance();
    world.render(frame);
    const RigidMotion<double> gripper{g_t.linear(), g_t.translation()};
    perceive(holding ? &gripper : nullptr);
    const double s = relative_opening_size(garment.opening_points(entry));
    const double s_true = frame.truth.openings[std::size_t(entry)].opening_size;
    res.time.push_back(frame.time);
    res.s_model.push_back(s);
    res.s_true.push_back(s_true);
    // 4. decide
    robot::DressingObservation<double> obs;
    obs.grasped = holding && !lowering && !grasp_empty;
    obs.opening_size = s;
    obs.rod_at_target = inserted && !rod_out && rod_motion.done();
    const DressingPhase before = phase;
    phase = task.update(obs);
    res.phase.push_back(int(phase));
    if (opt.verbose)
      std::printf(
          "t %5.2f  %-7s  S model %.3f  truth %.3f  rod front %6.3f %6.3f %6.3f  "
          "contacts %ld  drag %.3f%s\n",
          frame.time, robot::dressing_phase_name(phase), s, s_true, world.rod_front().x(),
          world.rod_front().y(), world.rod_front().z(), world.cloth().contact_count(), world.drag(),
          world.holding() ? "  held" : "");
    if (before != phase && phase == DressingPhase::Grasp) {
      // the monitor saw the grasp fail: let go, pull the rod back, grasp again
      if (last_slip == last_slip) {
        ++res.slips_detected;
        res.slip_detection_delay_s.push_back(frame.time - last_slip);
        last_slip = std::numeric_limits<double>::quiet_NaN();
      }
      lowering = opt.lower_before_release && world.holding() && left_motion.progress > 0;
      if (!lowering) {
        world.open_gripper();
        holding = false;
      }
      lifting = false;
      settle_until = frame.time + opt.settle_time;
      if (opt.restore_after_failure && !opt.oracle && !lowering) {  // lowering: once it is down
        restore_at = settle_until;
        settle_until = restore_at + opt.restore_track_time;
      }
      slip_time = std::numeric_limits<double>::infinity();  // a slip not yet due: next grasp
      grip = GripStep::Plan;
      if (inserted) {
        rod_out = true;
        world.end_insertion();
      }
    }
    if (phase == DressingPhase::Aborted) {
      res.failure = "aborted after " + std::to_string(task.grasps()) + " grasps";
      break;
    }
    if (phase == DressingPhase::Done) {
      world.end_insertion();
      snapshot("done");
      break;
    }
    // 5. act
    if (rod_out) {  // back along the rod path to its start
      rod_motion.progress =
          std::max(0.0, rod_motion.progress - opt.rod_speed * dt / rod_motion.step);
      q_right = rod_motion.at();
      if (rod_motion.progress <= 0) {
        rod_out = inserted = false;
        rod_path.clear();
        rod_motion = {};
      }
    }
    if (lowering) {  // back down along the lift, then let go
      left_motion.progress =
          std::max(0.0, left_motion.progress - opt.lift_speed * dt / left_motion.step);
      q_left = left_motion.at();
      if (left_motion.progress <= 0) {
        world.open_gripper();
        holding = lowering = false;
        settle_until = frame.time + opt.settle_time;
        if (opt.restore_after_failure && !opt.oracle) {
          restore_at = settle_until;
          settle_until = restore_at + opt.restore_track_time;
        }
      }
    }
    if (frame.time >= restore_at && !lowering) {
      garment = at_rest;
      tracker.reset();
      restore_at = std::numeric_limits<double>::infinity();
    }
    if (phase == DressingPhase::Grasp && !rod_out && !lowering && frame.time >= settle_until) {
      const Iso g_now = arms.left.forward(q_left);
      if (grip == GripStep::Plan) {
        Points3<double> pts = (cam.rotation * frame.cloud.xyz).colwise() + cam.translation;
        for (std::size_t i = 0; i < mask.size() && Index(i) < pts.cols(); ++i)
          if (mask[i]) pts.col(Index(i)).setConstant(std::numeric_limits<double>::quiet_NaN());
        const Vec3<double> inward = garment.center() - garment.opening_center(entry);
        robot::GraspRegion<double> region;  // close behind the rim: lifting it opens b_0
        region.min_depth = opt.grasp_depth;
        region.max_depth = opt.grasp_depth + 0.03;
        region.height_tolerance = 0.01;  // a garment lying flat: centred behind the rim
        const auto grasp = robot::find_grasp(pts, garment.opening_points(entry), inward,
                                             Vec3<double>::UnitZ().eval(), 0.0, region);
        if (grasp) {
          at_rest = garment;
          grasp_w = Iso::Identity();
          grasp_w.linear() = world_table.linear() * grasp->rotation();
          grasp_w.translation() = world_table * grasp->position;
          Iso pre = grasp_w;
          pre.translation() += Vec3<double>(0, 0, 0.08);
          left_motion = detail::plan_line(arms.left, g_now, pre, q_left, robot::IkMode::Pose, 0.02);
          lift_scale = arc_length(garment.opening_points(entry));
          grip = GripStep::Approach;
        }
      } else {
        left_motion.advance(grip == GripStep::Approach ? 0.5 : 0.1, dt);
        q_left = left_motion.at();
        if (left_motion.done() && grip == GripStep::Approach) {
          left_motion = detail::plan_line(arms.left, g_now, grasp_w, q_left, robot::IkMode::Pose);
          grip = GripStep::Descend;
        } else if (left_motion.done() && grip == GripStep::Descend) {
          const Iso at = to_table(arms.left.forward(q_left));
          if (world.close_gripper(at.translation(), at.linear())) {
            holding = true;
            ++res.grasps;
            snapshot("grasp");
            left_motion = detail::plan_lift(arms.left, arms.left.forward(q_left), q_left,
                                            opt.lift_height * lift_scale,
                                            opt.roll_height * lift_scale, opt.lift_roll);
            if (opt.verbose)
              std::printf("lift plan: %.3f m up (L %.3f m), roll %.2f rad, %s\n",
                          opt.lift_height * lift_scale, lift_scale, opt.lift_roll,
                          left_motion.reached ? "all reached" : "NOT all reached");
            grip = GripStep::Lift;
            lifting = true;
          } else {
            if (opt.verbose) {
              double nearest = std::numeric_limits<double>::infinity();
              const auto& x = world.cloth().positions();
              for (Index i = 0; i < x.cols(); ++i)
                nearest = std::min(nearest, (x.col(i) - at.translation()).norm());
              const Vec3<double> want = table_world * grasp_w.translation();
              std::printf(
                  "empty grasp at %.3f %.3f %.3f (planned %.3f %.3f %.3f), nearest cloth "
                  "particle %.3f m\n",
                  at.translation().x(), at.translation().y(), at.translation().z(), want.x(),
                  want.y(), want.z(), nearest);
            }
            ++res.empty_grasps;
            if (res.empty_grasps >= opt.max_grasps) {
              res.failure =
                  "the grasp closed on nothing " + std::to_string(res.empty_grasps) + " times";
              break;
            }
            grip = GripStep::Plan;
          }
        }
      }
    } else if (phase == DressingPhase::Lift && grip == GripStep::Lift && lifting) {
      left_motion.advance(opt.lift_speed, dt);
      q_left = left_motion.at();
    }
    if (phase == DressingPhase::Insert && before == DressingPhase::Lift) {
      // the entry is open: the gripper stops where it is, and the first grasp's slip is due
      lifting = false;
      want_insert = true;
      if (slip_pending) slip_time = frame.time + opt.slip_after;
    }
    if (phase != DressingPhase::Insert) want_insert = false;
    if (want_insert && !inserted && !rod_out) {
      // Step 2a, once the lift is complete: the rod path from the perceived skeleton, static
      // from now on.
      want_insert = false;
      res.insert_true_s = s_true;
      res.insert_model_s = s;
      res.insert_true_s_min =
          res.insertions++ == 0 ? s_true : std::min(res.insert_true_s_min, s_true);
      snapshot("lift");
      auto path = dressing_path(garment, target);
      start_at_widest_point(path, garment);  // the rod needs room on every side
      rod_path = detail::rod_path(path, opt.approach_length, opt.exit_length, opt.rod_radius);
      std::vector<robot::RodWaypoint<double>> wp;
      // from where the rod is to the approach point, then along the path
      const Vec3<double> now = arms.right.forward(q_right).translation();
      const Vec3<double> first = world_table * rod_path.front().tip;
      const Vec3<double> first_axis = world_table.linear() * rod_path.front().axis;
      const int lead = std::max(1, int(std::ceil((first - now).norm() / 0.01)));
      for (int k = 1; k < lead; ++k)
        wp.push_back({Vec3<double>(now + (first - now) * (double(k) / lead)), first_axis});
      for (const auto& w : rod_path)
        wp.push_back({Vec3<double>(world_table * w.tip), world_table.linear() * w.axis});
      const auto plan = robot::plan_rod_motion(arms.right, wp, q_right);
      rod_motion = {};
      rod_motion.q.push_back(q_right);
      for (const auto& q : plan.joints)
        rod_motion.q.push_back(q);
      rod_motion.step = 0.01;
      rod_motion.reached = plan.complete();
      if (opt.verbose)
        std::printf("rod plan: %zu waypoints, %s, worst tip error %.3f m, axis error %.3f rad\n",
                    wp.size(), plan.complete() ? "all reached" : "NOT all reached",
                    plan.max_position_error, plan.max_axis_error);
      inserted = true;
      insert_pictured = false;
      world.begin_insertion();
    }
    if (phase == DressingPhase::Insert && inserted && !rod_out) {
      rod_motion.advance(opt.rod_speed, dt);
      q_right = rod_motion.at();
      if (!insert_pictured && rod_motion.progress >= 0.5 * double(rod_motion.q.size())) {
        snapshot("insert");
        insert_pictured = true;
      }
    }
  }
  res.sim_time = frame.time;
  res.contacts = world.cloth().contact_count();
  res.drag = res.insert_true_s == res.insert_true_s ? world.drag() : 0.0;  // no insertion: 0
  if (phase == DressingPhase::Done) {
    const auto truth = world.ground_truth();
    const auto verdict = sim::judge_dressing(
        world.tip_path(), truth.openings[std::size_t(entry)].loop_table,
        truth.openings[std::size_t(target)].loop_table, res.drag, opt.drag_bound);
    res.success = verdict.success;
    res.failure = verdict.failure;
    res.entry_linking = verdict.entry.linking;
    res.target_linking = verdict.target.linking;
  } else if (res.failure.empty()) {
    res.failure = std::string("timeout in phase ") + robot::dressing_phase_name(phase);
  }
  return res;
}

}  // namespace abcm::cli
