// SPDX-License-Identifier: BSD-3-Clause
#include <abcm/init.hpp>
#include <abcm/io.hpp>
#include <abcm/sim.hpp>
#include <array>
#include <catch2/catch.hpp>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <limits>

using abcm::Index;

namespace {

Eigen::Matrix2Xd rotate_scale_shift(const Eigen::Matrix2Xd& P, double angle, double scale,
                                    const Eigen::Vector2d& t, Index start) {
  const Eigen::Matrix2d R = Eigen::Rotation2Dd(angle).toRotationMatrix();
  Eigen::Matrix2Xd Q(2, P.cols());
  for (Index i = 0; i < P.cols(); ++i)
    Q.col(i) = scale * R * P.col((i + start) % P.cols()) + t;
  return Q;
}

Eigen::Matrix2Xd pants_outline() {
  Eigen::Matrix2Xd P(2, 7);                       // a simple flat pair of pants, counter-clockwise
  P << -0.2, -0.05, 0.0, 0.05, 0.2, 0.17, -0.17,  //
      -0.5, -0.5, -0.1, -0.5, -0.5, 0.2, 0.2;
  return P;
}

}  // namespace

TEST_CASE("turning function distance: invariant to similarity and start vertex", "[init]") {
  const Eigen::Matrix2Xd A = pants_outline();
  const auto self = abcm::turning_function_distance(A, A);
  CHECK(self.distance < 1e-12);
  const Eigen::Matrix2Xd B = rotate_scale_shift(A, 0.7, 2.5, Eigen::Vector2d(3, -1), 3);
  const auto m = abcm::turning_function_distance(A, B);
  CHECK(m.distance < 1e-6);  // sqrt of a rounding-level variance
  CHECK(m.rotation == Approx(0.7).margin(1e-9));
  // the reference vertices correspond: B's vertex j is A's vertex (j + 3) mod n
  CHECK((m.reference_b + 3) % A.cols() == m.reference_a);
  // clockwise input gives the same distance
  const Eigen::Matrix2Xd Bcw = B.rowwise().reverse();
  CHECK(abcm::turning_function_distance(A, Bcw).distance < 1e-6);
  // repeated vertices are ignored
  Eigen::Matrix2Xd C(2, A.cols() + 1);
  C << A, A.col(A.cols() - 1);
  CHECK(abcm::turning_function_distance(A, C).distance < 1e-12);
}

TEST_CASE("turning function distance separates shapes and rejects bad input", "[init]") {
  Eigen::Matrix2Xd square(2, 4), rect(2, 4), tri(2, 3);
  square << 0, 1, 1, 0, 0, 0, 1, 1;
  rect << 0, 2, 2, 0, 0, 0, 1, 1;
  tri << 0, 1, 0, 0, 0, 1;
  const double d_sr = abcm::turning_function_distance(square, rect).distance;
  const double d_st = abcm::turning_function_distance(square, tri).distance;
  CHECK(d_sr > 0.1);
  CHECK(d_st > d_sr);
  CHECK(abcm::turning_function_distance(rect, square).distance == Approx(d_sr).epsilon(1e-9));
  Eigen::Matrix2Xd line(2, 3);
  line << 0, 1, 1, 0, 0, 0;
  CHECK_THROWS_AS(abcm::turning_function_distance(square, line.leftCols(2)), std::invalid_argument);
  square(0, 1) = std::numeric_limits<double>::quiet_NaN();
  CHECK_THROWS_AS(abcm::turning_function_distance(square, rect), std::invalid_argument);
}

TEST_CASE("opening search finds the template's openings on a deformed copy", "[init]") {
  const Eigen::Matrix2Xd T = pants_outline();
  // a similar copy with extra vertices along the waist and a small deformation
  Eigen::Matrix2Xd V(2, 9);
  V << -0.21, -0.05, 0.0, 0.05, 0.2, 0.17, 0.06, -0.06, -0.17,  //
      -0.5, -0.51, -0.1, -0.5, -0.5, 0.2, 0.201, 0.199, 0.2;
  const Eigen::Matrix2Xd Vt = rotate_scale_shift(V, -0.4, 1.3, Eigen::Vector2d(0.5, 0.2), 0);
  const auto m = abcm::turning_function_distance(T, Vt);
  // waist: template vertices 5 -> 6; left leg 0 -> 1
  const auto waist = abcm::init::find_opening(T, 5, 6, Vt, m);
  CHECK(waist.from == 5);
  CHECK(waist.to == 8);
  const auto leg = abcm::init::find_opening(T, 0, 1, Vt, m);
  CHECK(leg.from == 0);
  CHECK(leg.to == 1);
  CHECK_THROWS_AS(abcm::init::find_opening(T, 5, 5, Vt, m), std::invalid_argument);
}

