// SPDX-License-Identifier: BSD-3-Clause
/// @file cmd_dress.cpp
/// @brief `abcm dress`: closed-loop dressing trials (Sec. VIII-C) in the simulation, judged
/// by the ground truth. Two PA-10 arms act on the simulated garment (dress_trial.hpp): the
/// left gripper grasps where the grasp heuristic chose on the perceived model and lifts, the
/// monitor watches S of the entry opening (Eq. 26), the right arm slides a rod (a capsule in
/// the cloth solver) along the perceived dressing path; a slip sends the robot back to grasp.
/// Success: the rod tip's path links the true entry loop and then the true target loop, and
/// the garment was not dragged.
#if defined(__GNUC__) && !defined(__clang__)
// GCC 12 reports a moved-from std::variant inside io::Json as maybe uninitialized when
// trial_json() is inlined (a known false positive of -Wmaybe-uninitialized with variants)
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#endif
#include <abcm/io/svg.hpp>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "args.hpp"
#include "command.hpp"
#include "dress_trial.hpp"

namespace {

struct DressOptions {
  std::uint64_t seed = 3;
  int trials = 1;
  int only = 0;  // 1..trials: run just that trial of the N (same parameters as in the table)
  std::string garment = "pants";
  std::string size = "";  // "" = child for one trial, random for several
  std::string perception = "tracked";
  int slip = -1;  // -1: the first trial slips (one trial) / every other (trials)
  std::string out_dir = ".";
  double rod_radius = 0.025;
  double max_time = 25.0;
  double lift_roll = abcm::cli::DressTrialOptions{}.lift_roll;
  bool verbose = false;
  bool render_robot = false;
};

const char* kDressFooter =
    "  Closed-loop dressing in the simulation: the robot grasps, lifts, watches S and slides\n"
    "  a rod through the garment; the ground truth judges each trial. Trial i uses seed S+i;\n"
    "  with N > 1 the size (unless --size), cloth stiffness and slip time are random and\n"
    "  every other trial slips (unless --slip/--no-slip). Writes DIR/trials.json, and for the\n"
    "  first trial DIR/dress.svg (S over time with the phases, Fig. 8) and\n"
    "  DIR/dress_views.svg (top and side views at grasp, lift, insert, done; Fig. 7).\n";

abcm::cli::DressTrialOptions trial_options(const DressOptions& opt, int i) {
  abcm::cli::DressTrialOptions t;
  t.category = opt.garment;
  t.seed = opt.seed + std::uint64_t(i);
  t.oracle = opt.perception == "oracle";
  t.rod_radius = opt.rod_radius;
  t.max_time = opt.max_time;
  t.lift_roll = opt.lift_roll;
  t.verbose = opt.verbose;
  t.render_robot = opt.render_robot;
  std::mt19937_64 rng(abcm::sim::detail::mix64(t.seed * 31 + 5));
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const bool random_size = opt.size.empty() && opt.trials > 1;
  const double size_draw = u(rng);
  t.size = opt.size.empty() ? (random_size && size_draw < 0.5 ? "adult" : "child") : opt.size;
  const double stiff = u(rng), when = u(rng);
  if (opt.trials > 1) t.bend_compliance = 5e-5 * std::pow(20.0, stiff);  // 5e-5 .. 1e-3
  t.slip = opt.slip >= 0 ? opt.slip == 1 : (opt.trials == 1 ? true : i % 2 == 1);
  t.slip_after = opt.trials > 1 ? 0.6 * when : 0.2;
  return t;
}

// Phase colours of the S plot and the views.
const char* phase_colour(int p) {
  static const char* c[] = {"#fde0dd", "#e0ecf4", "#e5f5e0", "#f0f0f0", "#f0f0f0"};
  return c[std::max(0, std::min(4, p))];
}

void plot_s(const std::string& path, const abcm::cli::DressTrialResult& r) {
  std::vector<abcm::io::PlotSeries> series{{"S tracked model", r.time, r.s_model, "", false},
                                           {"S truth", r.time, r.s_true, "", false}};
  abcm::io::PlotOptions po;
  po.title = "S of the entry opening (Eq. 26); phases: red grasp, blue lift, green insert";
  po.x_label = "time (s)";
  po.y_label = "S";
  po.y_min = 0;
  po.y_max = 1;
  po.y_lines = {0.5};
  auto svg = abcm::io::line_plot(series, po);
  const auto f = abcm::io::plot_frame(series, po);
  std::size_t a = 0;
  for (std::size_t i = 1; i <= r.phase.size(); ++i)
    if (i == r.phase.size() || r.phase[i] != r.phase[a]) {
      const double x0 = f.px(i == 1 ? 0 : r.time[a]), x1 = f.px(r.time[i - 1]);
      abcm::io::SvgStyle band;
      band.stroke = "none";
      band.fill = phase_colour(r.phase[a]);
      svg.rect(x0, f.top - 14, std::max(1.0, x1 - x0), 10, band);
      abcm::io::SvgTextStyle ts;
      ts.size = 9;
      if (x1 - x0 > 25)
        svg.text(x0 + 2, f.top - 6,
                 abcm::robot::dressing_phase_name(abcm::robot::DressingPhase(r.phase[a])), ts);
      a = i;
    }
  svg.save(path);
}

/// Top (x-y) and side (x-z) views of the robot's world at the trial's snapshots.
void plot_views(const std::string& path, const abcm::cli::DressTrialResult& r) {
  const double W = 320, H = 230, scale = 150;  // px per metre
  const double x0 = -0.75;
  abcm::io::Svg svg(W * double(std::max<std::size_t>(1, r.snapshots.size())), 2 * H + 20, "white");
  Eigen::Isometry3d T;
  T.matrix() = r.world_from_table;
  for (std::size_t c = 0; c < r.snapshots.size(); ++c) {
    const auto& s = r.snapshots[c];
    for (int view = 0; view < 2; ++view) {  // 0 top, 1 side
      const double ox = W * double(c), oy = view == 0 ? 20.0 : H + 20;
      auto pix = [&](const abcm::Points3<double>& p) {
        Eigen::Matrix<double, 2, Eigen::Dynamic> q(2, p.cols());
        for (abcm::Index i = 0; i < p.cols(); ++i) {
          const Eigen::Vector3d w = T * Eigen::Vector3d(p.col(i));
          q(0, i) = ox + (w.x() - x0) * scale;
          q(1, i) = view == 0 ? oy + H / 2 - w.y() * scale : oy + H - 15 - w.z() * scale;
        }
        return q;
      };
      abcm::io::SvgStyle frame_style;
      frame_style.stroke = "#cccccc";
      svg.rect(ox, oy, W - 4, H - 4, frame_style);
      abcm::io::SvgTextStyle ts;
      svg.text(ox + 6, oy + 14,
               s.label + (view == 0 ? " (top)" : " (side)") +
                   " t = " + std::to_string(s.time).substr(0, 4) + " s",
               ts);
      const auto cloth = pix(s.cloth);
      abcm::io::SvgStyle dot;
      dot.stroke = "none";
      dot.fill = "#9e9ac8";
      for (abcm::Index i = 0; i < cloth.cols(); i += 2)
        svg.circle(cloth(0, i), cloth(1, i), 1.0, dot);
      abcm::io::SvgStyle truth_style, model_style, arm_style, rod_style, path_style, tip_style;
      truth_style.stroke = "#2ca02c";
      truth_style.stroke_width = 1.5;
      model_style.stroke = "#ff7f0e";
      model_style.dash = "3 2";
      arm_style.stroke = "#555555";
      arm_style.stroke_width = 3;
      rod_style.stroke = "#8c564b";
      rod_style.stroke_width = 2 * 0.025 * scale;
      rod_style.opacity = 0.6;
      path_style.stroke = "#1f77b4";
      path_style.dash = "4 3";
      tip_style.stroke = "#1f77b4";
      tip_style.stroke_width = 2;
      for (const auto& l : s.true_loops)
        svg.polygon(pix(l), truth_style);
      for (const auto& l : s.model_loops)
        svg.polygon(pix(l), model_style);
      svg.polyline(pix(s.left_arm), arm_style);
      svg.polyline(pix(s.right_arm), arm_style);
      abcm::Points3<double> rod(3, 2);
      rod << s.rod_end, s.rod_tip;
      svg.polyline(pix(rod), rod_style);
      if (s.path.cols() > 1) svg.polyline(pix(s.path), path_style);
      if (s.tip_path.cols() > 1) svg.polyline(pix(s.tip_path), tip_style);
    }
  }
  svg.save(path);
}

abcm::io::Json trial_json(const abcm::cli::DressTrialOptions& t,
                          const abcm::cli::DressTrialResult& r) {
  using abcm::io::Json;
  Json delays = Json::array();
  for (double d : r.slip_detection_delay_s)
    delays.push_back(d);
  Json j = Json::object();
  j.set("seed", double(t.seed));
  j.set("garment", t.category);
  j.set("size", t.size);
  j.set("perception", std::string(t.oracle ? "oracle" : "tracked"));
  j.set("bend_compliance", t.bend_compliance);
  j.set("success", r.success);
  j.set("failure", r.failure.empty() ? Json() : Json(r.failure));
  j.set("grasps", r.grasps);
  j.set("empty_grasps", r.empty_grasps);
  j.set("slips", r.slips);
  j.set("slips_detected", r.slips_detected);
  j.set("slip_detection_delay_s", delays);
  // NaN (no insertion) is written as null
  j.set("insert_true_s", r.insert_true_s == r.insert_true_s ? Json(r.insert_true_s) : Json());
  j.set("insert_model_s", r.insert_model_s == r.insert_model_s ? Json(r.insert_model_s) : Json());
  j.set("insertions", r.insertions);
  j.set("insert_true_s_min",
        r.insert_true_s_min == r.insert_true_s_min ? Json(r.insert_true_s_min) : Json());
  j.set("contacts", double(r.contacts));
  j.set("drag_m", r.drag);
  j.set("entry_linking", double(r.entry_linking));
  j.set("target_linking", double(r.target_linking));
  j.set("sim_time_s", r.sim_time);
  return j;
}

int run_dress(DressOptions& opt) {
  abcm::cli::require(opt.trials >= 1, "--trials must be >= 1");
  abcm::cli::require(opt.only >= 0 && opt.only <= opt.trials, "--trial must be in 1..--trials");
  abcm::cli::require_one_of("--perception", opt.perception, {"tracked", "oracle"});
  if (!opt.size.empty()) abcm::cli::require_one_of("--size", opt.size, {"child", "adult"});
  abcm::cli::require(opt.rod_radius > 0 && opt.max_time > 0,
                     "--rod-radius and --max-time must be > 0");
  abcm::cli::require(std::isfinite(opt.lift_roll) && std::abs(opt.lift_roll) <= 3.2,
                     "--lift-roll must be a finite angle in [-3.2, 3.2] rad");
  std::filesystem::create_directories(opt.out_dir);
  abcm::io::Json list = abcm::io::Json::array();
  int successes = 0;
  std::printf("%-5s %-6s %-6s %-8s %-5s %-9s %-7s %-8s %-7s %s\n", "trial", "seed", "size",
              "success", "slips", "detected", "delay", "min_insS", "drag_cm", "failure");
  int run = 0;
  for (int i = 0; i < opt.trials; ++i) {
    if (opt.only > 0 && i + 1 != opt.only) continue;
    const auto t = trial_options(opt, i);
    const auto t0 = std::chrono::steady_clock::now();
    const auto r = abcm::cli::run_dress_trial(t);
    const double wall =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    successes += r.success ? 1 : 0;
    double delay = 0;
    for (double d : r.slip_detection_delay_s)
      delay = std::max(delay, d);
    std::printf("%-5d %-6llu %-6s %-8s %-5d %-9d %-7.2f %-8.2f %-7.2f %s (%.1f s)\n", i + 1,
                static_cast<unsigned long long>(t.seed), t.size.c_str(), r.success ? "yes" : "no",
                r.slips, r.slips_detected, delay, r.insert_true_s_min, 100 * r.drag,
                r.failure.c_str(), wall);
    std::fflush(stdout);
    list.push_back(trial_json(t, r));
    if (run++ == 0) {
      plot_s(opt.out_dir + "/dress.svg", r);
      plot_views(opt.out_dir + "/dress_views.svg", r);
    }
  }
  const abcm::io::Json doc = abcm::io::Json::object(
      {{"format", "abcm-dress-trials"},
       {"format_version", 1},
       {"garment", opt.garment},
       {"perception", opt.perception},
       {"trials", list},
       {"summary", abcm::io::Json::object({{"successes", successes}, {"trials", run}})}});
  abcm::io::write_json(opt.out_dir + "/trials.json", doc);
  std::printf(
      "%d of %d trials succeeded by the ground truth; wrote %s/trials.json, dress.svg, "
      "dress_views.svg\n",
      successes, run, opt.out_dir.c_str());
  return successes == run ? 0 : 1;
}

abcm::cli::RunFn setup_dress(CLI::App& app) {
  auto opt = std::make_shared<DressOptions>();
  abcm::cli::Options p(app);
  p.footer(kDressFooter);
  p.value("--seed", opt->seed, "seed of trial 0 (trial i: S + i)");
  p.value("--trials", opt->trials, "number of trials");
  p.value("--trial", opt->only,
          "run only trial K of the N (to reproduce one row of the table; 0: all)");
  p.value("--garment", opt->garment, "pants | shorts | leg_warmer");
  p.value("--size", opt->size, "child | adult (default: child for one trial, random for several)");
  p.value("--perception", opt->perception,
          "tracked: the tracker watches S; oracle: the ground truth");
  p.value("--rod-radius", opt->rod_radius, "radius of the rod in m");
  p.value("--max-time", opt->max_time, "simulated seconds per trial at most");
  p.value("--lift-roll", opt->lift_roll,
          "how far the wrist rolls the grasped rim over during the lift (rad; 0: level)");
  p.value("--out", opt->out_dir, "folder for trials.json and the figures (created)");
  p.flag("--slip", opt->slip, 1, "every trial's grasp slips");
  p.flag("--no-slip", opt->slip, 0, "no trial's grasp slips");
  p.flag("--verbose", opt->verbose, true, "a line per frame on stdout");
  p.flag("--render-robot", opt->render_robot, true,
         "render the gripper and the rod into the camera images (masked for the tracker)");
  return [opt] { return run_dress(*opt); };
}

const abcm::cli::Registration reg("dress",
                                  "closed-loop dressing trials judged by the ground truth "
                                  "(Sec. VIII-C)",
                                  setup_dress);

}  // namespace
