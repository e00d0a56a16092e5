// SPDX-License-Identifier: BSD-3-Clause
/// @file cmd_demo.cpp
/// @brief `abcm demo`: tracks the openings of a pair of pants through the simulated `lift`
/// scenario (Kinect noise), prints the progress per frame and draws the tracked openings
/// against the truth and the relative opening size S over time.
#if defined(__GNUC__) && !defined(__clang__)
// GCC 12 reports a moved-from std::variant inside io::Json as maybe uninitialized once
// run_tracking() is inlined here (the false positive of cmd_dress.cpp)
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#endif
#include <abcm/io/svg.hpp>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "args.hpp"
#include "command.hpp"
#include "track_session.hpp"

namespace {

// Tracked (solid) and true (dashed) openings of a few frames, top view (x, y) and side view
// (x, z) of the table frame.
void draw_openings(
    const std::string& path,
    const std::vector<std::pair<abcm::Points3<double>, abcm::Points3<double>>>& shots,
    const std::vector<int>& frames) {
  const double W = 900, H = 460, pad = 30;
  abcm::io::Svg svg(W, H, "white");
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(1e9), hi = -lo;
  for (const auto& s : shots)
    for (const auto* P : {&s.first, &s.second}) {
      lo = lo.cwiseMin(P->rowwise().minCoeff());
      hi = hi.cwiseMax(P->rowwise().maxCoeff());
    }
  const double span = std::max({hi.x() - lo.x(), hi.y() - lo.y(), hi.z() - lo.z(), 0.05});
  const double scale = (W / 2 - 2 * pad) / span;
  const char* palette[] = {"#1f77b4", "#ff7f0e", "#2ca02c", "#d62728", "#9467bd", "#8c564b"};
  abcm::io::SvgTextStyle title;
  title.size = 14;
  svg.text(pad, 20, "top view (x, y)", title);
  svg.text(W / 2 + pad, 20, "side view (x, z)", title);
  for (std::size_t k = 0; k < shots.size(); ++k) {
    const int ci = int(k) % 6;
    for (int view = 0; view < 2; ++view) {
      const double ox = view == 0 ? pad : W / 2 + pad;
      auto to_svg = [&](const abcm::Points3<double>& P) {
        Eigen::Matrix2Xd q(2, P.cols() + 1);
        for (Eigen::Index i = 0; i <= P.cols(); ++i) {
          const Eigen::Vector3d p = P.col(i % P.cols());
          const double b = view == 0 ? p.y() - lo.y() : p.z() - lo.z();
          q.col(i) << ox + (p.x() - lo.x()) * scale, H - pad - b * scale;
        }
        return q;
      };
      abcm::io::SvgStyle model, truth;
      model.stroke = truth.stroke = palette[ci];
      model.stroke_width = 2;
      truth.dash = "4 3";
      svg.polyline(to_svg(shots[k].first), model);
      svg.polyline(to_svg(shots[k].second), truth);
    }
  }
  abcm::io::SvgTextStyle legend;
  for (std::size_t k = 0; k < frames.size(); ++k) {
    legend.fill = palette[int(k / std::max<std::size_t>(1, shots.size() / frames.size())) % 6];
    svg.text(pad + 90.0 * double(k), H - 8, "frame " + std::to_string(frames[k]), legend);
  }
  legend.fill = "black";
  svg.text(W - 360, H - 8, "solid: tracked model, dashed: ground truth", legend);
  svg.save(path);
}

/// What `abcm demo`'s options write to.
struct DemoState {
  std::string out_dir = ".";
  abcm::cli::TrackOptions opt;
  DemoState() {
    opt.category = "pants";
    opt.scenario = "lift";
  }
};

int run_demo(DemoState& state) {
  const std::string& out_dir = state.out_dir;
  abcm::cli::TrackOptions& opt = state.opt;
  abcm::cli::require(opt.frames >= 1, "--frames must be >= 1");
  try {
    std::filesystem::create_directories(out_dir);
    std::printf("abcm demo: tracking the openings of pants through 'lift' (seed %llu, %d frames)\n",
                static_cast<unsigned long long>(opt.seed), opt.frames);
    std::vector<abcm::cli::FrameMetrics> metrics;
    std::vector<std::pair<abcm::Points3<double>, abcm::Points3<double>>> shots;
    std::vector<int> shot_frames;
    std::vector<std::string> names;
    const int every = std::max(1, opt.frames / 3);
    const auto summary = abcm::cli::run_tracking(
        opt, metrics,
        [&](const abcm::cli::FrameMetrics& fm, const abcm::Garment<double>& g,
            const abcm::sim::FrameTruth<double>& truth) {
          if (names.empty())
            for (const auto& o : g.openings())
              names.push_back(o.name);
          std::printf("frame %3d/%d  %5.2f ms ", fm.frame, opt.frames, fm.ms);
          for (std::size_t k = 0; k < fm.openings.size(); ++k)
            std::printf(" | %s %5.1f mm S %.2f (true %.2f)", names[k].c_str(),
                        fm.openings[k].error_mm, fm.openings[k].s, fm.openings[k].s_true);
          std::printf("\n");
          if (fm.frame == 1 || fm.frame % every == 0) {
            shot_frames.push_back(fm.frame);
            for (std::size_t k = 0; k < truth.openings.size(); ++k)
              shots.emplace_back(g.opening_points(abcm::Index(k)), truth.openings[k].loop_table);
          }
        });
    std::printf(
        "summary: boundary error %.2f mm mean (max %.2f), S error %.3f, lost %d, %.2f ms/frame\n",
        summary.error_mean, summary.error_max, summary.s_error_mean, summary.lost_openings,
        summary.ms_per_frame);
    const std::string openings_svg = out_dir + "/openings.svg", s_svg = out_dir + "/s_curve.svg";
    draw_openings(openings_svg, shots, shot_frames);
    std::vector<abcm::io::PlotSeries> series;
    const char* colours[] = {"#1f77b4", "#ff7f0e", "#2ca02c", "#d62728"};
    for (std::size_t k = 0; k < names.size(); ++k) {
      abcm::io::PlotSeries model, truth;
      model.label = names[k] + " (tracked)";
      truth.label = names[k] + " (true)";
      model.colour = truth.colour = colours[k % 4];
      for (const auto& fm : metrics) {
        model.x.push_back(fm.frame);
        model.y.push_back(fm.openings[k].s);
        truth.x.push_back(fm.frame);
        truth.y.push_back(fm.openings[k].s_true);
      }
      truth.markers = true;
      series.push_back(model);
      series.push_back(truth);
    }
    abcm::io::PlotOptions po;
    po.title = "relative opening size S (Eq. 26), pants, lift";
    po.x_label = "frame";
    po.y_label = "S";
    po.y_min = 0;
    po.y_max = 1;
    po.y_lines = {0.5};
    abcm::io::line_plot(series, po).save(s_svg);
    abcm::io::write_json(out_dir + "/metrics.json",
                         abcm::cli::tracking_json(opt, metrics, summary, names));
    std::printf("wrote %s, %s and %s/metrics.json\n", openings_svg.c_str(), s_svg.c_str(),
                out_dir.c_str());
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "abcm demo: %s\n", e.what());
    return 1;
  }
}

abcm::cli::RunFn setup_demo(CLI::App& app) {
  auto state = std::make_shared<DemoState>();
  abcm::cli::Options p(app);
  p.value("--out", state->out_dir, "folder for metrics.json and the figures (created)");
  p.value("--frames", state->opt.frames, "frames tracked after frame 0");
  p.value("--seed", state->opt.seed, "scenario seed");
  return [state] { return run_demo(*state); };
}

const abcm::cli::Registration reg("demo",
                                  "track pants through the simulated lift (pictures in --out)",
                                  setup_demo);

}  // namespace
