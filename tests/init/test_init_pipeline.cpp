// SPDX-License-Identifier: BSD-3-Clause
// The whole initialisation pipeline (issue 13): GrabCut and the colour models, Table I
// measures, mask overlap, the debug overlay, and the real CloPeMa image through both paths.
#include <abcm/init.hpp>
#include <abcm/io.hpp>
#include <abcm/sim.hpp>
#include <array>
#include <catch2/catch.hpp>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <random>

using abcm::Index;

namespace {

std::vector<abcm::init::GarmentPrior> all_priors() {
  std::vector<abcm::init::GarmentPrior> priors;
  for (const auto& c : abcm::sim::garment_categories())
    for (const char* size : {"child", "adult"})
      priors.push_back(
          abcm::init::prior_from_template(abcm::sim::load_shipped_template<double>(c, size)));
  return priors;
}

abcm::init::RgbdInitSettings with_method(abcm::init::SegmentationMethod m) {
  abcm::init::RgbdInitSettings s;
  s.method = m;
  return s;
}

// The methods a test runs: the colour models always, GrabCut when built with OpenCV.
std::vector<abcm::init::SegmentationMethod> methods() {
  std::vector<abcm::init::SegmentationMethod> m{abcm::init::SegmentationMethod::ColourModels};
  if (abcm::init::grabcut_available()) m.push_back(abcm::init::SegmentationMethod::Auto);
  return m;
}

}  // namespace

TEST_CASE("Table I measures: segment errors, IoU, polygon masks, running statistics", "[init]") {
  const auto e = abcm::init::segment_error(Eigen::Vector2d(0, 0), Eigen::Vector2d(4, 0),
                                           Eigen::Vector2d(1, 1), Eigen::Vector2d(1, 4));
  CHECK(e.position == Approx(std::hypot(1.0, 2.5)));
  CHECK(e.length == Approx(1.0));
  CHECK(e.orientation == Approx(EIGEN_PI / 2));
  // undirected: a reversed segment has no orientation error
  CHECK(abcm::init::segment_error(Eigen::Vector2d(0, 0), Eigen::Vector2d(2, 2),
                                  Eigen::Vector2d(3, 3), Eigen::Vector2d(1, 1))
            .orientation == Approx(0).margin(1e-7));
  Eigen::Matrix2Xd square(2, 4);
  square << 2, 12, 12, 2, 3, 3, 13, 13;
  const auto m = abcm::init::polygon_mask(square, 20, 20);
  std::size_t count = 0;
  for (auto v : m.data)
    count += v;
  CHECK(count == 11 * 10);  // columns 2..12, rows 3..12 (half-open in v)
  auto shifted = square;
  shifted.row(0).array() += 5;
  const auto m2 = abcm::init::polygon_mask(shifted, 20, 20);
  CHECK(abcm::init::mask_iou(m, m) == Approx(1));
  CHECK(abcm::init::mask_iou(m, m2) == Approx(6.0 * 10 / (11 * 10 + 5 * 10 - 0)).epsilon(0.05));
  abcm::init::Mask small;
  small.width = small.height = 3;
  small.data.assign(9, 0);
  CHECK_THROWS_AS(abcm::init::mask_iou(m, small), std::invalid_argument);
  CHECK_THROWS_AS(abcm::init::polygon_mask(square.leftCols(2), 20, 20), std::invalid_argument);
  abcm::init::RunningStats s;
  for (double x : {1.0, 2.0, 3.0, 4.0})
    s.add(x);
  CHECK(s.mean() == Approx(2.5));
  CHECK(s.sd() == Approx(std::sqrt(1.25)));
}

