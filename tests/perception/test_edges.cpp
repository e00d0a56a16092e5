// SPDX-License-Identifier: BSD-3-Clause
#include <abcm/perception.hpp>
#include <catch2/catch.hpp>
#include <cmath>
#include <limits>

#include "synthetic.hpp"

namespace ap = abcm::perception;

namespace {

// Annulus (inner 8 cm, outer 15 cm) 10 cm above a table at 1.2 m, seen from above.
std::vector<abcm_test::Annulus> ring_scene(const Eigen::Vector3d& centre = {0.0, 0.0, 1.1}) {
  return {{centre, Eigen::Vector3d::UnitZ(), 0.08, 0.15}};
}

}  // namespace

TEST_CASE("organized cloud views wrap memory without copying", "[perception][cloud]") {
  auto xyz = abcm_test::render(ring_scene(), 1.2, 64, 48);
  const auto cloud = ap::OrganizedCloud<float>::from_packed(xyz, 64, 48);
  CHECK(cloud.width() == 64);
  CHECK(cloud.height() == 48);
  CHECK(cloud.data(5, 7) == xyz.col(7 * 64 + 5).data());
  xyz(2, 7 * 64 + 5) = 2.5f;  // the view sees the user's change
  CHECK(cloud.point(5, 7)(2) == 2.5f);

  // A PCL PointXYZRGBA-like layout: 8 floats per point, colour bytes b, g, r, a at 16.
  struct alignas(16) Pcl {
    float x, y, z, pad;
    std::uint8_t b, g, r, a;
    float pad2[3];
  };
  static_assert(sizeof(Pcl) == 32, "layout");
  std::vector<Pcl> pts(6);
  for (int i = 0; i < 6; ++i)
    pts[std::size_t(i)] = Pcl{float(i), 0.f, 1.f, 1.f, 10, 20, std::uint8_t(30 + i), 255, {}};
  const auto pcl = ap::OrganizedCloud<float>::from_pcl_xyzrgba(pts.data(), 3, 2);
  CHECK(pcl.point(2, 1)(0) == 5.f);
  CHECK(int(pcl.colour(2, 1, 0)) == 35);
  CHECK(int(pcl.colour(2, 1, 2)) == 10);

  // Depth image + intrinsics: points are back-projected on access.
  std::vector<std::uint16_t> depth(64 * 48, 1000);
  depth[3] = 0;
  ap::PinholeIntrinsics<float> k{50.f, 50.f, 32.f, 24.f};
  ap::DepthImageCloud<float, std::uint16_t> dc(depth.data(), 64, 48, k, 0.001f);
  CHECK(dc.point(42, 24)(0) == Approx(0.2f));
  CHECK(dc.point(42, 24)(2) == Approx(1.0f));
  CHECK_FALSE(dc.valid(3, 0));
  const auto est = ap::estimate_intrinsics(dc);
  CHECK(est.fx == Approx(50.f).epsilon(1e-3));
  CHECK(est.cy == Approx(24.f).margin(1e-2));
  CHECK_THROWS_AS(ap::OrganizedCloud<float>(nullptr, 4, 4), std::invalid_argument);
}

