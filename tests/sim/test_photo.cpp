// SPDX-License-Identifier: BSD-3-Clause
// The simulated photographs of issue 13: the wooden floor and the photograph's light
// (uneven illumination, contact shadow).
#include <abcm/sim.hpp>
#include <catch2/catch.hpp>
#include <set>

namespace {

/// A 200 x 160 image of a floor of grey 200 with a garment square of grey 100 in the middle.
struct PhotoScene {
  abcm::sim::ColorImage color{200, 160, 3, 200};
  abcm::sim::LabelImage label{200, 160, 1, abcm::sim::kLabelTable};
  PhotoScene() {
    for (int v = 60; v < 100; ++v)
      for (int u = 80; u < 120; ++u) {
        label.data[std::size_t(v * 200 + u)] = abcm::sim::kLabelGarment;
        for (int k = 0; k < 3; ++k)
          color.data[std::size_t(3 * (v * 200 + u) + k)] = 100;
      }
  }
  int grey(int u, int v) const { return color.data[std::size_t(3 * (v * 200 + u))]; }
};

}  // namespace

TEST_CASE("wooden floor: boards of several tones with dark gaps", "[sim]") {
  const auto camera = abcm::sim::Camera<double>::kinect_above_table();
  abcm::sim::TableSettings<double> table;
  table.half_x = table.half_y = 3.0;
  table.background = abcm::sim::Background::Wood;
  abcm::sim::Renderer<double> renderer(camera, table);
  abcm::sim::RenderBuffers buf;
  renderer.begin(buf);
  std::set<int> tones;
  int dark = 0, light = 0;
  for (std::size_t p = 0; p < buf.label.data.size(); ++p) {
    REQUIRE(buf.label.data[p] == abcm::sim::kLabelTable);  // the floor fills the view
    const std::uint8_t* c = &buf.color.data[3 * p];
    CHECK(c[0] >= c[2]);     // warm: red above blue
    if (c[0] < 140) ++dark;  // a gap between boards
    if (c[0] > 170) ++light;
    tones.insert(c[0] / 8);
  }
  const double n = double(buf.label.data.size());
  CHECK(light / n > 0.8);
  CHECK(dark / n > 0.002);
  CHECK(dark / n < 0.1);
  CHECK(tones.size() >= 5);
  CHECK(std::string(abcm::sim::background_name(abcm::sim::Background::Wood)) == "wood");
  const auto photo = abcm::sim::photo_scenario_options<double>("adult", {0.5, 0.5, 0.5});
  CHECK(photo.background == abcm::sim::Background::Wood);
  CHECK(photo.camera.intrinsics.width == 1280);
  CHECK(photo.camera.translation.z() == Approx(1.5));
  CHECK_THROWS_AS(abcm::sim::photo_scenario_options<double>("child", {0.5, 0.5, 0.5}, 0.0),
                  std::invalid_argument);
}

TEST_CASE("photo lighting: contact shadow beside the garment, darker corners", "[sim]") {
  PhotoScene shadow_only;
  abcm::sim::PhotoLighting<double> s;
  s.exposure = 0;
  s.vignette = 0;
  abcm::sim::apply_photo_lighting(shadow_only.color, shadow_only.label, 5, s);
  CHECK(shadow_only.grey(100, 80) == 100);  // the garment keeps its colour
  CHECK(shadow_only.grey(5, 5) == 200);     // far from it the floor too
  // right beside the garment the floor is darker on some side, never brighter
  const int beside = std::min({shadow_only.grey(78, 80), shadow_only.grey(121, 80),
                               shadow_only.grey(100, 58), shadow_only.grey(100, 101)});
  CHECK(beside < 190);
  CHECK(beside >= 200 * (1 - 0.3) - 1);

  PhotoScene light_only;
  s = {};
  s.shadow = 0;
  s.exposure = 0;
  abcm::sim::apply_photo_lighting(light_only.color, light_only.label, 5, s);
  CHECK(light_only.grey(0, 0) < light_only.grey(100, 30));
  CHECK(light_only.grey(199, 159) < light_only.grey(100, 30));
  CHECK(light_only.grey(100, 30) <= 200);

  // deterministic from the seed
  PhotoScene a, b;
  abcm::sim::apply_photo_lighting<double>(a.color, a.label, 9);
  abcm::sim::apply_photo_lighting<double>(b.color, b.label, 9);
  CHECK(a.color.data == b.color.data);

  PhotoScene bad;
  abcm::sim::LabelImage small(10, 10, 1, 0);
  CHECK_THROWS_AS(abcm::sim::apply_photo_lighting<double>(bad.color, small, 1),
                  std::invalid_argument);
  s = {};
  s.shadow = -1;
  CHECK_THROWS_AS(abcm::sim::apply_photo_lighting(bad.color, bad.label, 1, s),
                  std::invalid_argument);
}