TEST_CASE("GrabCut refines a poor pre-segmentation (or says it is not built)", "[init]") {
  const int W = 160, H = 120;
  std::vector<std::uint8_t> rgb(std::size_t(W) * H * 3);
  std::mt19937 rng(3);
  std::normal_distribution<double> noise(0, 12);
  abcm::init::Mask truth, initial;
  truth.width = initial.width = W;
  truth.height = initial.height = H;
  truth.data.assign(std::size_t(W) * H, 0);
  initial.data = truth.data;
  for (int v = 0; v < H; ++v)
    for (int u = 0; u < W; ++u) {
      const std::size_t p = std::size_t(v) * W + u;
      // a grey-beige garment (ellipse) on light wood with stripes: low contrast
      const bool in = std::pow((u - 80) / 50.0, 2) + std::pow((v - 60) / 35.0, 2) < 1;
      truth.data[p] = in;
      const double base[3] = {in ? 150.0 : 190.0 + 15 * std::sin(u * 0.3),
                              in ? 140.0 : 160.0 + 10 * std::sin(u * 0.3), in ? 150.0 : 120.0};
      for (int k = 0; k < 3; ++k)
        rgb[3 * p + k] = std::uint8_t(std::clamp(base[k] + noise(rng), 0.0, 255.0));
      // the pre-segmentation: a box around the centre, too small and shifted
      initial.data[p] = (u > 45 && u < 120 && v > 35 && v < 90) ? 1 : 0;
    }
  if (!abcm::init::grabcut_available()) {
    CHECK_THROWS_AS(abcm::init::grabcut_refine(initial, rgb), std::logic_error);
    return;
  }
  abcm::init::GrabCutSettings gs;
  gs.band = 20;
  const auto refined = abcm::init::grabcut_refine(initial, rgb, gs);
  const double before = abcm::init::mask_iou(initial, truth);
  const double after = abcm::init::mask_iou(refined, truth);
  INFO("IoU before " << before << ", after GrabCut " << after);
  CHECK(after > 0.9);
  CHECK(after > before + 0.05);
  CHECK_THROWS_AS(abcm::init::grabcut_refine(initial, std::vector<std::uint8_t>(5)),
                  std::invalid_argument);
}

TEST_CASE("pipeline on simulated RGB-D scenes: both segmentation paths", "[init][sim]") {
  const auto priors = all_priors();
  const auto& cats = abcm::sim::garment_categories();
  for (const auto method : methods()) {
    abcm::init::RunningStats pos_mm, iou;
    int correct = 0, runs = 0;
    std::string ran;
    for (std::size_t ci = 0; ci < cats.size(); ++ci) {
      abcm::sim::ScenarioOptions<double> so;
      so.background = ci % 2 ? abcm::sim::Background::Multicolor : abcm::sim::Background::Black;
      so.size = ci % 3 ? "child" : "adult";
      abcm::sim::Scenario<double> scene(cats[ci], "flat", 40 + ci, so);
      const auto frame = scene.render();
      const auto r = abcm::init::initialise_rgbd(abcm::init::rgbd_frame_from(frame, scene.camera()),
                                                 priors, with_method(method));
      ran = r.segmentation;
      ++runs;
      abcm::init::Mask truth = r.mask;
      for (std::size_t p = 0; p < truth.data.size(); ++p)
        truth.data[p] = frame.label.data[p] == abcm::sim::kLabelGarment;
      iou.add(abcm::init::mask_iou(r.mask, truth));
      INFO(cats[ci] << " classified as " << r.result.category << " (" << ran << ")");
      CHECK(r.result.category == cats[ci]);
      if (r.result.category != cats[ci]) continue;
      ++correct;
      for (std::size_t o = 0; o < r.result.openings.size(); ++o) {
        Eigen::Vector2d qa = Eigen::Vector2d::Zero(), qb = qa;
        REQUIRE(r.to_polygon_frame(frame.truth.openings[o].image_segment[0], qa));
        REQUIRE(r.to_polygon_frame(frame.truth.openings[o].image_segment[1], qb));
        pos_mm.add(1000 *
                   abcm::init::segment_error(r.result.openings[o].a, r.result.openings[o].b, qa, qb)
                       .position);
      }
    }
    CHECK(ran == (method == abcm::init::SegmentationMethod::Auto ? "grabcut" : "colour-models"));
    WARN(ran << ": " << correct << " / " << runs << " classified, mean opening position error "
             << pos_mm.mean() << " mm, mean mask IoU " << iou.mean());
    CHECK(iou.mean() > 0.9);
    CHECK(pos_mm.mean() < 15.0);
  }
}

