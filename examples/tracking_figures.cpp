// SPDX-License-Identifier: BSD-3-Clause
// Reproduces the tracking experiments of Sec. VIII-B on the simulator: Fig. 6 on the `cap`
// scenario (unconstrained vs constrained; with / without entanglement constraints, without
// and with 50 % stretching) and Fig. 4 on `lift` for pants. Writes SVG figures into the
// given directory and prints Markdown tables (used for docs/tracking.md).
//
//   example_tracking_figures OUT_DIR [SEEDS]
#include <abcm/io/svg.hpp>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

#include "cli/track_session.hpp"

namespace {

struct Run {
  std::string config;
  std::vector<abcm::cli::FrameMetrics> metrics;  // of seed 1
  double error = 0, error_max = 0, s_error = 0, entangled = 0, ms = 0;
  int lost = 0;
  // over all seeds: the opening-frames whose rim the edges show (edge coverage >= 0.8), their
  // mean boundary error, and the mean edge coverage (of the truth: the same in every config)
  int observable = 0;
  double observable_error = 0, coverage = 0;
};

Run run_config(const std::string& garment, const std::string& scenario, const std::string& config,
               int seeds, int frames) {
  Run r;
  r.config = config;
  for (int s = 1; s <= seeds; ++s) {
    abcm::cli::TrackOptions opt;
    opt.category = garment;
    opt.scenario = scenario;
    opt.seed = std::uint64_t(s);
    opt.frames = frames;
    opt.config = config;
    std::vector<abcm::cli::FrameMetrics> m;
    const auto sum = abcm::cli::run_tracking(opt, m);
    r.error += sum.error_mean / seeds;
    r.error_max = std::max(r.error_max, sum.error_max);
    r.s_error += sum.s_error_mean / seeds;
    r.entangled += sum.entangled_fraction / seeds;
    r.ms += sum.ms_per_frame / seeds;
    r.lost += sum.lost_openings;
    r.observable_error += sum.observable_error_mean * sum.observable_samples;
    r.observable += sum.observable_samples;
    for (double c : sum.opening_coverage_mean)
      r.coverage += c / double(sum.opening_coverage_mean.size()) / seeds;
    if (s == 1) r.metrics = m;
    std::fprintf(stderr, "%s %s %s seed %d: %.2f mm, |Wr|>0.5 %.3f\n", garment.c_str(),
                 scenario.c_str(), config.c_str(), s, sum.error_mean, sum.entangled_fraction);
  }
  if (r.observable > 0) r.observable_error /= r.observable;
  return r;
}

// Error and |writhe| over time of two configurations (opening 0), one figure panel.
void panel(const std::string& path, const std::string& title, const Run& red, const Run& blue) {
  std::vector<abcm::io::PlotSeries> series;
  for (const Run* r : {&red, &blue}) {
    abcm::io::PlotSeries e, w;
    e.label = r->config + ": boundary error (mm)";
    w.label = r->config + ": 10 |Wr|";
    e.colour = w.colour = r == &red ? "#d62728" : "#1f77b4";
    for (const auto& fm : r->metrics) {
      e.x.push_back(fm.frame);
      e.y.push_back(fm.openings[0].error_mm);
      w.x.push_back(fm.frame);
      w.y.push_back(10 * std::abs(fm.openings[0].writhe));
    }
    w.markers = true;
    series.push_back(e);
    series.push_back(w);
  }
  abcm::io::PlotOptions po;
  po.title = title;
  po.x_label = "frame";
  po.y_label = "mm  /  10 |Wr|";
  po.y_min = 0;
  po.y_lines = {5.0};  // 10 |Wr| = 5 is the entanglement threshold |Wr| = 0.5
  abcm::io::line_plot(series, po).save(path);
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: %s OUT_DIR [SEEDS]\n", argv[0]);
    return 2;
  }
  const std::string dir = argv[1];
  const int seeds = argc > 2 ? std::atoi(argv[2]) : 3;
  std::filesystem::create_directories(dir);
  try {
    // Fig. 6: the cap.
    const int cap_frames = 130;
    const Run unc = run_config("cap", "cap", "unconstrained", seeds, cap_frames);
    const Run con = run_config("cap", "cap", "constrained", seeds, cap_frames);
    const Run noe = run_config("cap", "cap", "no-entanglement", seeds, cap_frames);
    const Run str = run_config("cap", "cap", "stretch", seeds, cap_frames);
    const Run strn = run_config("cap", "cap", "stretch-no-entanglement", seeds, cap_frames);
    panel(dir + "/fig6a.svg", "Fig. 6a (cap): unconstrained (red) vs constrained (blue)", unc, con);
    panel(dir + "/fig6b.svg", "Fig. 6b (cap): without (red) vs with entanglement constraints", noe,
          con);
    panel(dir + "/fig6c.svg", "Fig. 6c (cap, 50 % stretching): without (red) vs with", strn, str);
    std::printf(
        "| configuration (cap, %d seeds x %d frames) | boundary error mean (mm) | max (mm) "
        "| S error | entangled fraction (abs Wr > 0.5) | lost | error where the rim is seen "
        "(mm) |\n|---|---|---|---|---|---|---|\n",
        seeds, cap_frames);
    for (const Run* r : {&unc, &con, &noe, &str, &strn})
      std::printf("| %s | %.2f | %.2f | %.3f | %.3f | %d | %.2f |\n", r->config.c_str(), r->error,
                  r->error_max, r->s_error, r->entangled, r->lost, r->observable_error);
    std::printf(
        "\nEdge coverage of the cap's rim: %.2f on average; %d of %d opening-frames show at "
        "least 80 %% of it (\"error where the rim is seen\" is the mean over those).\n",
        con.coverage, con.observable, seeds * cap_frames);

    // Fig. 4: pants lifted.
    const Run lift = run_config("pants", "lift", "constrained", seeds, 120);
    std::vector<abcm::io::PlotSeries> series;
    const char* colours[] = {"#1f77b4", "#ff7f0e", "#2ca02c"};
    const char* names[] = {"waist", "left leg", "right leg"};
    for (std::size_t k = 0; k < lift.metrics.front().openings.size() && k < 3; ++k) {
      abcm::io::PlotSeries e;
      e.label = std::string(names[k]) + " boundary error (mm)";
      e.colour = colours[k];
      for (const auto& fm : lift.metrics) {
        e.x.push_back(fm.frame);
        e.y.push_back(fm.openings[k].error_mm);
      }
      series.push_back(e);
    }
    abcm::io::PlotOptions po;
    po.title = "Fig. 4 (pants, lift, seed 1): boundary error per opening";
    po.x_label = "frame";
    po.y_label = "mm";
    po.y_min = 0;
    po.y_lines = {5.0};
    abcm::io::line_plot(series, po).save(dir + "/fig4_lift_error.svg");
    std::printf(
        "\n| pants, lift (%d seeds x 120 frames) | boundary error mean (mm) | max (mm) | S "
        "error | lost | error where the rim is seen (mm) | such opening-frames |\n"
        "|---|---|---|---|---|---|---|\n| constrained | %.2f | %.2f | %.3f | %d | %.2f | %d of "
        "%d |\n",
        seeds, lift.error, lift.error_max, lift.s_error, lift.lost, lift.observable_error,
        lift.observable, seeds * 120 * 3);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 1;
  }
  return 0;
}
