// SPDX-License-Identifier: BSD-3-Clause
/// @file cmd_dress.cpp
/// @brief `abcm dress`: the end-to-end dressing scenario of Sec. VIII-C on the built-in
/// simulation. A hand lifts the waist of a pair of pants (`dress` scenario) while the
/// tracker follows every opening; the robot layer finds the grasp point, watches the
/// relative opening size S of the waist (Eq. 26), and once S > 0.5 slides a rod held by
/// a PA-10 arm along the dressing path from the waist to the left leg. In the first
/// attempt the grasp slips (Fig. 8): the monitor detects the drop of S, the task grasps
/// again, and the second attempt completes.
#include <abcm/io/svg.hpp>
#include <abcm/robot.hpp>
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include "args.hpp"
#include "command.hpp"
#include "track_session.hpp"

namespace {

using abcm::Index;
using Iso = abcm::robot::SerialChain<double>::Isometry;

struct DressOptions {
  std::uint64_t seed = 3;
  int frames = 200;  // per attempt
  bool slip = true;  // the first grasp slips
  std::string out_dir = ".";
  double rod_speed = 0.30;  // m/s along the path
};

/// Per-attempt record for the summary and the S plot (Fig. 8).
struct AttemptRecord {
  std::vector<double> time, s_model, s_true;
  int grasp_frame = -1, open_frame = -1, failure_frame = -1, done_frame = -1;
  double grasp_distance_mm = -1;  // heuristic grasp point vs. the simulated hand's grasp
  int waypoints = 0, reached = 0;
  double max_tip_error_mm = 0;
};

/// Points of an organized camera-frame cloud in the table frame (NaN columns kept).
abcm::Points3<double> cloud_in_table(const abcm::io::PointCloud<double>& cloud,
                                     const abcm::sim::Camera<double>& cam) {
  return (cam.rotation * cloud.xyz).colwise() + cam.translation;
}

AttemptRecord run_attempt(const DressOptions& opt, bool slip,
                          abcm::robot::DressingTask<double>& task,
                          const abcm::robot::DualArm<double>& arms, int attempt) {
  AttemptRecord rec;
  abcm::sim::ScenarioOptions<double> so;
  so.show_hand = false;  // as in `abcm track`: the hand would hide the lifted waist
  so.slip = slip;
  abcm::sim::Scenario<double> scenario("pants", "dress", opt.seed, so);
  auto frame = scenario.render();
  auto garment =
      abcm::cli::garment_from_truth(frame.truth, abcm::cli::garment_parameters("constrained"), 32);
  abcm::perception::Tracker<double> tracker(abcm::cli::tracker_settings(scenario.camera()));
  const Index entry = garment.entry_index();
  const Index target = garment.find_opening("left_leg") >= 0 ? garment.find_opening("left_leg")
                                                             : garment.target_indices().front();

  // Step 1a of Fig. 7: the grasp heuristic on the first (flat) frame.
  const auto points = cloud_in_table(frame.cloud, scenario.camera());
  const Eigen::Vector3d inward = garment.center() - garment.opening_center(entry);
  const auto grasp = abcm::robot::find_grasp(points, garment.opening_points(entry), inward,
                                             Eigen::Vector3d::UnitZ().eval(), 0.0);
  if (grasp)
    std::printf("attempt %d: grasp point (%.3f, %.3f, %.3f) m, %.1f mm above the table\n", attempt,
                grasp->position.x(), grasp->position.y(), grasp->position.z(),
                1000 * grasp->height);
  else
    std::printf("attempt %d: the grasp heuristic found no point behind the waist\n", attempt);

  std::vector<abcm::robot::RodWaypoint<double>> waypoints;
  abcm::robot::RodPlan<double> plan;
  double rod_progress = 0;  // waypoints travelled
  const double waypoint_step = 0.01;
  abcm::robot::DressingObservation<double> obs;
  std::vector<std::uint8_t> mask;
  for (int f = 1; f <= opt.frames; ++f) {
    frame = scenario.step();
    const auto cloud = abcm::perception::OrganizedCloud<double>::from_packed(
        frame.cloud.xyz, frame.cloud.width, frame.cloud.height);
    // what the robot knows of other objects: its own arm (the simulator's hand labels)
    mask.assign(std::size_t(frame.cloud.width * frame.cloud.height), 0);
    if (frame.label.data.size() == mask.size())
      for (std::size_t i = 0; i < mask.size(); ++i)
        mask[i] = frame.label.data[i] == abcm::sim::kLabelHand ? 1 : 0;
    tracker.track(garment, cloud, mask.data());
    const double s = abcm::relative_opening_size(garment.opening_points(entry));
    const double s_true = frame.truth.openings[std::size_t(entry)].opening_size;
    rec.time.push_back(frame.time);
    rec.s_model.push_back(s);
    rec.s_true.push_back(s_true);
    if (frame.truth.grasped && rec.grasp_frame < 0) {
      rec.grasp_frame = f;
      if (grasp) rec.grasp_distance_mm = 1000 * (grasp->position - frame.truth.hand).norm();
    }
    obs.grasped = frame.truth.grasped;
    obs.opening_size = s;
    obs.rod_at_target = !waypoints.empty() && rod_progress >= double(waypoints.size() - 1);
    const auto before = task.phase();
    const auto phase = task.update(obs);
    if (phase == abcm::robot::DressingPhase::Insert && waypoints.empty()) {
      // Step 2a: the trajectory from the skeleton model, static from now on (Sec. VIII-C).
      rec.open_frame = f;
      const auto path = abcm::dressing_path(garment, target);
      // The robot stands at the waist side of the table (Sec. VIII-C set-up): the waist
      // midway between the arms, 0.65 m in front of their bases, the path running away
      // from the robot inside the right arm's workspace.
      const Iso world = abcm::robot::table_pose_for_path(path);
      for (const auto& w : abcm::robot::rod_waypoints(path, waypoint_step, 0.08))
        waypoints.push_back({world * w.tip, world.linear() * w.axis});
      Eigen::VectorXd q0 = Eigen::VectorXd::Zero(7);
      q0[1] = 0.6;
      q0[3] = 1.2;
      q0[5] = 0.8;
      plan = abcm::robot::plan_rod_motion(arms.right, waypoints, q0);
      rec.waypoints = int(waypoints.size());
      for (bool r : plan.reached)
        rec.reached += r ? 1 : 0;
      rec.max_tip_error_mm = 1000 * plan.max_position_error;
      std::printf(
          "attempt %d frame %3d: S = %.2f > 0.5, rod path %.2f m, %d waypoints, IK "
          "reached %d (max tip error %.2f mm)\n",
          attempt, f, s, path.length(), rec.waypoints, rec.reached, rec.max_tip_error_mm);
    }
    if (phase == abcm::robot::DressingPhase::Insert)
      rod_progress += opt.rod_speed / 30.0 / waypoint_step;
    std::printf("attempt %d frame %3d  %-7s  S model %.3f  truth %.3f%s\n", attempt, f,
                abcm::robot::dressing_phase_name(phase), s, s_true,
                phase == abcm::robot::DressingPhase::Insert && !waypoints.empty()
                    ? ("  rod " +
                       std::to_string(int(
                           100.0 * std::min(1.0, rod_progress / double(waypoints.size() - 1)))) +
                       " %")
                          .c_str()
                    : "");
    if (before != phase && phase == abcm::robot::DressingPhase::Grasp) {
      rec.failure_frame = f;
      std::printf("attempt %d frame %3d: S dropped to %.2f: the grasp failed, grasping again\n",
                  attempt, f, s);
      break;
    }
    if (phase == abcm::robot::DressingPhase::Done) {
      rec.done_frame = f;
      break;
    }
    if (phase == abcm::robot::DressingPhase::Aborted) break;
  }
  return rec;
}

const char* kDressUsage =
    "usage: abcm dress [--seed S] [--frames N] [--no-slip] [--out DIR]\n"
    "  The dressing task of Sec. VIII-C on the simulated `dress` scenario: grasp\n"
    "  heuristic, opening-size monitor with failure detection, rod slid through the\n"
    "  left pant leg by a PA-10 arm. Writes DIR/dress.svg (S over time) and\n"
    "  DIR/dress.json (summary).\n";

void plot_s(const std::string& path, const std::vector<AttemptRecord>& attempts) {
  std::vector<abcm::io::PlotSeries> series;
  for (std::size_t a = 0; a < attempts.size(); ++a) {
    const std::string name = "attempt " + std::to_string(a + 1);
    series.push_back({name + " (tracked)", attempts[a].time, attempts[a].s_model, "", false});
    series.push_back({name + " (truth)", attempts[a].time, attempts[a].s_true, "", false});
  }
  abcm::io::PlotOptions po;
  po.title = "Relative opening size S of the waist (Eq. 26) during the dressing task";
  po.x_label = "time (s)";
  po.y_label = "S";
  po.y_min = 0;
  po.y_max = 1;
  po.y_lines = {0.5};
  abcm::io::line_plot(series, po).save(path);
}

int run_dress(const std::vector<std::string>& args) {
  DressOptions opt;
  abcm::cli::ArgParser parser("abcm dress", kDressUsage);
  parser.value("--seed", opt.seed).value("--frames", opt.frames).value("--out", opt.out_dir);
  parser.flag("--no-slip", opt.slip, false);
  if (!parser.parse(args)) return 0;
  abcm::cli::require(opt.frames >= 1, "--frames must be >= 1");
  std::filesystem::create_directories(opt.out_dir);
  abcm::robot::DressingTask<double> task(3);
  const auto arms = abcm::robot::DualArm<double>::side_by_side();
  std::vector<AttemptRecord> attempts;
  for (int attempt = 1; attempt <= 3; ++attempt) {
    // After a failure the garment lies on the table again: the next grasp starts anew.
    attempts.push_back(run_attempt(opt, opt.slip && attempt == 1, task, arms, attempt));
    const auto p = task.phase();
    if (p == abcm::robot::DressingPhase::Done || p == abcm::robot::DressingPhase::Aborted) break;
    if (attempts.back().failure_frame < 0) break;  // ran out of frames
  }
  const bool done = task.phase() == abcm::robot::DressingPhase::Done;
  plot_s(opt.out_dir + "/dress.svg", attempts);
  abcm::io::Json list = abcm::io::Json::array();
  for (const auto& a : attempts)
    list.push_back(abcm::io::Json::object({{"grasp_frame", a.grasp_frame},
                                           {"grasp_heuristic_distance_mm", a.grasp_distance_mm},
                                           {"open_frame", a.open_frame},
                                           {"failure_frame", a.failure_frame},
                                           {"done_frame", a.done_frame},
                                           {"rod_waypoints", a.waypoints},
                                           {"rod_waypoints_reached", a.reached},
                                           {"rod_max_tip_error_mm", a.max_tip_error_mm}}));
  const abcm::io::Json summary = abcm::io::Json::object({{"garment", "pants"},
                                                         {"scenario", "dress"},
                                                         {"seed", double(opt.seed)},
                                                         {"completed", done},
                                                         {"grasps", task.grasps()},
                                                         {"failures_detected", task.failures()},
                                                         {"attempts", list}});
  abcm::io::write_json(opt.out_dir + "/dress.json", summary);
  std::printf(
      "dressing task %s after %d grasp(s), %d failure(s) detected; wrote %s/dress.svg "
      "and %s/dress.json\n",
      done ? "completed" : "NOT completed", task.grasps(), task.failures(), opt.out_dir.c_str(),
      opt.out_dir.c_str());
  return done ? 0 : 1;
}

const abcm::cli::Registration reg("dress", "run the end-to-end dressing task (Sec. VIII-C)",
                                  run_dress);

}  // namespace
