// SPDX-License-Identifier: BSD-3-Clause
// The tracker on simulated scenes with ground truth and Kinect noise (initialised from the
// truth of frame 0, as `abcm track` does): pants lying still, the dressing lift, and `lift`.
// The bounds are regression bounds just above what the tracker achieves today (see
// docs/tracking.md); the issue's <= 5 mm on the lifted waist of `lift` is not met.
#include <catch2/catch.hpp>

#include "../../examples/cli/track_session.hpp"

namespace {

struct PerOpening {
  std::vector<double> error_mm;  // mean boundary error per opening (mm)
  std::vector<double> s_error;   // mean |S - S_true| per opening
};

PerOpening run(const std::string& scenario, int frames, std::uint64_t seed,
               abcm::cli::TrackSummary& summary) {
  abcm::cli::TrackOptions opt;
  opt.scenario = scenario;
  opt.frames = frames;
  opt.seed = seed;
  std::vector<abcm::cli::FrameMetrics> metrics;
  summary = abcm::cli::run_tracking(opt, metrics);
  PerOpening r;
  const std::size_t n = metrics.front().openings.size();
  r.error_mm.assign(n, 0.0);
  r.s_error.assign(n, 0.0);
  for (const auto& fm : metrics)
    for (std::size_t k = 0; k < n; ++k) {
      REQUIRE(std::isfinite(fm.openings[k].error_mm));
      r.error_mm[k] += fm.openings[k].error_mm / double(metrics.size());
      r.s_error[k] += std::abs(fm.openings[k].s - fm.openings[k].s_true) / double(metrics.size());
    }
  return r;
}

}  // namespace

TEST_CASE("simulated tracking: pants lying still stay on their openings, flat",
          "[perception][simulated]") {
  abcm::cli::TrackSummary s;
  run("flat", 30, 1, s);
  INFO("mean " << s.error_mean << " mm, S error " << s.s_error_mean);
  CHECK(s.error_mean < 6.0);
  CHECK(s.s_error_mean < 0.06);
  CHECK(s.lost_openings == 0);
}

TEST_CASE("simulated tracking: the dressing lift opens the waist and the model follows",
          "[perception][simulated]") {
  abcm::cli::TrackSummary s;
  run("dress", 90, 1, s);
  INFO("mean " << s.error_mean << " mm, max " << s.error_max << " mm, S error " << s.s_error_mean);
  CHECK(s.error_mean < 8.0);
  CHECK(s.s_error_mean < 0.08);
  CHECK(s.lost_openings == 0);
}

TEST_CASE("simulated tracking: lift keeps the legs; the lifted waist is the known miss",
          "[perception][simulated]") {
  abcm::cli::TrackSummary s;
  const auto r = run("lift", 120, 1, s);
  INFO("waist " << r.error_mm[0] << " mm, legs " << r.error_mm[1] << " / " << r.error_mm[2]
                << " mm; S errors " << r.s_error[0] << " " << r.s_error[1] << " " << r.s_error[2]);
  REQUIRE(r.error_mm.size() == 3);
  CHECK(r.error_mm[1] < 7.0);
  CHECK(r.error_mm[2] < 7.0);
  CHECK(r.s_error[1] < 0.1);
  CHECK(r.s_error[2] < 0.1);
  CHECK(s.error_mean < 30.0);
  CHECK(s.s_error_mean < 0.15);
}
