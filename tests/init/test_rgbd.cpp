// SPDX-License-Identifier: BSD-3-Clause
// The library's RGB-D initialisation (abcm/init/rgbd.hpp) on simulated frames: depth as float
// metres or 16-bit millimetres, colour as RGB or BGR, output in float or double.
#include <abcm/init.hpp>
#include <abcm/sim.hpp>
#include <catch2/catch.hpp>
#include <cmath>
#include <cstdint>
#include <vector>

namespace {

using abcm::Index;

std::vector<abcm::init::GarmentPrior> child_priors() {
  std::vector<abcm::init::GarmentPrior> priors;
  for (const auto& c : abcm::sim::garment_categories())
    priors.push_back(
        abcm::init::prior_from_template(abcm::sim::load_shipped_template<double>(c, "child")));
  return priors;
}

}  // namespace

TEMPLATE_TEST_CASE("RGB-D initialisation: category, table pose and openings of simulated frames",
                   "[init][sim][rgbd][scalar]", float, double) {
  using S = TestType;
  const auto priors = child_priors();
  for (const char* category : {"pants", "t_shirt"}) {
    INFO(category);
    abcm::sim::Scenario<double> scenario(category, "flat", 1);
    const auto rendered = scenario.render();
    const auto& cam = scenario.camera();
    const int W = int(rendered.cloud.width), H = int(rendered.cloud.height);
    std::vector<float> metres(std::size_t(W) * std::size_t(H));
    std::vector<std::uint16_t> millimetres(metres.size());
    std::vector<std::uint8_t> bgr(rendered.color.data.size());
    for (std::size_t p = 0; p < metres.size(); ++p) {
      const double z = rendered.cloud.xyz(2, Index(p));
      metres[p] = std::isfinite(z) ? float(z) : NAN;
      millimetres[p] = std::isfinite(z) ? std::uint16_t(std::lround(z * 1000)) : 0;
      for (int c = 0; c < 3; ++c)
        bgr[3 * p + std::size_t(c)] = rendered.color.data[3 * p + std::size_t(2 - c)];
    }
    abcm::init::RgbdFrame<float> frame;
    frame.width = W;
    frame.height = H;
    frame.colour = rendered.color.data.data();
    frame.depth = metres.data();
    frame.fx = cam.intrinsics.fx;
    frame.fy = cam.intrinsics.fy;
    frame.cx = cam.intrinsics.cx;
    frame.cy = cam.intrinsics.cy;
    const auto init = abcm::init::initialise_rgbd<S>(frame, priors);
    REQUIRE(init.metric);
    CHECK(init.result.category == category);
    if (init.result.category != category) continue;

    // the table plane: heights above it agree with the simulation's camera pose
    const Eigen::Matrix3d R = init.table_from_camera_rotation.template cast<double>();
    const Eigen::Vector3d t = init.table_from_camera_translation.template cast<double>();
    CHECK((R * R.transpose() - Eigen::Matrix3d::Identity()).norm() < 1e-4);
    for (Index p = 0; p < Index(metres.size()); p += 997) {
      const Eigen::Vector3d x = rendered.cloud.xyz.col(p);
      if (!x.allFinite()) continue;
      CHECK(std::abs((R * x + t).z() - (cam.rotation * x + cam.translation).z()) < 0.004);
    }
    // openings: the 3D model's openings project onto the true image segments
    REQUIRE(init.geometry.openings.size() == rendered.truth.openings.size());
    for (std::size_t o = 0; o < init.geometry.openings.size(); ++o) {
      const Eigen::Matrix3Xd loop = init.geometry.openings[o].loop.template cast<double>();
      const Eigen::Vector3d centre_camera = R.transpose() * (loop.rowwise().mean() - t);
      const Eigen::Vector2d px = cam.project(centre_camera);
      const auto& truth = rendered.truth.openings[o];
      const Eigen::Vector2d mid = 0.5 * (truth.image_segment[0] + truth.image_segment[1]);
      INFO(truth.name << ": " << (px - mid).norm() << " px");
      CHECK((px - mid).norm() < 40.0);
    }
    abcm::Garment<S> garment = init.garment();
    garment.solve();
    CHECK(garment.store().positions().allFinite());

    // the same frame as 16-bit millimetres and as BGR bytes: the same garment
    abcm::init::RgbdFrame<std::uint16_t> mm;
    mm.width = W;
    mm.height = H;
    mm.colour = bgr.data();
    mm.bgr = true;
    mm.depth = millimetres.data();
    mm.depth_scale = 0.001;
    mm.fx = frame.fx;
    mm.fy = frame.fy;
    mm.cx = frame.cx;
    mm.cy = frame.cy;
    const auto again = abcm::init::initialise_rgbd<S>(mm, priors);
    CHECK(again.result.category == category);
    CHECK((again.geometry.center - init.geometry.center).norm() < S(0.02));

    // colour only: classified in pixels, no 3D model
    abcm::init::RgbdFrame<float> colour_only = frame;
    colour_only.depth = nullptr;
    const auto flat = abcm::init::initialise_rgbd<S>(colour_only, priors);
    CHECK_FALSE(flat.metric);
    CHECK_THROWS_AS(flat.garment(), std::logic_error);
  }
}

TEST_CASE("RGB-D initialisation rejects bad frames with clear errors", "[init][rgbd]") {
  const auto priors = child_priors();
  abcm::init::RgbdFrame<float> frame;
  CHECK_THROWS_AS(abcm::init::initialise_rgbd(frame, priors), std::invalid_argument);
  std::vector<std::uint8_t> grey(64 * 48 * 3, 128);
  std::vector<float> depth(64 * 48, 1.0f);
  frame.width = 64;
  frame.height = 48;
  frame.colour = grey.data();
  CHECK_THROWS_AS(abcm::init::initialise_rgbd(frame, {}), std::invalid_argument);
  frame.depth = depth.data();
  frame.fx = 0;
  CHECK_THROWS_AS(abcm::init::initialise_rgbd(frame, priors), std::invalid_argument);
  frame.fx = 525;
  // a uniform frame has no garment in it
  CHECK_THROWS_AS(abcm::init::initialise_rgbd(frame, priors), std::runtime_error);
}
