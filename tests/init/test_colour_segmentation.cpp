// SPDX-License-Identifier: BSD-3-Clause
// Issue 13, item 2: colour-only segmentation of photographs: the colour-and-texture mixtures,
// the region rules (strongest region, holes) and garments on a simulated wooden floor under
// uneven light, low-contrast ones included.
#include <abcm/init.hpp>
#include <abcm/sim.hpp>
#include <catch2/catch.hpp>
#include <cmath>
#include <random>

using abcm::Index;

namespace {

/// A simulated colour photograph (1280 x 1024, wooden floor, uneven light, contact shadow) of
/// `category` in `colour`, and its true garment mask.
struct WoodPhoto {
  abcm::io::Image8 image;
  abcm::init::Mask truth;
};

WoodPhoto wood_photo(const std::string& category, const std::string& size, std::uint64_t seed,
                     const Eigen::Vector3d& colour) {
  const auto so = abcm::sim::photo_scenario_options(size, colour);
  abcm::sim::Scenario<double> scene(category, "flat", seed, so);
  auto frame = scene.render();
  abcm::sim::apply_photo_lighting<double>(frame.color, frame.label, seed);
  WoodPhoto p;
  p.image = frame.color;
  p.truth.width = int(frame.label.width);
  p.truth.height = int(frame.label.height);
  p.truth.data.resize(frame.label.data.size());
  for (std::size_t i = 0; i < p.truth.data.size(); ++i)
    p.truth.data[i] = frame.label.data[i] == abcm::sim::kLabelGarment;
  return p;
}

}  // namespace

TEST_CASE("DiagonalMixture fits separated clusters, is deterministic and handles no data",
          "[init]") {
  using Mix = abcm::init::DiagonalMixture<2>;
  std::mt19937 rng(3);
  std::normal_distribution<float> noise(0.0f, 2.0f);
  std::vector<Mix::Feature> x;
  for (int i = 0; i < 3000; ++i)
    x.push_back({10 + noise(rng), 10 + noise(rng)});
  for (int i = 0; i < 1000; ++i)
    x.push_back({80 + noise(rng), 30 + noise(rng)});
  Mix a, b;
  a.fit(x, 2);
  b.fit(x, 2);
  REQUIRE(a.components() == 2);
  // one component per cluster, weights 3 : 1
  const std::size_t first = a.mean(0)[0] < a.mean(1)[0] ? 0 : 1;
  CHECK(a.mean(first)[0] == Approx(10).margin(0.5));
  CHECK(a.mean(1 - first)[0] == Approx(80).margin(0.5));
  CHECK(a.weight(first) == Approx(0.75).margin(0.02));
  // near a cluster more likely than between them; the same fit twice
  CHECK(a.log_density({10, 10}) > a.log_density({45, 20}) + 20);
  CHECK(a.log_density({80, 30}) == b.log_density({80, 30}));
  CHECK(std::isfinite(a.log_density({1e6f, -1e6f})));
  // a component below min_weight is dropped
  Mix c;
  c.fit(x, 2, 8, 4.0f, 20000, 0.3);
  CHECK(c.components() == 1);
  // no samples: empty; one distinct sample: one component, finite everywhere
  Mix empty;
  empty.fit({}, 3);
  CHECK(empty.empty());
  CHECK(empty.log_density({0, 0}) == -std::numeric_limits<double>::infinity());
  Mix same;
  same.fit(std::vector<Mix::Feature>(50, Mix::Feature{5, 5}), 4);
  CHECK(same.components() == 1);
  CHECK(std::isfinite(same.log_density({5, 5})));
}

