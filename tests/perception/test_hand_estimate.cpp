// SPDX-License-Identifier: BSD-3-Clause
// perception::HandEstimator (the hand's grasp point from its masked pixels) and the seen
// grasp of abcm track (cli::SeenGrasp).
#include <abcm/perception/hand_estimate.hpp>
#include <catch2/catch.hpp>
#include <cmath>

#include "../../examples/cli/track_session.hpp"

namespace {

using Cloud = abcm::perception::OrganizedCloud<double>;

// The frames of `lift` (seed 2) with the hand in view: the estimate against the true grasp
// point of the simulated hand, and whether the estimator found it.
struct HandRun {
  double max_xy = 0, max_z = 0;  // largest errors while held (m)
  double max_residual = 0;       // largest residual / radius of the fit
  int found = 0, frames = 0;
};

HandRun run_lift(int frames) {
  abcm::cli::TrackOptions opt;
  opt.scenario = "lift";
  opt.seed = 2;
  abcm::sim::Scenario<double> sc(opt.category, opt.scenario, opt.seed,
                                 abcm::cli::scenario_options(opt));
  abcm::perception::HandEstimator<double> est;
  std::vector<std::uint8_t> mask;
  HandRun r;
  for (int f = 1; f <= frames; ++f) {
    const auto frame = sc.step();
    abcm::cli::hand_mask(frame, mask);
    const auto& cam = sc.camera();
    const auto h =
        est.estimate(Cloud::from_packed(frame.cloud.xyz, frame.cloud.width, frame.cloud.height),
                     mask.data(), cam.rotation, cam.translation);
    if (!frame.truth.grasped) continue;
    ++r.frames;
    if (!h.found) continue;
    ++r.found;
    r.max_residual = std::max(r.max_residual, h.residual / h.radius);
    r.max_xy = std::max(r.max_xy, (h.grasp - frame.truth.hand).head<2>().norm());
    r.max_z = std::max(r.max_z, std::abs(h.grasp.z() - frame.truth.hand.z()));
  }
  return r;
}

}  // namespace

TEST_CASE("hand estimate: the grasp point of the simulated hand, from its mask",
          "[perception][hand]") {
  const HandRun r = run_lift(60);
  INFO("found " << r.found << " of " << r.frames << " held frames; largest error "
                << 1000 * r.max_xy << " mm across, " << 1000 * r.max_z
                << " mm in height; residual up to " << r.max_residual << " of the radius");
  REQUIRE(r.frames > 40);
  CHECK(r.found == r.frames);
  CHECK(r.max_xy < 0.012);
  CHECK(r.max_z < 0.025);
}

TEST_CASE("hand estimate: no mask, too few points, a flat patch and bad settings",
          "[perception][hand]") {
  const int W = 64, H = 48;
  abcm::Points3<double> xyz(3, W * H);
  for (int v = 0; v < H; ++v)
    for (int u = 0; u < W; ++u)
      xyz.col(v * W + u) << (u - 32) * 0.002, (v - 24) * 0.002, 0.8;  // a plane 0.8 m away
  const Cloud cloud = Cloud::from_packed(xyz, W, H);
  std::vector<std::uint8_t> mask(std::size_t(W * H), 0);
  abcm::perception::HandEstimator<double> est;
  const Eigen::Matrix3d R = Eigen::Vector3d(1, -1, -1).asDiagonal();  // camera looking down
  const abcm::Vec3<double> t(0, 0, 0.8);
  CHECK_FALSE(est.estimate(cloud, nullptr, R, t).found);
  CHECK_FALSE(est.estimate(cloud, mask.data(), R, t).found);
  for (int i = 0; i < 20; ++i)
    mask[std::size_t(i)] = 1;
  CHECK_FALSE(est.estimate(cloud, mask.data(), R, t).found);  // 20 points
  std::fill(mask.begin(), mask.end(), 1);                     // a flat patch: no sphere
  const auto flat = est.estimate(cloud, mask.data(), R, t);
  CHECK_FALSE(flat.found);
  INFO("flat: radius " << flat.radius << " residual " << flat.residual);
  CHECK(flat.points == W * H);
  // NaN depth is skipped, never propagated
  xyz.col(5).setConstant(std::nan(""));
  const auto nan = est.estimate(Cloud::from_packed(xyz, W, H), mask.data(), R, t);
  CHECK(nan.points == W * H - 1);
  CHECK(nan.centre.allFinite());
  abcm::perception::HandEstimateSettings<double> bad;
  bad.tip_length = 0;
  CHECK_THROWS_AS(abcm::perception::HandEstimator<double>(bad), std::invalid_argument);
  bad = {};
  bad.max_radius = bad.min_radius;
  CHECK_THROWS_AS(abcm::perception::HandEstimator<double>(bad), std::invalid_argument);
}

TEST_CASE("seen grasp: takes hold after touching the cloth, lets go when the hand is gone",
          "[perception][hand]") {
  abcm::cli::TrackOptions opt;
  opt.scenario = "lift";
  abcm::sim::Scenario<double> sc(opt.category, opt.scenario, 3, abcm::cli::scenario_options(opt));
  const auto frame = sc.render();
  const auto g =
      abcm::cli::garment_from_truth(frame.truth, abcm::cli::garment_parameters("constrained"), 32);
  const abcm::sim::ClothPrior<double> prior(
      abcm::sim::load_shipped_template<double>("pants", "child"), g);
  abcm::cli::SeenGrasp seen;
  abcm::RigidMotion<double> pose;
  abcm::perception::HandEstimate<double> hand;
  hand.found = true;
  hand.grasp = g.opening_points(0).col(5) + abcm::Vec3<double>(0, 0, 0.1);  // above the cloth
  CHECK_FALSE(seen.update(hand, prior, pose));
  hand.grasp.z() = g.opening_points(0).col(5).z() + 0.005;  // on it: held from the 2nd frame
  CHECK_FALSE(seen.update(hand, prior, pose));
  CHECK(seen.update(hand, prior, pose));
  CHECK((pose.translation - hand.grasp).norm() == 0.0);
  hand.grasp.z() += 0.2;  // lifted: still held
  CHECK(seen.update(hand, prior, pose));
  hand.found = false;  // the hand gone for 3 frames: let go
  CHECK(seen.update(hand, prior, pose));
  CHECK(seen.update(hand, prior, pose));
  CHECK_FALSE(seen.update(hand, prior, pose));
}
