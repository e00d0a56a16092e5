// SPDX-License-Identifier: BSD-3-Clause
// The ROS1 adapter (abcm/adapters/ros.hpp) on messages built from simulated frames as a
// driver publishes them: zero copy, padding, colour, float and double trackers, depth images
// with CameraInfo, RGB-D initialisation, and every message it must refuse.
#include <abcm/adapters/ros.hpp>
#include <abcm/init.hpp>
#include <abcm/perception.hpp>
#include <abcm/sim.hpp>
#include <catch2/catch.hpp>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <string>
#include <vector>

#include "../../examples/cli/track_session.hpp"  // the model and settings abcm track uses

namespace {

using abcm::Index;

sensor_msgs::PointField field(const std::string& name, std::uint32_t offset, std::uint8_t type) {
  sensor_msgs::PointField f;
  f.name = name;
  f.offset = offset;
  f.datatype = type;
  f.count = 1;
  return f;
}

// A PointXYZRGB-like cloud as openni2 publishes it: x, y, z, padding, rgb, padding (32 bytes).
sensor_msgs::PointCloud2 xyzrgb_message(const abcm::sim::Frame<double>& f) {
  sensor_msgs::PointCloud2 m;
  m.width = std::uint32_t(f.cloud.width);
  m.height = std::uint32_t(f.cloud.height);
  m.fields = {field("x", 0, sensor_msgs::PointField::FLOAT32),
              field("y", 4, sensor_msgs::PointField::FLOAT32),
              field("z", 8, sensor_msgs::PointField::FLOAT32),
              field("rgb", 16, sensor_msgs::PointField::FLOAT32)};
  m.is_bigendian = abcm::adapters::detail::host_big_endian();
  m.point_step = 32;
  m.row_step = m.point_step * m.width;
  m.data.assign(std::size_t(m.row_step) * m.height, 0);
  for (Index p = 0; p < f.cloud.width * f.cloud.height; ++p) {
    float xyz[3];
    for (int d = 0; d < 3; ++d)
      xyz[d] = float(f.cloud.xyz(d, p));
    std::uint8_t* q = &m.data[std::size_t(p) * m.point_step];
    std::memcpy(q, xyz, sizeof(xyz));
    for (int c = 0; c < 3; ++c)  // b, g, r, a
      q[16 + c] = f.color.data[3 * std::size_t(p) + std::size_t(2 - c)];
    q[19] = 255;
  }
  return m;
}

sensor_msgs::CameraInfo camera_info(const abcm::sim::Camera<double>& cam) {
  sensor_msgs::CameraInfo info;
  info.width = std::uint32_t(cam.intrinsics.width);
  info.height = std::uint32_t(cam.intrinsics.height);
  info.K = {
      cam.intrinsics.fx, 0, cam.intrinsics.cx, 0, cam.intrinsics.fy, cam.intrinsics.cy, 0, 0, 1};
  return info;
}

// A 16UC1 depth image in millimetres with a padded row step (as some drivers align rows).
sensor_msgs::Image depth_mm_message(const abcm::sim::Frame<double>& f, std::uint32_t pad) {
  sensor_msgs::Image m;
  m.width = std::uint32_t(f.cloud.width);
  m.height = std::uint32_t(f.cloud.height);
  m.encoding = "16UC1";
  m.is_bigendian = abcm::adapters::detail::host_big_endian();
  m.step = m.width * 2 + pad;
  m.data.assign(std::size_t(m.step) * m.height, 0);
  for (std::uint32_t v = 0; v < m.height; ++v)
    for (std::uint32_t u = 0; u < m.width; ++u) {
      const double z = f.cloud.xyz(2, Index(v) * f.cloud.width + u);
      const std::uint16_t mm = std::isfinite(z) ? std::uint16_t(std::lround(z * 1000)) : 0;
      std::memcpy(&m.data[std::size_t(v) * m.step + 2 * u], &mm, 2);
    }
  return m;
}

sensor_msgs::Image colour_message(const abcm::sim::Frame<double>& f) {
  sensor_msgs::Image m;
  m.width = std::uint32_t(f.cloud.width);
  m.height = std::uint32_t(f.cloud.height);
  m.encoding = "rgb8";
  m.step = 3 * m.width;
  m.data = f.color.data;
  return m;
}

}  // namespace

