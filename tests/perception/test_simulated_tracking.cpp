// SPDX-License-Identifier: BSD-3-Clause
// The tracker on simulated scenes with ground truth and Kinect noise (initialised from the
// truth of frame 0, as `abcm track` does): pants lying still, the dressing lift, and `lift`.
// The bounds are regression bounds just above what the tracker achieves today (see
// docs/tracking.md); the issue's <= 5 mm on the lifted waist of `lift` is not met.
#include <catch2/catch.hpp>

#include "../../examples/cli/track_session.hpp"

namespace {

// Runs `scenario` and returns the mean |S - S_true| of every opening (the summary has the
// per-opening boundary errors and edge coverages).
// The regression runs keep the hand out of the images (`--no-hand`: the bounds below were
// set that way); `show_hand` and `grasp` give the runs with the hand rendered.
std::vector<double> run(const std::string& scenario, int frames, std::uint64_t seed,
                        abcm::cli::TrackSummary& summary, double occlusion = 0.0,
                        bool show_hand = false, const std::string& grasp = "unknown",
                        const std::string& cloth_prior = "auto") {
  abcm::cli::TrackOptions opt;
  opt.cloth_prior = cloth_prior;
  opt.scenario = scenario;
  opt.frames = frames;
  opt.seed = seed;
  opt.occlusion = occlusion;
  opt.show_hand = show_hand;
  opt.grasp = grasp;
  std::vector<abcm::cli::FrameMetrics> metrics;
  summary = abcm::cli::run_tracking(opt, metrics);
  std::vector<double> s_error(metrics.front().openings.size(), 0.0);
  for (const auto& fm : metrics)
    for (std::size_t k = 0; k < s_error.size(); ++k) {
      REQUIRE(std::isfinite(fm.openings[k].error_mm));
      s_error[k] += std::abs(fm.openings[k].s - fm.openings[k].s_true) / double(metrics.size());
    }
  return s_error;
}

// A scene every opening of which is tracked: mean error and S error under the bounds, none lost.
void check_tracked(const std::string& scenario, int frames, double max_error_mm,
                   double max_s_error) {
  abcm::cli::TrackSummary s;
  run(scenario, frames, 1, s);
  INFO(scenario << ": mean " << s.error_mean << " mm, max " << s.error_max << " mm, S error "
                << s.s_error_mean);
  CHECK(s.error_mean < max_error_mm);
  CHECK(s.s_error_mean < max_s_error);
  CHECK(s.lost_openings == 0);
}

}  // namespace

TEST_CASE("simulated tracking: pants lying still stay on their openings, flat",
          "[perception][simulated]") {
  check_tracked("flat", 30, 6.0, 0.06);
}

TEST_CASE("simulated tracking: the dressing lift opens the waist and the model follows",
          "[perception][simulated]") {
  check_tracked("dress", 90, 8.0, 0.08);
}

TEST_CASE("simulated tracking: lift keeps the legs, the lifted waist is the known miss",
          "[perception][simulated]") {
  abcm::cli::TrackSummary s;
  const auto s_error = run("lift", 120, 1, s);
  REQUIRE(s_error.size() == 3);
  const auto& err = s.opening_error_mean;
  const auto& cov = s.opening_coverage_mean;
  INFO("waist " << err[0] << " mm, legs " << err[1] << " / " << err[2] << " mm; S errors "
                << s_error[0] << " " << s_error[1] << " " << s_error[2] << "; edge coverage "
                << cov[0] << " " << cov[1] << " " << cov[2] << "; observable "
                << s.observable_error_mean << " mm over " << s.observable_samples);
  CHECK(err[1] < 7.0);
  CHECK(err[2] < 7.0);
  CHECK(s_error[1] < 0.1);
  CHECK(s_error[2] < 0.1);
  CHECK(s.error_mean < 30.0);
  CHECK(s.s_error_mean < 0.15);
  // why the waist is the miss: the edges show only about half of the lifted rim, the whole
  // of each leg; where at least 80 % of a rim is shown, the error meets the 5 mm
  CHECK(cov[0] < 0.7);
  CHECK(cov[1] > 0.95);
  CHECK(cov[2] > 0.95);
  CHECK(s.observable_samples > 240);
  CHECK(s.observable_error_mean < 5.0);
}

TEST_CASE("occlusion recovery counts frames after each occlusion ends", "[perception][metrics]") {
  abcm::cli::OcclusionRecovery r;
  CHECK(r.worst() == 0);
  r.update(1, false, 9.0);  // bad before any occlusion: not a recovery matter
  CHECK(r.worst() == 0);
  r.update(2, true, 9.0);
  r.update(3, false, 7.0);  // the occlusion ended at frame 3
  CHECK(r.worst() == abcm::cli::OcclusionRecovery::kNeverRecovered);
  r.update(4, false, 6.0);
  r.update(5, false, 4.0);  // back under 5 mm two frames after the end
  CHECK(r.worst() == 2);
  r.update(6, true, 4.0);
  r.update(7, false, 3.0);  // recovered at once
  CHECK(r.worst() == 2);
  r.update(8, true, 30.0);  // an occlusion still in progress at the end does not count
  CHECK(r.worst() == 2);
  r.update(9, false, 30.0);  // ...but one that ended and stays bad does
  CHECK(r.worst() == abcm::cli::OcclusionRecovery::kNeverRecovered);
  abcm::cli::OcclusionRecovery q;
  q.update(1, true, 1.0);
  q.update(2, false, 8.0);  // not back under 5 mm before the next occlusion: never recovered
  q.update(3, true, 1.0);
  q.update(4, false, 1.0);
  CHECK(q.worst() == abcm::cli::OcclusionRecovery::kNeverRecovered);
}