TEST_CASE("fill_holes and keep_strongest_region", "[init]") {
  abcm::init::Mask m;
  m.width = 12;
  m.height = 10;
  m.data.assign(120, 0);
  auto set = [&](int u, int v) { m.data[std::size_t(v * m.width + u)] = 1; };
  for (int v = 1; v <= 6; ++v)
    for (int u = 1; u <= 6; ++u)
      if (u == 1 || u == 6 || v == 1 || v == 6) set(u, v);  // a closed ring: a hole inside
  for (int v = 0; v < 10; ++v)
    set(10, v);  // a bar from top to bottom
  abcm::init::Mask filled = m;
  abcm::init::fill_holes(filled);
  CHECK(filled.at(3, 3) == 1);  // the ring's inside
  CHECK(filled.at(8, 3) == 0);  // between ring and bar, joined to the border
  CHECK(filled.at(11, 5) == 0);
  // the bar reaches the top and bottom rows, the ring alone does not
  CHECK(abcm::init::touches_border(m));
  abcm::init::Mask ring_only = m;
  for (int v = 0; v < 10; ++v)
    ring_only.data[std::size_t(v * m.width + 10)] = 0;
  CHECK_FALSE(abcm::init::touches_border(ring_only));
  // the larger ring (20 pixels) against the bar (10 pixels) that stands out 3 times as much
  std::vector<float> w(120, 1.0f);
  for (int v = 0; v < 10; ++v)
    w[std::size_t(v * m.width + 10)] = 3.0f;
  abcm::init::Mask strongest = m;
  CHECK(abcm::init::keep_strongest_region(strongest, w) == 10);
  CHECK(strongest.at(10, 4) == 1);
  CHECK(strongest.at(1, 1) == 0);
  abcm::init::Mask largest = m;
  CHECK(abcm::init::keep_largest_region(largest) == 20);
  CHECK(largest.at(1, 1) == 1);
  CHECK_THROWS_AS(abcm::init::keep_strongest_region(strongest, std::vector<float>(3)),
                  std::invalid_argument);
  abcm::init::Mask bad;
  bad.width = 4;
  bad.height = 4;
  CHECK_THROWS_AS(abcm::init::fill_holes(bad), std::invalid_argument);
}

TEST_CASE("segment_by_colour: garments on a wooden floor under uneven light", "[init][sim]") {
  // a low-contrast beige leg warmer (the floor's own hue), a light grey skirt, a small dark
  // cap (smaller than a floor board: the seed must not be a board of another tone) and white
  // shorts, child and adult sizes
  struct Case {
    const char* category;
    const char* size;
    std::uint64_t seed;
    Eigen::Vector3d colour;
  };
  const Case cases[] = {{"leg_warmer", "child", 91, {0.80, 0.70, 0.55}},
                        {"skirt", "adult", 92, {0.74, 0.74, 0.74}},
                        {"cap", "adult", 93, {0.16, 0.22, 0.42}},
                        {"shorts", "child", 94, {0.93, 0.93, 0.90}}};
  for (const auto& c : cases) {
    const auto p = wood_photo(c.category, c.size, c.seed, c.colour);
    const auto mask =
        abcm::init::segment_by_colour(int(p.image.width), int(p.image.height), p.image.data);
    const double iou = abcm::init::mask_iou(mask, p.truth);
    std::size_t extra = 0, missed = 0;
    for (std::size_t i = 0; i < mask.data.size(); ++i) {
      extra += mask.data[i] && !p.truth.data[i];
      missed += !mask.data[i] && p.truth.data[i];
    }
    INFO(c.category << " (" << c.size << ", seed " << c.seed << "): IoU " << iou << ", " << extra
                    << " pixels too many, " << missed << " missed");
    CHECK(iou > 0.9);
  }
}

TEST_CASE("segment_by_colour: plain, tiny and bad images", "[init]") {
  const int W = 64, H = 48;
  // nothing stands out of a uniform floor: an empty mask, no error
  std::vector<std::uint8_t> plain(std::size_t(W * H * 3), 180);
  std::size_t count = 0;
  for (auto d : abcm::init::segment_by_colour(W, H, plain).data)
    count += d;
  CHECK(count == 0);
  // a dark square on noise-free light floor
  std::vector<std::uint8_t> square = plain;
  for (int v = 16; v < 32; ++v)
    for (int u = 20; u < 44; ++u)
      for (int k = 0; k < 3; ++k)
        square[std::size_t(3 * (v * W + u) + k)] = 30;
  const auto m = abcm::init::segment_by_colour(W, H, square);
  count = 0;
  for (auto d : m.data)
    count += d;
  CHECK(count == Approx(16 * 24).margin(40));
  CHECK(m.at(30, 24) == 1);
  CHECK(m.at(5, 5) == 0);
  // sizes that do not match, an image smaller than its border, bad settings
  CHECK_THROWS_AS(abcm::init::segment_by_colour(W, H + 1, plain), std::invalid_argument);
  CHECK_THROWS_AS(abcm::init::segment_by_colour(10, 10, std::vector<std::uint8_t>(300, 0)),
                  std::invalid_argument);
  abcm::init::SegmentationSettings bad;
  bad.colour_cell = -1;
  CHECK_THROWS_AS(abcm::init::segment_by_colour(W, H, plain, bad), std::invalid_argument);
}