TEST_CASE("ROS: an organized PointCloud2 is viewed in place with its colour", "[ros]") {
  abcm::sim::Scenario<double> scenario("pants", "lift", 2);
  const auto frame = scenario.render();
  const auto msg = xyzrgb_message(frame);
  const auto cloud = abcm::adapters::organized_cloud<float>(msg);
  CHECK(cloud.width() == frame.cloud.width);
  CHECK(cloud.height() == frame.cloud.height);
  CHECK(cloud.data(0, 0) == reinterpret_cast<const float*>(msg.data.data()));  // no copy
  CHECK(cloud.point_stride() == 8);
  REQUIRE(cloud.has_colour());
  int compared = 0;
  for (Index v = 0; v < cloud.height(); v += 37)
    for (Index u = 0; u < cloud.width(); u += 41) {
      const Eigen::Vector3d p = frame.cloud.xyz.col(v * frame.cloud.width + u);
      if (!p.allFinite()) {
        CHECK_FALSE(cloud.valid(u, v));
        continue;
      }
      CHECK((cloud.point(u, v).cast<double>() - p).norm() < 1e-6);
      for (int c = 0; c < 3; ++c)
        CHECK(cloud.colour(u, v, c) ==
              frame.color.data[3 * std::size_t(v * frame.cloud.width + u) + std::size_t(c)]);
      ++compared;
    }
  CHECK(compared > 50);
}

TEMPLATE_TEST_CASE("ROS: float and double trackers follow a lift from PointCloud2 messages",
                   "[ros][tracking]", float, double) {
  using S = TestType;
  abcm::sim::Scenario<double> scenario("pants", "lift", 2);
  auto frame = scenario.render();
  // the model and the tracker settings of abcm track (the model starts on the truth)
  const auto start = abcm::cli::garment_from_truth(frame.truth, {}, 32);
  abcm::Garment<S> garment = start.template cast<S>();
  const auto& cam = scenario.camera();
  abcm::perception::TrackerSettings<S> s;
  const auto sd = abcm::cli::tracker_settings(cam);
  s.intrinsics = abcm::adapters::intrinsics<S>(camera_info(cam));
  s.camera_rotation = sd.camera_rotation.cast<S>();
  s.camera_translation = sd.camera_translation.cast<S>();
  s.edges.use_table = true;
  s.edges.table.normal = sd.edges.table.normal.cast<S>();
  s.edges.table.point = sd.edges.table.point.cast<S>();
  // the same tracking on the message (a strided view with colour) and on a packed float copy
  // of the same points: the adapter must change nothing
  abcm::Garment<S> reference = garment;
  abcm::perception::Tracker<S> tracker(s), packed(s);
  for (int f = 0; f < 40; ++f) {  // the lift starts near frame 24
    frame = scenario.step();
    const auto msg = xyzrgb_message(frame);
    std::vector<std::uint8_t> mask(std::size_t(frame.cloud.width * frame.cloud.height));
    for (std::size_t i = 0; i < mask.size(); ++i)
      mask[i] = frame.label.data[i] == abcm::sim::kLabelHand;
    tracker.track(garment, abcm::adapters::organized_cloud<float>(msg), mask.data());
    const abcm::Points3<float> xyz = frame.cloud.xyz.cast<float>();
    packed.track(reference,
                 abcm::perception::OrganizedCloud<float>::from_packed(xyz, frame.cloud.width,
                                                                      frame.cloud.height),
                 mask.data());
  }
  CHECK(garment.store().positions() == reference.store().positions());
  // the legs are followed through the lift (the lifted waist is lost, as in abcm track: see
  // docs/tracking.md)
  for (std::size_t k = 0; k < frame.truth.openings.size(); ++k) {
    if (frame.truth.openings[k].entry) continue;
    const auto& truth = frame.truth.openings[k].loop_table;
    const double tracked = abcm::perception::boundary_error(
        garment.opening_points(Index(k)).template cast<double>(), truth);
    const double left = abcm::perception::boundary_error(start.opening_points(Index(k)), truth);
    INFO(frame.truth.openings[k].name << ": " << 1000 * tracked << " mm tracked, " << 1000 * left
                                      << " mm left at frame 0");
    CHECK(tracked < 0.008);
    CHECK(tracked < 0.5 * left);
  }
}