TEST_CASE("debug overlay draws region, openings and skeleton; bad sizes throw", "[init]") {
  const auto priors = all_priors();
  abcm::sim::Scenario<double> scene("pants", "flat", 5);
  const auto frame = scene.render();
  const int W = int(frame.color.width), H = int(frame.color.height);
  const auto r =
      abcm::init::initialise_rgbd(abcm::init::rgbd_frame_from(frame, scene.camera()), priors);
  const auto& prior = priors[std::size_t(r.result.prior)];
  auto to_px = [&](const Eigen::Vector2d& q) { return r.to_pixel(q); };
  abcm::init::DebugOverlayStyle style;
  const auto img = abcm::init::draw_debug_overlay(W, H, frame.color.data, r.mask, r.polygon,
                                                  r.result, prior, to_px, style);
  REQUIRE(img.size() == frame.color.data.size());
  auto pixel = [&](const Eigen::Vector2d& p) {
    const std::size_t i =
        3 * (std::size_t(std::lround(p.y())) * W + std::size_t(std::lround(p.x())));
    return std::array<std::uint8_t, 3>{img[i], img[i + 1], img[i + 2]};
  };
  for (std::size_t k = 0; k < r.result.openings.size(); ++k) {
    const Eigen::Vector2d mid = to_px(0.5 * (r.result.openings[k].a + r.result.openings[k].b));
    const auto want = Index(k) == prior.entry ? style.entry : style.opening;
    CHECK(pixel(mid) == want);
  }
  CHECK(pixel(to_px(r.result.center)) == style.skeleton);
  // a region pixel far from every line is tinted, not replaced
  std::size_t tinted = 0;
  for (std::size_t p = 0; p < r.mask.data.size(); ++p)
    if (r.mask.data[p] && img[3 * p + 1] != frame.color.data[3 * p + 1]) ++tinted;
  CHECK(tinted > r.mask.data.size() / 100);
  CHECK_THROWS_AS(abcm::init::draw_debug_overlay(W, H - 1, frame.color.data, r.mask, r.polygon,
                                                 r.result, prior, to_px),
                  std::invalid_argument);
}

TEST_CASE("real CloPeMa pants through both segmentation paths", "[init][real]") {
  const char* env = std::getenv("ABCM_DATA_DIR");
  const std::string dir = std::string(env ? env : ABCM_TEST_DATA_DIR) + "/clopema/";
  if (!std::ifstream(dir + "cloC00023.png")) {
    WARN("skipped: real data not found in " << dir << " (set ABCM_DATA_DIR)");
    return;
  }
  const auto image = abcm::io::read_png8(dir + "cloC00023.png", 3);
  const auto annotation = abcm::io::read_yaml(dir + "cloA00023.yaml");
  const auto& poly = annotation.at("poly_c");
  REQUIRE(poly.size() == 7);
  Eigen::Matrix2Xd outline(2, Index(poly.size()));
  for (std::size_t i = 0; i < poly.size(); ++i)
    outline.col(Index(i)) << poly.at(i).at(std::size_t(0)).as_number(),
        poly.at(i).at(std::size_t(1)).as_number();
  const int W = int(image.width), H = int(image.height);
  const auto human = abcm::init::polygon_mask(outline, W, H);
  const std::array<std::array<Index, 2>, 3> marked{{{0, 1}, {3, 4}, {5, 6}}};
  const auto priors = all_priors();
  abcm::init::RgbdFrame<float> colour;  // colour only
  colour.width = W;
  colour.height = H;
  colour.colour = image.data.data();
  for (const auto method : methods()) {
    const auto r = abcm::init::initialise_rgbd(colour, priors, with_method(method));
    const double iou = abcm::init::mask_iou(r.mask, human);
    INFO(r.segmentation << ": classified as " << r.result.category << ", IoU " << iou);
    CHECK(iou > 0.85);
    CHECK(r.result.category == "pants");
    if (r.result.category != "pants") continue;
    abcm::init::RunningStats pos;
    for (const auto& o : r.result.openings) {
      const Eigen::Vector2d a = r.to_pixel(o.a), b = r.to_pixel(o.b);
      double best = 1e9;
      for (const auto& m : marked)
        best = std::min(
            best, abcm::init::segment_error(a, b, outline.col(m[0]), outline.col(m[1])).position);
      pos.add(best);
    }
    WARN("CloPeMa cloC00023 (" << r.segmentation << "): mask IoU against poly_c " << iou
                               << ", mean opening position error " << pos.mean() << " px");
    // issue 13: <= 8 px for both segmentation paths
    CHECK(pos.mean() <= 8.0);
  }
}
