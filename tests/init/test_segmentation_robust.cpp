// SPDX-License-Identifier: BSD-3-Clause
// Issue 13: the segmentation against Kinect-like height noise, table regions coloured like
// the garment and the dark area beyond the table's edge; window-averaged heights; the size
// term that tells apart priors of the same shape.
#include <abcm/init.hpp>
#include <abcm/sim.hpp>
#include <catch2/catch.hpp>
#include <cmath>
#include <random>

using abcm::Index;

TEST_CASE("smooth_heights averages the known heights of each window", "[init]") {
  const int W = 9, H = 7;
  std::vector<float> h(std::size_t(W * H), 0.004f);
  h[std::size_t(3 * W + 4)] = NAN;  // an unknown pixel inside
  for (int u = 0; u < W; ++u)
    h[std::size_t(u)] = 0.010f;  // the first row is higher
  const auto s = abcm::init::smooth_heights(W, H, h, 1);
  // a window without the first row: every known height is 4 mm, the unknown one is ignored
  CHECK(s[std::size_t(3 * W + 4)] == Approx(0.004f));
  CHECK(s[std::size_t(5 * W + 1)] == Approx(0.004f));
  // the second row's window: three of nine pixels are 10 mm
  CHECK(s[std::size_t(W + 4)] == Approx((3 * 0.010 + 6 * 0.004) / 9).epsilon(1e-5));
  // the corner's window is clipped to 2 x 2 pixels
  CHECK(s[0] == Approx((2 * 0.010 + 2 * 0.004) / 4).epsilon(1e-5));
  const auto same = abcm::init::smooth_heights(W, H, h, 0);
  for (std::size_t p = 0; p < h.size(); ++p)
    CHECK((same[p] == h[p] || (std::isnan(same[p]) && std::isnan(h[p]))));
  // a window of unknown heights stays unknown
  std::vector<float> unknown(std::size_t(W * H), NAN);
  CHECK(std::isnan(abcm::init::smooth_heights(W, H, unknown, 2)[10]));
  CHECK_THROWS_AS(abcm::init::smooth_heights(W, H - 1, h, 1), std::invalid_argument);
  CHECK_THROWS_AS(abcm::init::smooth_heights(W, H, h, -1), std::invalid_argument);
}

TEST_CASE("segment_garment: noisy heights, a table patch of the garment's colour, the edge",
          "[init]") {
  // a 4 mm high garment on a table with 2.5 mm depth noise; to its right a table patch of
  // exactly the garment's colour; the bottom rows are beyond the table (black, no depth)
  const int W = 200, H = 150;
  const std::size_t n = std::size_t(W) * H;
  std::vector<float> heights(n);
  std::vector<std::uint8_t> rgb(3 * n);
  abcm::init::Mask truth;
  truth.width = W;
  truth.height = H;
  truth.data.assign(n, 0);
  std::mt19937 rng(11);
  std::normal_distribution<double> depth_noise(0, 0.0025), colour_noise(0, 6);
  for (int v = 0; v < H; ++v)
    for (int u = 0; u < W; ++u) {
      const std::size_t p = std::size_t(v) * W + std::size_t(u);
      const bool garment = u >= 40 && u < 110 && v >= 30 && v < 100;
      const bool patch = u >= 110 && u < 150 && v >= 40 && v < 90;
      const bool beyond = v >= 130;
      truth.data[p] = garment;
      heights[p] = beyond ? NAN : float((garment ? 0.004 : 0.0) + depth_noise(rng));
      const double base[3] = {garment || patch ? 40.0 : 16.0, garment || patch ? 120.0 : 16.0,
                              garment || patch ? 130.0 : 18.0};
      for (int k = 0; k < 3; ++k)
        rgb[3 * p + std::size_t(k)] =
            beyond ? 0 : std::uint8_t(std::clamp(base[k] + colour_noise(rng), 0.0, 255.0));
    }
  const auto mask = abcm::init::segment_garment(W, H, heights, rgb);
  const double iou = abcm::init::mask_iou(mask, truth);
  INFO("IoU " << iou);
  CHECK(iou > 0.93);
  std::size_t in_patch = 0, in_beyond = 0;
  for (int v = 0; v < H; ++v)
    for (int u = 0; u < W; ++u) {
      const bool m = mask.at(u, v);
      in_patch += m && u >= 115 && u < 150 && v >= 40 && v < 90;
      in_beyond += m && v >= 130;
    }
  CHECK(in_patch < 20);  // at most the averaging window's reach along the shared edge
  CHECK(in_beyond == 0);
  if (abcm::init::grabcut_available()) {  // GrabCut keeps it (sure background on the table)
    const auto smoothed = abcm::init::smooth_heights(W, H, heights, 3);
    const auto refined = abcm::init::grabcut_refine(mask, rgb, {}, &smoothed, 0.002);
    CHECK(abcm::init::mask_iou(refined, truth) > 0.93);
  }
}

TEST_CASE("the size term tells apart priors of the same shape and different size", "[init]") {
  std::vector<abcm::init::GarmentPrior> priors;
  for (const char* size : {"child", "adult"})  // the adult cap is the child's, 1.15 times larger
    priors.push_back(
        abcm::init::prior_from_template(abcm::sim::load_shipped_template<double>("cap", size)));
  abcm::init::OpeningSearchSettings s;
  s.size_weight = 0.1;
  for (std::size_t k = 0; k < 2; ++k) {
    const Eigen::Matrix2Xd polygon = 1.03 * priors[k].outline;  // slightly larger
    const auto r = abcm::init::initialise_polygon(polygon, priors, s);
    CHECK(r.prior == Index(k));
    for (std::size_t j = 0; j < 2; ++j) {
      const double ratio = std::pow(1.03, 2) * std::pow(j == k ? 1.0 : (j ? 1 / 1.15 : 1.15), 2);
      const double d = abcm::turning_function_distance(priors[j].outline, polygon).distance;
      CHECK(r.scores[j] == Approx(d + 0.1 * std::pow(std::log(ratio), 2)).epsilon(1e-3));
    }
    // without it the scores are the turning distances alone, closer to each other than the
    // size term of a factor 1.15 in scale (0.1 log(1.15^2)^2 = 0.0078) sets them apart
    const auto plain = abcm::init::initialise_polygon(polygon, priors);
    CHECK(std::abs(plain.scores[0] - plain.scores[1]) < 0.1 * std::pow(std::log(1.15 * 1.15), 2));
  }
}