TEST_CASE("simulated tracking: pants lying still recover from 30 % occluded frames",
          "[perception][simulated]") {
  abcm::cli::TrackSummary s;
  run("flat", 60, 1, s, 0.3);  // frame 60 is occluded: an occlusion in progress at the end
  INFO("mean " << s.error_mean << " mm, recovery " << s.recovery_frames_max << " frames");
  CHECK(s.error_mean < 6.0);
  CHECK(s.recovery_frames_max <= 5);
}

TEST_CASE(
    "simulated tracking: lift with the hand's pose known tracks the waist with the cloth prior",
    "[perception][simulated]") {
  abcm::cli::TrackSummary with, without;
  run("lift", 120, 1, with, 0.0, true, "known");  // --cloth-prior auto: on with a known grasp
  run("lift", 120, 1, without, 0.0, true, "known", "off");
  const auto& a = with.opening_error_mean;
  const auto& b = without.opening_error_mean;
  INFO("with the prior: waist " << a[0] << " mm, legs " << a[1] << " / " << a[2] << " mm, mean "
                                << with.error_mean << " mm; without: waist " << b[0] << " mm, mean "
                                << without.error_mean << " mm");
  // the hanging waist: 7.4 mm with the prior, 28.5 mm (lost) without (seed 1)
  CHECK(a[0] < 12.0);
  CHECK(with.lost_openings == 0);
  CHECK(with.error_mean < 6.0);
  CHECK(a[0] < 0.5 * b[0]);
  // the legs lie still beside the hand and stay tracked either way
  for (const auto* e : {&a, &b}) {
    CHECK((*e)[1] < 7.0);
    CHECK((*e)[2] < 7.0);
  }
  CHECK(without.error_max < 200.0);
}

TEST_CASE("simulated tracking: lift with the grasp unknown, the hand seen in the mask",
          "[perception][simulated]") {
  abcm::cli::TrackSummary seen, blind;
  run("lift", 120, 1, seen, 0.0, true, "unknown");          // the hand estimated from its mask
  run("lift", 120, 1, blind, 0.0, true, "unknown", "off");  // no prior: no seen grasp either
  const auto& a = seen.opening_error_mean;
  const auto& b = blind.opening_error_mean;
  INFO("seen: waist " << a[0] << " mm, mean " << seen.error_mean << " mm; blind: waist " << b[0]
                      << " mm, mean " << blind.error_mean << " mm");
  // seed 1: 11.8 mm seen, 78.6 mm (lost) blind
  CHECK(a[0] < 16.0);
  CHECK(seen.lost_openings == 0);
  CHECK(a[0] < 0.4 * b[0]);
  CHECK(a[1] < 7.0);
  CHECK(a[2] < 7.0);
}

TEST_CASE("simulated tracking: the lifted cap keeps its topology with the cloth prior",
          "[perception][simulated][writhe]") {
  // the cap's straight rim: the prior fits with the skeleton's centre; its pull never
  // changes a rim's writhe by more than max_writhe_change (Fig. 6b with the prior)
  for (const std::string config : {"constrained", "unconstrained"}) {
    abcm::cli::TrackOptions opt;
    opt.category = "cap";
    opt.scenario = "cap";
    opt.seed = 1;
    opt.config = config;
    const auto garment_check = [&] {
      abcm::sim::Scenario<double> sc(opt.category, opt.scenario, opt.seed,
                                     abcm::cli::scenario_options(opt));
      const auto g = abcm::cli::garment_from_truth(sc.render().truth,
                                                   abcm::cli::garment_parameters(config), 32);
      return abcm::cli::make_cloth_prior(opt, g).has_value();
    };
    REQUIRE(garment_check());
    std::vector<abcm::cli::FrameMetrics> metrics;
    const auto s = abcm::cli::run_tracking(opt, metrics);
    double max_wr = 0;
    for (const auto& fm : metrics)
      max_wr = std::max(max_wr, std::abs(fm.openings[0].writhe));
    INFO(config << ": |Wr| up to " << max_wr << ", entangled " << s.entangled_fraction << ", mean "
                << s.error_mean << " mm");
    if (config == "constrained") {
      CHECK(max_wr < 0.35);
      CHECK(s.entangled_fraction == 0.0);
    } else {
      CHECK(s.entangled_fraction > 0.2);  // without constraints it entangles (Fig. 6b)
    }
  }
}