TEMPLATE_TEST_CASE("edges: rims are depth edges, creases normal edges, flat areas none",
                   "[perception][edges]", float, double) {
  using S = TestType;
  const auto xyzf = abcm_test::render(ring_scene(), 1.2, 640, 480, 0.0015, 3);
  const Eigen::Matrix<S, 3, Eigen::Dynamic> xyz = xyzf.cast<S>();
  const auto cloud = ap::OrganizedCloud<S>::from_packed(xyz, 640, 480);
  ap::EdgeDetector<S> det;
  const ap::PinholeIntrinsics<S> k;
  det.detect(cloud, k);
  REQUIRE(det.edge_count() > 0);
  // Every edge point lies near one of the two rims (or is the table at the hole's
  // boundary, which is an occluded side and must not be reported).
  std::size_t inner = 0, outer = 0, other = 0;
  for (std::size_t e = 0; e < det.edge_count(); ++e) {
    const Eigen::Matrix<S, 3, 1> p = det.point(det.edges()[e]);
    const double r = std::hypot(double(p(0)), double(p(1)));
    if (std::abs(double(p(2)) - 1.1) < 0.02 && std::abs(r - 0.08) < 0.01)
      ++inner;
    else if (std::abs(double(p(2)) - 1.1) < 0.02 && std::abs(r - 0.15) < 0.01)
      ++outer;
    else
      ++other;
  }
  // the inner rim is 2 pi 0.08 m long, about 230 pixels at 1.1 m
  CHECK(inner > 200);
  CHECK(outer > 300);
  CHECK(other < det.edge_count() / 50);
  // flat, noisy surfaces have normals pointing at the camera
  const abcm::Index centre_table = 240 * 640 + 320;  // inside the hole: the table
  CHECK(det.normal(centre_table)(2) < S(-0.95));
  CHECK((det.label(centre_table) & ap::kHasNormal) != 0);
  CHECK(det.normal_count() > 250000);

  // A roof crease (two planes at +-30 degrees) is found by the normal-angle test.
  Eigen::Matrix<S, 3, Eigen::Dynamic> roof(3, 640 * 480);
  for (int v = 0; v < 480; ++v)
    for (int u = 0; u < 640; ++u) {
      const S dx = (S(u) - k.cx) / k.fx, dy = (S(v) - k.cy) / k.fy;
      // z = 1 + 0.577 |x|  (ridge along y, pointing away from the camera)
      const S t = S(1) / (S(1) - S(0.57735) * std::abs(dx));
      roof.col(v * 640 + u) << t * dx, t * dy, t;
    }
  det.detect(ap::OrganizedCloud<S>::from_packed(roof, 640, 480), k);
  std::size_t ridge = 0;
  for (std::size_t e = 0; e < det.edge_count(); ++e) {
    ridge += (std::abs(det.point(det.edges()[e])(0)) < S(0.02)) ? 1 : 0;
    CHECK((det.label(det.edges()[e]) & ap::kNormalEdge) != 0);
  }
  CHECK(ridge > 400);
  CHECK(ridge == det.edge_count());
}

TEST_CASE("edges: thresholds are metric, two threads agree, ROI matches full frame",
          "[perception][edges]") {
  // The same ring at 0.8 m and at 1.6 m: the rim is found at both depths.
  for (double z : {0.8, 1.6}) {
    const auto xyz = abcm_test::render(ring_scene({0.0, 0.0, z}), z + 0.1, 640, 480, 0.0015, 5);
    ap::EdgeDetector<float> det;
    det.detect(ap::OrganizedCloud<float>::from_packed(xyz, 640, 480), {});
    std::size_t inner = 0;
    for (std::size_t e = 0; e < det.edge_count(); ++e) {
      const auto p = det.point(det.edges()[e]);
      inner +=
          std::abs(std::hypot(p(0), p(1)) - 0.08f) < 0.01f && std::abs(p(2) - float(z)) < 0.02f;
    }
    const double expected = 2 * EIGEN_PI * 0.08 * 525 / z;  // rim length in pixels
    CHECK(double(inner) > 0.8 * expected);
  }
  const auto xyz = abcm_test::render(ring_scene(), 1.2, 640, 480, 0.0015, 9);
  const auto cloud = ap::OrganizedCloud<float>::from_packed(xyz, 640, 480);
  ap::EdgeDetector<float> one;
  ap::EdgeDetectorSettings<float> s2;
  s2.threads = 2;
  ap::EdgeDetector<float> two(s2);
  one.detect(cloud, {});
  two.detect(cloud, {});
  REQUIRE(one.edge_count() == two.edge_count());
  for (std::size_t e = 0; e < one.edge_count(); ++e)
    REQUIRE(one.edges()[e] == two.edges()[e]);
  // ROI: a rectangle around the hole only; its edges are exactly the full frame's there.
  const ap::PixelRect roi{250, 170, 390, 310};
  two.detect(cloud, {}, &roi, 1);
  std::size_t in_full = 0;
  for (std::size_t e = 0; e < one.edge_count(); ++e) {
    const int i = one.edges()[e], u = i % 640, v = i / 640;
    in_full += u >= roi.x0 && u < roi.x1 && v >= roi.y0 && v < roi.y1;
  }
  CHECK(two.edge_count(0) == in_full);
  CHECK(in_full > 200);
}

