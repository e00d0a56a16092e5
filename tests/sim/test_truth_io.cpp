// SPDX-License-Identifier: BSD-3-Clause
// camera.json and ground_truth.json read back what abcm::sim writes; malformed documents are
// rejected with an abcm::io error naming the position.
#include <abcm/io.hpp>
#include <abcm/sim.hpp>
#include <abcm/sim/truth_io.hpp>
#include <catch2/catch.hpp>

namespace as = abcm::sim;

TEST_CASE("camera.json round trip and errors", "[sim][io]") {
  const auto cam = as::Camera<double>::kinect_oblique();
  const abcm::io::Json j = abcm::io::parse_json(as::camera_to_json(cam).dump(2), "camera.json");
  const auto back = as::camera_from_json<double>(j);
  CHECK(back.rotation == cam.rotation);
  CHECK(back.translation == cam.translation);
  CHECK(back.intrinsics.fx == cam.intrinsics.fx);
  CHECK(back.intrinsics.width == 640);
  CHECK(back.table_plane_in_camera() == cam.table_plane_in_camera());
  auto broken = [&](const std::string& from, const std::string& to) {
    std::string text = as::camera_to_json(cam).dump(2);
    const auto at = text.find(from);
    REQUIRE(at != std::string::npos);
    text.replace(at, from.size(), to);
    return abcm::io::parse_json(text, "camera.json");
  };
  CHECK_THROWS_AS(as::camera_from_json<double>(broken("\"fx\": 525", "\"fx\": -1")),
                  abcm::io::IoError);
  CHECK_THROWS_WITH(as::camera_from_json<double>(broken("abcm-sim-camera", "other")),
                    Catch::Contains("camera.json") && Catch::Contains("abcm-sim-camera"));
  CHECK_THROWS_WITH(as::camera_from_json<double>(broken("\"rotation\"", "\"rot\"")),
                    Catch::Contains("camera.json:") && Catch::Contains("rotation"));
  // a scaled "rotation" is not one
  abcm::io::Json scaled = as::camera_to_json(cam);
  scaled["camera_to_table"].set("rotation",
                                abcm::io::matrix_to_json(Eigen::Matrix3d(2 * cam.rotation)));
  CHECK_THROWS_AS(as::camera_from_json<double>(scaled), abcm::io::IoError);
}

TEST_CASE("ground truth of a frame reads back exactly", "[sim][io]") {
  as::Scenario<double> s("pants", "dress", 4);
  s.advance();
  const auto f = s.render();
  const abcm::io::Json j =
      abcm::io::parse_json(as::frame_truth_to_json(f.truth).dump(1), "ground_truth.json");
  const auto back = as::frame_truth_from_json<double>(j, "pants");
  REQUIRE(back.openings.size() == f.truth.openings.size());
  CHECK(back.frame == 1);
  CHECK(back.category == "pants");
  CHECK(back.grasped == f.truth.grasped);
  CHECK(back.hand == f.truth.hand);
  for (std::size_t k = 0; k < back.openings.size(); ++k) {
    CHECK(back.openings[k].name == f.truth.openings[k].name);
    CHECK(back.openings[k].entry == f.truth.openings[k].entry);
    CHECK(back.openings[k].loop_table == f.truth.openings[k].loop_table);
    CHECK(back.openings[k].loop_camera == f.truth.openings[k].loop_camera);
    CHECK(back.openings[k].opening_size == f.truth.openings[k].opening_size);
    CHECK(back.openings[k].visible == f.truth.openings[k].visible);
  }
  CHECK(back.skeleton.center == f.truth.skeleton.center);
  REQUIRE(back.skeleton.branches.size() == f.truth.skeleton.branches.size());
  CHECK(back.skeleton.branches[0] == f.truth.skeleton.branches[0]);
  // a loop of 2 x N is rejected at its position
  abcm::io::Json bad = as::frame_truth_to_json(f.truth);
  bad["openings"].at(0).set("loop_table", abcm::io::Json::array({abcm::io::Json::array({1, 2})}));
  CHECK_THROWS_AS(as::frame_truth_from_json<double>(bad), abcm::io::IoError);
}
