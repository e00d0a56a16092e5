// SPDX-License-Identifier: BSD-3-Clause
// The OpenCV adapter (abcm/adapters/opencv.hpp) with the real OpenCV: depth and point Mats
// as clouds without copies, tracking from them, RGB-D initialisation from Mats.
#include <abcm/adapters/opencv.hpp>
#include <abcm/perception.hpp>
#include <abcm/sim.hpp>
#include <catch2/catch.hpp>
#include <cmath>
#include <cstdint>

#include "../perception/synthetic.hpp"

namespace ap = abcm::perception;
namespace aa = abcm::adapters;

namespace {

// The synthetic scene of the tracking tests as an OpenCV point image and depth images.
struct Mats {
  cv::Mat xyz;       // CV_32FC3
  cv::Mat depth_m;   // CV_32FC1 metres, NaN missing
  cv::Mat depth_mm;  // CV_16UC1 millimetres, 0 missing
};

Mats scene(const Eigen::Vector3d& c, unsigned seed) {
  const auto xyz =
      abcm_test::render({{c, Eigen::Vector3d::UnitZ(), 0.08, 0.16}}, 1.1, 640, 480, 0.0015, seed);
  Mats m{cv::Mat(480, 640, CV_32FC3), cv::Mat(480, 640, CV_32FC1), cv::Mat(480, 640, CV_16UC1)};
  for (int v = 0; v < 480; ++v)
    for (int u = 0; u < 640; ++u) {
      const Eigen::Vector3f p = xyz.col(v * 640 + u);
      m.xyz.at<cv::Vec3f>(v, u) = cv::Vec3f(p.x(), p.y(), p.z());
      m.depth_m.at<float>(v, u) = p.z();
      m.depth_mm.at<std::uint16_t>(v, u) =
          std::isfinite(p.z()) ? std::uint16_t(std::lround(p.z() * 1000)) : 0;
    }
  return m;
}

}  // namespace

TEST_CASE("OpenCV: depth and point Mats are viewed, not copied, with type checks",
          "[opencv][adapters]") {
  const Mats m = scene(Eigen::Vector3d(0, 0, 1), 3);
  const ap::PinholeIntrinsics<double> k;
  const auto points = aa::organized_cloud<float>(m.xyz);
  CHECK(points.width() == 640);
  CHECK(points.height() == 480);
  CHECK(points.data(0, 0) == m.xyz.ptr<float>(0));  // zero copy
  CHECK(points.data(5, 7) == &m.xyz.at<cv::Vec3f>(7, 5)[0]);
  const auto metres = aa::depth_cloud<double, float>(m.depth_m, k, 1.0);
  const auto mm = aa::depth_cloud<double, std::uint16_t>(m.depth_mm, k, 0.001);
  // back-projection with the default intrinsics gives the rendered points again
  for (int v = 0; v < 480; v += 37)
    for (int u = 0; u < 640; u += 41) {
      if (!points.valid(u, v)) {
        CHECK_FALSE(metres.valid(u, v));
        continue;
      }
      const Eigen::Vector3d p = points.point(u, v).cast<double>();
      CHECK((metres.point(u, v) - p).norm() < 1e-5);
      CHECK((mm.point(u, v) - p).norm() < 1e-3);
    }
  // a sub-Mat (ROI) keeps its parent's row step
  const cv::Mat roi = m.depth_m(cv::Rect(100, 50, 200, 100));
  const auto roi_cloud = aa::depth_cloud<double, float>(roi, k, 1.0);
  CHECK(roi_cloud.depth(0, 0) == Approx(m.depth_m.at<float>(50, 100)));
  CHECK(roi_cloud.depth(199, 99) == Approx(m.depth_m.at<float>(149, 299)));
  // wrong types are clear errors
  CHECK_THROWS_AS((aa::depth_cloud<double, std::uint16_t>(m.depth_m, k, 0.001)),
                  std::invalid_argument);
  CHECK_THROWS_AS(aa::organized_cloud<double>(m.xyz), std::invalid_argument);
  CHECK_THROWS_AS((aa::depth_cloud<double, float>(cv::Mat(), k, 1.0)), std::invalid_argument);
}

TEMPLATE_TEST_CASE("OpenCV: a tracker follows the rim from depth Mats", "[opencv][adapters]", float,
                   double) {
  using S = TestType;
  Eigen::Vector3d c(0.0, 0.0, 1.0);
  auto garment = abcm_test::rim_garment(0.08, c).cast<S>();
  ap::Tracker<S> tracker;
  ap::PinholeIntrinsics<S> k;
  for (int f = 0; f < 10; ++f) {
    c += Eigen::Vector3d(0.006, 0.003, 0.0);
    const Mats m = scene(c, unsigned(20 + f));
    tracker.track(garment, aa::depth_cloud<S, std::uint16_t>(m.depth_mm, k, S(0.001)));
    const auto truth = abcm_test::circle(128, 0.08, c).cast<S>().eval();
    CHECK(double(ap::boundary_error(garment.opening_points(0), truth)) < 0.004);
  }
}

TEST_CASE("OpenCV: RGB-D initialisation from a BGR Mat and a 16-bit depth Mat",
          "[opencv][adapters][init]") {
  std::vector<abcm::init::GarmentPrior> priors;
  for (const auto& c : abcm::sim::garment_categories())
    priors.push_back(
        abcm::init::prior_from_template(abcm::sim::load_shipped_template<double>(c, "child")));
  abcm::sim::Scenario<double> scenario("pants", "flat", 1);
  const auto rendered = scenario.render();
  const int W = int(rendered.cloud.width), H = int(rendered.cloud.height);
  cv::Mat bgr(H, W, CV_8UC3), depth(H, W, CV_16UC1);
  for (int v = 0; v < H; ++v)
    for (int u = 0; u < W; ++u) {
      const std::size_t p = std::size_t(v) * std::size_t(W) + std::size_t(u);
      const std::uint8_t* rgb = &rendered.color.data[3 * p];
      bgr.at<cv::Vec3b>(v, u) = cv::Vec3b(rgb[2], rgb[1], rgb[0]);
      const double z = rendered.cloud.xyz(2, abcm::Index(p));
      depth.at<std::uint16_t>(v, u) = std::isfinite(z) ? std::uint16_t(std::lround(z * 1000)) : 0;
    }
  const auto& ki = scenario.camera().intrinsics;
  ap::PinholeIntrinsics<double> k;
  k.fx = ki.fx;
  k.fy = ki.fy;
  k.cx = ki.cx;
  k.cy = ki.cy;
  const auto frame = aa::rgbd_frame<std::uint16_t>(bgr, depth, k, 0.001);
  CHECK(frame.colour == bgr.data);
  CHECK(frame.depth == depth.ptr<std::uint16_t>(0));
  const auto init = abcm::init::initialise_rgbd<float>(frame, priors);
  CHECK(init.result.category == "pants");
  REQUIRE(init.metric);
  abcm::Garment<float> garment = init.garment();
  CHECK(garment.opening_count() == 3);
  CHECK_THROWS_AS(aa::rgbd_frame<std::uint16_t>(bgr, cv::Mat(H / 2, W, CV_16UC1), k, 0.001),
                  std::invalid_argument);
  CHECK_THROWS_AS(aa::rgbd_frame<float>(bgr, depth, k, 0.001), std::invalid_argument);
}