namespace {
// A 4 mm thick cloth disc of radius 0.1 m lying on a table 1 m from the camera.
constexpr double kDiscTable = 1.0;
Eigen::Matrix<float, 3, Eigen::Dynamic> flat_disc_scene() {
  return abcm_test::render({{{0.0, 0.0, kDiscTable - 0.004}, Eigen::Vector3d::UnitZ(), 0.0, 0.1}},
                           kDiscTable, 640, 480, 0.0005, 4);
}
}  // namespace

TEST_CASE("edges: the near-table parameter set finds the weak edge of flat cloth",
          "[perception][edges]") {
  // A 4 mm thick cloth disc lying on the table: too weak for the general parameters.
  const double table = kDiscTable;
  const auto xyz = flat_disc_scene();
  const auto cloud = ap::OrganizedCloud<float>::from_packed(xyz, 640, 480);
  auto count_rim = [&](const ap::EdgeDetector<float>& det) {
    std::size_t n = 0;
    for (std::size_t e = 0; e < det.edge_count(); ++e) {
      const auto p = det.point(det.edges()[e]);
      n += std::abs(std::hypot(p(0), p(1)) - 0.1f) < 0.01f;
    }
    return n;
  };
  ap::EdgeDetector<float> general;
  general.detect(cloud, {});
  ap::EdgeDetectorSettings<float> s;
  s.use_table = true;
  s.table = {Eigen::Vector3f(0, 0, float(table)), Eigen::Vector3f::UnitZ(), 0.f};
  ap::EdgeDetector<float> tabled(s);
  tabled.detect(cloud, {});
  CHECK(count_rim(general) < 50);
  CHECK(count_rim(tabled) > 120);  // a thinned rim of ~330 pixels
  CHECK((tabled.label(240 * 640 + 320) & ap::kNearTable) != 0);
}

TEST_CASE("edges: near the table the contour lies on the step, normal edges straddle it",
          "[perception][edges]") {
  // The same 4 mm cloth disc (radius 0.1 m): the contour edges of the near-table set lie on
  // its rim; normal-angle differences find the step at about `edge_radius` to either side.
  const double table = kDiscTable;
  const auto xyz = flat_disc_scene();
  const auto cloud = ap::OrganizedCloud<float>::from_packed(xyz, 640, 480);
  // mean |r - 0.1| and count of the edge points within 3 cm of the rim
  auto rim_offset = [&](const ap::EdgeDetector<float>& det, std::size_t& n) {
    double sum = 0;
    n = 0;
    for (std::size_t e = 0; e < det.edge_count(); ++e) {
      const auto p = det.point(det.edges()[e]);
      const double d = std::abs(std::hypot(double(p(0)), double(p(1))) - 0.1);
      if (d < 0.03) {
        sum += d;
        ++n;
      }
    }
    return n ? sum / double(n) : 1.0;
  };
  ap::EdgeDetectorSettings<float> s;
  s.use_table = true;
  // given pointing away from the camera: the detector turns it around
  s.table = {Eigen::Vector3f(0, 0, float(table)), Eigen::Vector3f::UnitZ(), 0.f};
  ap::EdgeDetector<float> contour(s);
  contour.detect(cloud, {});
  s.near_table.contour_height = 0.f;
  s.near_table.normal_edges = true;
  ap::EdgeDetector<float> normal(s);
  normal.detect(cloud, {});
  std::size_t nc = 0, nn = 0;
  const double off_contour = rim_offset(contour, nc), off_normal = rim_offset(normal, nn);
  INFO("contour: " << nc << " points, mean offset " << off_contour << " m; normal: " << nn
                   << " points, " << off_normal << " m");
  CHECK(nc > 250);  // one closed ring of ~330 pixels
  CHECK(off_contour < 0.003);
  CHECK(off_normal > 0.004);
  std::size_t labelled = 0;
  for (std::size_t e = 0; e < contour.edge_count(); ++e)
    labelled += (contour.label(contour.edges()[e]) & ap::kContourEdge) ? 1 : 0;
  CHECK(labelled == contour.edge_count());
}