TEST_CASE("mask to polygon: largest region, boundary, Douglas-Peucker", "[init]") {
  abcm::init::Mask mask;
  mask.width = 40;
  mask.height = 30;
  mask.data.assign(40 * 30, 0);
  for (int v = 5; v < 25; ++v)
    for (int u = 5; u < 35; ++u)
      mask.data[std::size_t(v * 40 + u)] = 1;
  mask.data[std::size_t(1 * 40 + 1)] = 1;  // a speck
  CHECK(abcm::init::keep_largest_region(mask) == 600);
  CHECK(mask.at(1, 1) == 0);
  const auto boundary = abcm::init::trace_boundary(mask);
  CHECK(boundary.cols() == 2 * (30 + 20) - 4);
  const auto poly = abcm::init::approximate_polygon(boundary, 0.5);
  CHECK(poly.cols() == 4);
  abcm::init::Mask empty;
  empty.width = empty.height = 4;
  empty.data.assign(16, 0);
  CHECK(abcm::init::keep_largest_region(empty) == 0);
  CHECK(abcm::init::trace_boundary(empty).cols() == 0);
}

TEST_CASE("initialisation on simulated flat garments: category and openings", "[init][sim]") {
  std::vector<abcm::init::GarmentPrior> priors;
  for (const auto& c : abcm::sim::garment_categories())
    priors.push_back(
        abcm::init::prior_from_template(abcm::sim::load_shipped_template<double>(c, "child")));
  double pos_sum = 0, len_sum = 0, ang_sum = 0;
  int segments = 0, correct = 0, runs = 0;
  for (const auto& category : abcm::sim::garment_categories())
    for (std::uint64_t seed : {1u, 2u}) {
      abcm::sim::ScenarioOptions<double> so;
      so.background = seed == 1 ? abcm::sim::Background::Black : abcm::sim::Background::Multicolor;
      abcm::sim::Scenario<double> scenario(category, "flat", seed, so);
      const auto frame = scenario.render();
      const auto& cam = scenario.camera();
      const int W = int(frame.cloud.width), H = int(frame.cloud.height);
      std::vector<float> heights(std::size_t(W) * std::size_t(H));
      for (Index p = 0; p < Index(heights.size()); ++p) {
        const Eigen::Vector3d x = frame.cloud.xyz.col(p);
        heights[std::size_t(p)] =
            x.allFinite() ? float((cam.rotation * x + cam.translation).z()) : NAN;
      }
      const auto mask = abcm::init::segment_garment(W, H, heights, frame.color.data);
      const auto boundary = abcm::init::trace_boundary(mask);
      REQUIRE(boundary.cols() > 20);
      Eigen::Matrix2Xd table(2, boundary.cols());
      const auto& k = cam.intrinsics;
      for (Index i = 0; i < boundary.cols(); ++i) {
        Eigen::Vector3d p = Eigen::Vector3d::Zero();
        REQUIRE(abcm::init::image_to_table(boundary(0, i), boundary(1, i), k.fx, k.fy, k.cx, k.cy,
                                           cam.rotation, cam.translation, p));
        table.col(i) = p.head<2>();
      }
      const auto polygon = abcm::init::approximate_polygon(table, 0.01);
      const auto r = abcm::init::initialise_polygon(polygon, priors);
      ++runs;
      INFO(category << " seed " << seed << " classified as " << r.category);
      correct += r.category == category ? 1 : 0;
      CHECK(r.category == category);
      if (r.category != category) continue;
      for (std::size_t o = 0; o < r.openings.size(); ++o) {
        const auto& truth = frame.truth.openings[o];
        auto to_px = [&](const Eigen::Vector2d& q) {
          return cam.project(cam.to_camera(Eigen::Vector3d(q.x(), q.y(), 0.0)));
        };
        const Eigen::Vector2d a = to_px(r.openings[o].a), b = to_px(r.openings[o].b);
        const Eigen::Vector2d ta = truth.image_segment[0], tb = truth.image_segment[1];
        const double pos = (0.5 * (a + b) - 0.5 * (ta + tb)).norm();
        const double len = std::abs((b - a).norm() - (tb - ta).norm());
        const double ang =
            std::acos(std::min(1.0, std::abs((b - a).normalized().dot((tb - ta).normalized()))));
        INFO(truth.name << ": position " << pos << " px, length " << len << " px, angle " << ang);
        CHECK(pos < 40.0);  // no gross failure; the means are checked below
        pos_sum += pos;
        len_sum += len;
        ang_sum += ang;
        ++segments;
      }
      // back-projection gives a model that satisfies its constraints after solving
      const auto geom = abcm::init::garment_geometry_on_table(r, priors[std::size_t(r.prior)], 32);
      abcm::Garment<double> garment(geom);
      garment.solve();
      CHECK(garment.store().positions().allFinite());
    }
  REQUIRE(segments > 0);
  const double pos_mean = pos_sum / segments, len_mean = len_sum / segments,
               ang_mean = ang_sum / segments * 180 / EIGEN_PI;
  WARN("initialisation on " << runs << " simulated flat garments: " << correct
                            << " classified correctly; opening position error " << pos_mean
                            << " px, length error " << len_mean << " px, orientation error "
                            << ang_mean << " deg (means)");
  CHECK(pos_mean < 8.0);
  CHECK(ang_mean < 8.0);
}