TEST_CASE("ROS: FLOAT64 clouds, depth images with CameraInfo, RGB-D initialisation", "[ros]") {
  abcm::sim::Scenario<double> scenario("pants", "flat", 1);
  const auto frame = scenario.render();
  const auto& cam = scenario.camera();
  const auto info = camera_info(cam);

  // FLOAT64 x, y, z, packed (point_step 24)
  sensor_msgs::PointCloud2 d;
  d.width = std::uint32_t(frame.cloud.width);
  d.height = std::uint32_t(frame.cloud.height);
  d.fields = {field("x", 0, sensor_msgs::PointField::FLOAT64),
              field("y", 8, sensor_msgs::PointField::FLOAT64),
              field("z", 16, sensor_msgs::PointField::FLOAT64)};
  d.is_bigendian = abcm::adapters::detail::host_big_endian();
  d.point_step = 24;
  d.row_step = 24 * d.width;
  d.data.resize(std::size_t(d.row_step) * d.height);
  std::memcpy(d.data.data(), frame.cloud.xyz.data(), d.data.size());
  const auto c64 = abcm::adapters::organized_cloud<double>(d);
  CHECK_FALSE(c64.has_colour());
  CHECK(c64.point(320, 240).isApprox(frame.cloud.xyz.col(240 * 640 + 320)));

  // 16UC1 millimetres with a padded step
  const auto depth = depth_mm_message(frame, 64);
  const auto dc = abcm::adapters::depth_cloud<double, std::uint16_t>(depth, info);
  for (Index v = 10; v < 480; v += 97)
    for (Index u = 10; u < 640; u += 89) {
      const Eigen::Vector3d p = frame.cloud.xyz.col(v * 640 + u);
      if (p.allFinite()) CHECK((dc.point(u, v) - p).norm() < 0.002);
    }

  // initialisation from colour + depth messages
  std::vector<abcm::init::GarmentPrior> priors;
  for (const auto& c : abcm::sim::garment_categories())
    priors.push_back(
        abcm::init::prior_from_template(abcm::sim::load_shipped_template<double>(c, "child")));
  const auto colour = colour_message(frame);
  const auto init = abcm::init::initialise_rgbd<double>(
      abcm::adapters::rgbd_frame<std::uint16_t>(colour, &depth, info), priors);
  CHECK(init.metric);
  CHECK(init.result.category == "pants");
  const auto colour_only = abcm::init::initialise_rgbd<double>(
      abcm::adapters::rgbd_frame<std::uint16_t>(colour, nullptr, info), priors);
  CHECK_FALSE(colour_only.metric);
}

TEST_CASE("ROS: messages the adapter must refuse, with the reason", "[ros][errors]") {
  abcm::sim::Scenario<double> scenario("cap", "flat", 1);
  const auto frame = scenario.render();
  const auto good = xyzrgb_message(frame);
  const auto info = camera_info(scenario.camera());
  using Catch::Matchers::Contains;
  auto refuse = [](const sensor_msgs::PointCloud2& m, const std::string& why) {
    CHECK_THROWS_WITH(abcm::adapters::organized_cloud<float>(m), Contains(why));
  };
  auto m = good;
  m.height = 1;
  m.width = good.width * good.height;
  refuse(m, "unorganized");
  m = good;
  m.fields.erase(m.fields.begin() + 2);
  refuse(m, "no field 'z'");
  m = good;
  m.fields[1].datatype = sensor_msgs::PointField::FLOAT64;
  refuse(m, "field 'y' has datatype 8, expected 7 (FLOAT32)");
  m = good;
  m.fields[0].count = 3;
  refuse(m, "count 3");
  m = good;
  m.fields[2].offset = 12;
  refuse(m, "not adjacent");
  m = good;
  m.is_bigendian = !good.is_bigendian;
  refuse(m, "-endian");
  m = good;
  m.point_step = 10;
  refuse(m, "point_step 10");
  m = good;
  m.row_step = good.row_step - 32;
  refuse(m, "row_step");
  m = good;
  m.data.resize(good.data.size() - 1);
  refuse(m, "fewer than height x row_step");
  CHECK_THROWS_WITH(abcm::adapters::organized_cloud<double>(good),
                    Contains("expected 8 (FLOAT64)"));

  auto depth = depth_mm_message(frame, 0);
  CHECK_THROWS_WITH((abcm::adapters::depth_cloud<double, float>(depth, info)),
                    Contains("does not match the Depth type"));
  depth.encoding = "rgb8";
  CHECK_THROWS_WITH((abcm::adapters::depth_cloud<double, std::uint16_t>(depth, info)),
                    Contains("not a depth encoding"));
  depth = depth_mm_message(frame, 0);
  auto small = info;
  small.width = 320;
  CHECK_THROWS_WITH((abcm::adapters::depth_cloud<double, std::uint16_t>(depth, small)),
                    Contains("CameraInfo is for 320 x 480"));
  auto uncalibrated = info;
  uncalibrated.K[0] = 0;
  CHECK_THROWS_WITH((abcm::adapters::depth_cloud<double, std::uint16_t>(depth, uncalibrated)),
                    Contains("uncalibrated"));
  depth.data.resize(10);
  CHECK_THROWS_WITH((abcm::adapters::depth_cloud<double, std::uint16_t>(depth, info)),
                    Contains("shorter than height x step"));
  auto colour = colour_message(frame);
  colour.encoding = "mono8";
  CHECK_THROWS_WITH(abcm::adapters::rgbd_frame<std::uint16_t>(colour, nullptr, info),
                    Contains("expected rgb8 or bgr8"));
}