TEST_CASE("edges: a contour edge's point lies on the step, not half a pixel inside the cloth",
          "[perception][edges]") {
  // The 4 mm cloth disc (radius 0.1 m): the last pixel of the cloth is on average half a
  // pixel (about 1 mm at 1 m) inside its outline; edge_point() moves contour edges half way
  // toward their neighbours beyond the step, along the table, and gives them the height of
  // the cloth two pixels inside (the depth smoothing lowers the outline's last pixels).
  const auto xyz = flat_disc_scene();
  const auto cloud = ap::OrganizedCloud<float>::from_packed(xyz, 640, 480);
  ap::EdgeDetectorSettings<float> s;
  s.use_table = true;
  s.table = {Eigen::Vector3f(0, 0, float(kDiscTable)), Eigen::Vector3f::UnitZ(), 0.f};
  struct Offsets {
    double at_pixel = 0, on_step = 0;          // mean signed radial offsets (< 0: inside)
    double height_pixel = 0, height_edge = 0;  // mean heights above the table
    int n = 0;
  };
  auto measure = [&](const ap::EdgeDetectorSettings<float>& settings) {
    ap::EdgeDetector<float> det(settings);
    det.detect(cloud, {});
    Offsets o;
    for (std::size_t e = 0; e < det.edge_count(); ++e) {
      const int i = det.edges()[e];
      if (!(det.label(i) & ap::kContourEdge)) continue;
      const Eigen::Vector3f p = det.point(i), q = det.edge_point(i);
      o.at_pixel += std::hypot(double(p(0)), double(p(1))) - 0.1;
      o.on_step += std::hypot(double(q(0)), double(q(1))) - 0.1;
      o.height_pixel += kDiscTable - double(p(2));
      o.height_edge += kDiscTable - double(q(2));
      ++o.n;
    }
    if (o.n > 0) {
      o.at_pixel /= o.n;
      o.on_step /= o.n;
      o.height_pixel /= o.n;
      o.height_edge /= o.n;
    }
    return o;
  };
  const Offsets o = measure(s);
  INFO("mean signed radial offset: pixel " << o.at_pixel << " m, edge point " << o.on_step
                                           << " m; heights " << o.height_pixel << " / "
                                           << o.height_edge << " m");
  REQUIRE(o.n > 250);
  // inside the cloth; the depth smoothing adds to the half pixel: the box filter lowers the
  // last pixel of the cloth below the contour height, so the contour is often one further in
  CHECK(o.at_pixel < -0.0005);
  // nearer the step by up to half a pixel (0.95 mm at 1 m; less where the outline runs
  // diagonally and two neighbours lie beyond it), never beyond it on average
  CHECK(o.on_step - o.at_pixel > 0.0006);
  CHECK(o.on_step - o.at_pixel < 0.001);
  CHECK(o.on_step < 0.0);
  // the height: nearer the cloth's 4 mm, raised by at most contour_max_raise
  CHECK(o.height_pixel < 0.0035);
  CHECK(o.height_edge > o.height_pixel + 0.0003);
  CHECK(o.height_edge < o.height_pixel + s.contour_max_raise + 1e-6);
  CHECK(o.height_edge < 0.0042);
  // without the raise the height is the pixel's own
  s.contour_max_raise = 0.f;
  const Offsets flat = measure(s);
  CHECK(flat.height_edge == Approx(flat.height_pixel).margin(1e-6));
  CHECK(flat.on_step == Approx(o.on_step).margin(1e-6));
  // off: the pixel's point
  s.subpixel_contour = false;
  ap::EdgeDetector<float> plain(s);
  plain.detect(cloud, {});
  const int i = plain.edges()[0];
  CHECK(plain.edge_point(i) == plain.point(i));
  s.contour_max_raise = -1.f;
  CHECK_THROWS_AS(ap::EdgeDetector<float>(s), std::invalid_argument);
}