TEST_CASE("colour-only initialisation of the real CloPeMa pants against the human annotation",
          "[init][real]") {
  const char* env = std::getenv("ABCM_DATA_DIR");
  const std::string dir = std::string(env ? env : ABCM_TEST_DATA_DIR) + "/clopema/";
  if (!std::ifstream(dir + "cloC00023.png")) {
    WARN("skipped: real data not found in " << dir << " (set ABCM_DATA_DIR)");
    return;
  }
  const auto image = abcm::io::read_png8(dir + "cloC00023.png", 3);
  const auto annotation = abcm::io::read_yaml(dir + "cloA00023.yaml");
  REQUIRE(annotation.at("type").as_string() == "pants");
  const auto& poly = annotation.at("poly_c");
  REQUIRE(poly.size() == 7);
  auto landmark = [&](std::size_t i) {
    return Eigen::Vector2d(poly.at(i).at(std::size_t(0)).as_number(),
                           poly.at(i).at(std::size_t(1)).as_number());
  };
  // openings between landmark pairs (data/README.md): legs (0, 1), (3, 4), waist (5, 6)
  const std::array<std::array<std::size_t, 2>, 3> marked{{{0, 1}, {3, 4}, {5, 6}}};
  std::vector<abcm::init::GarmentPrior> priors;
  for (const auto& c : abcm::sim::garment_categories())
    for (const char* size : {"child", "adult"})
      priors.push_back(
          abcm::init::prior_from_template(abcm::sim::load_shipped_template<double>(c, size)));
  const auto mask = abcm::init::segment_by_colour(int(image.width), int(image.height), image.data);
  const auto boundary = abcm::init::trace_boundary(mask);
  REQUIRE(boundary.cols() > 100);
  // image coordinates have v pointing down: mirror to a y-up frame for matching
  Eigen::Matrix2Xd pts = boundary;
  pts.row(1) *= -1.0;
  const auto polygon = abcm::init::approximate_polygon(pts, 6.0);
  const auto r = abcm::init::initialise_polygon(polygon, priors);
  INFO("classified as " << r.category << " with " << polygon.cols() << " polygon vertices");
  CHECK(r.category == "pants");
  if (r.category != "pants") return;
  double pos_sum = 0;
  for (const auto& o : r.openings) {
    const Eigen::Vector2d a(o.a.x(), -o.a.y()), b(o.b.x(), -o.b.y());
    double best = 1e9;
    for (const auto& m : marked)
      best = std::min(best, (0.5 * (a + b) - 0.5 * (landmark(m[0]) + landmark(m[1]))).norm());
    INFO("opening centre " << (0.5 * (a + b)).transpose() << " is " << best
                           << " px from the nearest marked opening");
    CHECK(best < 60.0);
    pos_sum += best;
  }
  WARN("CloPeMa cloC00023: classified as " << r.category << ", mean opening position error "
                                           << pos_sum / double(r.openings.size())
                                           << " px (1280 x 1024 image)");
}