TEST_CASE("edges: clouds full of NaN give no edges and no NaN normals counted",
          "[perception][edges]") {
  Eigen::Matrix<float, 3, Eigen::Dynamic> xyz(3, 640 * 480);
  xyz.setConstant(std::numeric_limits<float>::quiet_NaN());
  ap::EdgeDetector<float> det;
  det.detect(ap::OrganizedCloud<float>::from_packed(xyz, 640, 480), {});
  CHECK(det.edge_count() == 0);
  CHECK(det.normal_count() == 0);
  CHECK_THROWS_AS(det.detect(ap::OrganizedCloud<float>::from_packed(xyz, 640, 480),
                             ap::PinholeIntrinsics<float>{0.f, 0.f, 0.f, 0.f}),
                  std::invalid_argument);
}

#include <abcm/io/pcd.hpp>
#include <cstdlib>
#include <filesystem>
#include <random>

TEST_CASE("real Kinect recordings: normals and edge counts are non-trivial and stable",
          "[perception][edges][data]") {
  std::string dir = ABCM_TEST_DATA_DIR;
  if (const char* env = std::getenv("ABCM_DATA_DIR")) dir = env;
  dir += "/kinect";
  for (const char* name : {"grabber_frame_0.pcd", "table_scene_mug_stereo_textured.pcd"}) {
    const std::string path = dir + "/" + name;
    if (!std::filesystem::exists(path)) {
      WARN("real data not found, skipped: " << path << " (set ABCM_DATA_DIR)");
      continue;
    }
    auto cloud = abcm::io::read_pcd<float>(path);
    REQUIRE(cloud.width == 640);
    REQUIRE(cloud.height == 480);
    const auto view = ap::OrganizedCloud<float>::from_packed(cloud.xyz, cloud.width, cloud.height);
    const auto k = ap::estimate_intrinsics(view);
    CHECK(k.fx > 300.f);
    CHECK(k.fx < 1500.f);  // 525 (Kinect), 964 (the stereo "mug" scene)
    ap::EdgeDetector<float> det;
    det.detect(view, k);
    const std::size_t edges = det.edge_count(), normals = det.normal_count();
    INFO(name << ": " << edges << " edges, " << normals << " normals");
    CHECK(normals > 100000);
    CHECK(edges > 1000);
    CHECK(edges < normals / 5);
    // two threads and a second run give the same result
    ap::EdgeDetectorSettings<float> s2;
    s2.threads = 2;
    ap::EdgeDetector<float> two(s2);
    two.detect(view, k);
    CHECK(two.edge_count() == edges);
    det.detect(view, k);
    CHECK(det.edge_count() == edges);
    // stable under extra 0.3 mm depth noise: the count changes by less than 25 %
    std::mt19937 rng(5);
    std::normal_distribution<float> noise(0.f, 0.0003f);
    for (abcm::Index i = 0; i < cloud.xyz.cols(); ++i)
      if (std::isfinite(cloud.xyz(2, i))) cloud.xyz.col(i) *= 1.f + noise(rng) / cloud.xyz(2, i);
    det.detect(view, k);
    CHECK(std::abs(double(det.edge_count()) - double(edges)) < 0.25 * double(edges));
  }
}
