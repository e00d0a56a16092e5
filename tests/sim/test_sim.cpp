// SPDX-License-Identifier: BSD-3-Clause
// Tests of abcm::sim: templates, meshes, camera and rendering, noise, cloth, scenarios and
// ground truth.
#include <abcm/sim.hpp>
#include <catch2/catch.hpp>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <set>
#include <string>

using namespace abcm;
using namespace abcm::sim;

namespace {

std::string template_dir() {
  return std::string(ABCM_SOURCE_DIR) + "/share/abcm/templates";
}

GarmentTemplate<double> shipped(const std::string& cat, const std::string& size = "child") {
  return load_shipped_template<double>(cat, size, template_dir());
}

// A camera at height `h` looking straight down at the table centre.
template <class Scalar>
Camera<Scalar> camera_down(Scalar h) {
  return Camera<Scalar>::look_at(Vec3<Scalar>(Scalar(0), Scalar(0), h), Vec3<Scalar>::Zero(),
                                 Vec3<Scalar>::UnitY());
}

double mean_of(const std::vector<double>& v) {
  double s = 0;
  for (double x : v)
    s += x;
  return s / double(v.size());
}

double std_of(const std::vector<double>& v) {
  const double m = mean_of(v);
  double s = 0;
  for (double x : v)
    s += (x - m) * (x - m);
  return std::sqrt(s / double(v.size()));
}

bool has_label_near(const LabelImage& l, double u, double v, int radius, std::uint8_t label,
                    bool equal) {
  const int cu = int(std::lround(u)), cv = int(std::lround(v));
  for (int y = cv - radius; y <= cv + radius; ++y)
    for (int x = cu - radius; x <= cu + radius; ++x) {
      if (x < 0 || y < 0 || x >= l.width || y >= l.height) continue;
      if ((l(x, y) == label) == equal) return true;
    }
  return false;
}

}  // namespace

TEST_CASE("shipped templates load, validate and round-trip", "[sim][template]") {
  for (const auto& cat : garment_categories())
    for (const char* size : {"child", "adult"}) {
      INFO(cat << " " << size);
      const auto t = shipped(cat, size);
      CHECK(t.category == cat);
      CHECK(t.size == size);
      CHECK(t.format_version == kTemplateFormatVersion);
      CHECK(template_problem(t).empty());
      CHECK(t.entry_index() >= 0);
      CHECK(t.branches.size() == t.openings.size());
      const auto back = template_from_json<double>(io::parse_json(template_to_json(t).dump(2)));
      CHECK(back.outline.isApprox(t.outline));
      CHECK(back.openings.size() == t.openings.size());
    }
  const std::map<std::string, std::size_t> openings{
      {"leg_warmer", 2}, {"pants", 3},   {"shorts", 3}, {"skirt", 2},
      {"t_shirt", 4},    {"sweater", 4}, {"cap", 1}};
  for (const auto& [cat, n] : openings)
    CHECK(shipped(cat).openings.size() == n);
}

TEST_CASE("malformed templates are rejected naming file, line and problem", "[sim][template]") {
  const std::string path = "abcm_test_bad_template.json";
  auto write = [&](const std::string& text) { std::ofstream(path) << text; };
  const std::string head =
      "{\n  \"format\": \"abcm-garment-template\",\n  \"format_version\": 1,\n"
      "  \"category\": \"x\",\n  \"size\": \"child\",\n"
      "  \"outline\": [[0, 0], [1, 0], [1, 1], [0, 1]],\n";
  const std::string tail =
      "  \"entry_opening\": \"top\",\n"
      "  \"skeleton\": {\"center\": [0.5, 0.5], \"branches\": []}\n}\n";
  // vertex index out of range, on line 7
  write(head + "  \"openings\": [{\"name\": \"top\", \"from\": 2, \"to\": 9}],\n" + tail);
  try {
    (void)load_template<double>(path);
    FAIL("accepted a bad vertex index");
  } catch (const io::IoError& e) {
    const std::string msg = e.what();
    CHECK(msg.find(path) != std::string::npos);
    CHECK(msg.find(":7:") != std::string::npos);
    CHECK(msg.find("out of range") != std::string::npos);
  }
  // clockwise outline
  write(
      "{\n  \"format\": \"abcm-garment-template\",\n  \"format_version\": 1,\n"
      "  \"category\": \"x\",\n  \"size\": \"child\",\n"
      "  \"outline\": [[0, 0], [0, 1], [1, 1], [1, 0]],\n" +
      std::string("  \"openings\": [{\"name\": \"top\", \"from\": 1, \"to\": 2}],\n") + tail);
  CHECK_THROWS_WITH(load_template<double>(path),
                    Catch::Contains("counter-clockwise") && Catch::Contains(":6:"));
  // unknown entry opening, newer version, syntax error
  write(head + "  \"openings\": [{\"name\": \"top\", \"from\": 2, \"to\": 3}],\n" +
        "  \"entry_opening\": \"waist\",\n  \"skeleton\": {\"center\": [0.5, 0.5], \"branches\": "
        "[]}\n}\n");
  CHECK_THROWS_WITH(load_template<double>(path), Catch::Contains("entry_opening 'waist'"));
  write(head + "  \"openings\": [{\"name\": \"top\", \"from\": 2, \"to\": 3}],\n" + tail);
  CHECK_NOTHROW(load_template<double>(path));
  write("{\"format\": \"abcm-garment-template\", \"format_version\": 99}");
  CHECK_THROWS_WITH(load_template<double>(path), Catch::Contains("unsupported format_version"));
  write("{\"format\": \"abcm-garment-template\",\n \"format_version\": 1,, }");
  CHECK_THROWS_WITH(load_template<double>(path), Catch::Contains(path + ":2:"));
  CHECK_THROWS_AS(load_template<double>("no_such_template.json"), io::IoError);
  std::remove(path.c_str());
}

TEST_CASE("garment meshes: closed opening loops matching the template segments", "[sim][mesh]") {
  for (const auto& cat : garment_categories()) {
    INFO(cat);
    const auto t = shipped(cat);
    const auto mesh = make_garment_mesh(t);
    // topology: a sphere with one hole per opening
    const long chi =
        long(mesh.vertex_count()) - long(mesh.edges.size()) + long(mesh.triangles.size());
    CHECK(chi == 2 - long(t.openings.size()));
    std::map<std::pair<Index, Index>, int> uses;
    for (const auto& tr : mesh.triangles)
      for (int e = 0; e < 3; ++e) {
        Index a = tr[std::size_t(e)], b = tr[std::size_t((e + 1) % 3)];
        if (a > b) std::swap(a, b);
        ++uses[{a, b}];
      }
    std::set<std::pair<Index, Index>> boundary;
    for (const auto& [e, n] : uses) {
      CHECK(n <= 2);
      if (n == 1) boundary.insert(e);
    }
    std::size_t loop_edges = 0;
    for (std::size_t k = 0; k < t.openings.size(); ++k) {
      const auto& loop = mesh.opening_loops[k];
      REQUIRE(loop.size() >= 8);
      loop_edges += loop.size();
      // closed: consecutive loop vertices (and last -> first) are boundary edges of the mesh
      for (std::size_t i = 0; i < loop.size(); ++i) {
        Index a = loop[i], b = loop[(i + 1) % loop.size()];
        if (a > b) std::swap(a, b);
        CHECK(boundary.count({a, b}) == 1);
      }
      // flat: every loop vertex lies on the template's opening path; the ends are t_a and t_b
      const auto path = t.opening_path(k);
      for (Index v : loop) {
        double best = 1e9;
        for (std::size_t e = 0; e + 1 < path.size(); ++e)
          best = std::min(
              best, sim::detail::point_segment_distance(mesh.uv.col(v), t.outline.col(path[e]),
                                                        t.outline.col(path[e + 1])));
        CHECK(best < 1e-9);
      }
      CHECK((mesh.uv.col(mesh.opening_ends[k][0]) - t.outline.col(t.openings[k].from)).norm() <
            1e-12);
      CHECK((mesh.uv.col(mesh.opening_ends[k][1]) - t.outline.col(t.openings[k].to)).norm() <
            1e-12);
      CHECK(loop.front() == mesh.opening_ends[k][0]);
      // the loop normal (Eq. 14) points into the garment: towards the skeleton centre
      Points3<double> rest(3, Index(loop.size()));
      for (std::size_t i = 0; i < loop.size(); ++i)
        rest.col(Index(i)) = mesh.rest.col(loop[i]);
      const Vec3<double> n = polygon_normal(rest);
      const Eigen::Vector2d mid =
          0.5 * (t.outline.col(t.openings[k].from) + t.outline.col(t.openings[k].to));
      CHECK(n.head<2>().dot(t.skeleton_center - mid) > 0.0);
    }
    CHECK(loop_edges == boundary.size());  // the openings are the only holes
  }
}

TEST_CASE("resolution and seeded size/shape variation", "[sim][mesh]") {
  const auto t = shipped("pants");
  MeshOptions<double> coarse, fine;
  coarse.resolution = 0.04;
  fine.resolution = 0.015;
  CHECK(make_garment_mesh(t, fine).vertex_count() >
        2 * make_garment_mesh(t, coarse).vertex_count());
  const auto a = vary_template(t, 5), b = vary_template(t, 5), c = vary_template(t, 6);
  CHECK(a.outline == b.outline);
  CHECK(!(a.outline == c.outline));
  CHECK(template_problem(a).empty());
  const double w0 = t.outline.row(0).maxCoeff() - t.outline.row(0).minCoeff();
  const double w1 = c.outline.row(0).maxCoeff() - c.outline.row(0).minCoeff();
  CHECK(std::abs(w1 / w0 - 1.0) < 0.15);
  CHECK_THROWS_AS(make_garment_mesh(t, MeshOptions<double>{0.0, 0.004, 8}), std::invalid_argument);
}

TEMPLATE_TEST_CASE("a rendered plane at a known distance has that depth", "[sim][render]", float,
                   double) {
  using S = TestType;
  for (S h : {S(0.7), S(1.2), S(2.0)}) {
    const auto cam = camera_down(h);
    TableSettings<S> table;
    table.half_x = table.half_y = S(5);
    Renderer<S> r(cam, table);
    RenderBuffers buf;
    r.begin(buf);
    r.finish(buf);
    for (int y = 0; y < 480; y += 37)
      for (int x = 0; x < 640; x += 41) {
        REQUIRE(buf.label(x, y) == kLabelTable);
        CHECK(buf.depth(y, x) == Approx(double(h)).epsilon(1e-5));
      }
  }
  // a table of finite size: nothing (NaN) beyond it
  const auto cam = camera_down(S(1));
  TableSettings<S> small;
  small.half_x = small.half_y = S(0.1);
  Renderer<S> r(cam, small);
  RenderBuffers buf;
  r.begin(buf);
  r.finish(buf);
  CHECK(std::isnan(buf.depth(5, 5)));
  CHECK(buf.label(5, 5) == kLabelNone);
  CHECK(buf.depth(240, 320) == Approx(1.0).epsilon(1e-5));
}

TEST_CASE("a rendered mesh projects where the camera model says", "[sim][render]") {
  const auto cam = Camera<double>::kinect_above_table();
  Renderer<double> r(cam);
  // a tilted quad above the table
  Points3<double> v(3, 4);
  v << -0.1, 0.12, 0.1, -0.08,  //
      -0.05, -0.07, 0.1, 0.09,  //
      0.05, 0.08, 0.15, 0.12;
  const std::vector<std::array<Index, 3>> tris{{0, 1, 2}, {0, 2, 3}};
  RenderBuffers buf;
  r.begin(buf);
  r.draw(buf, v, tris, Vec3<double>(0.5, 0.5, 0.5), kLabelGarment);
  r.finish(buf);
  const auto uv = cam.project_all(cam.points_to_camera(v));
  double umin = 1e9, umax = -1e9, vmin = 1e9, vmax = -1e9;
  int count = 0;
  for (int y = 0; y < 480; ++y)
    for (int x = 0; x < 640; ++x)
      if (buf.label(x, y) == kLabelGarment) {
        ++count;
        umin = std::min(umin, double(x));
        umax = std::max(umax, double(x));
        vmin = std::min(vmin, double(y));
        vmax = std::max(vmax, double(y));
      }
  REQUIRE(count > 100);
  CHECK(umin == Approx(uv.row(0).minCoeff()).margin(1.0));
  CHECK(umax == Approx(uv.row(0).maxCoeff()).margin(1.0));
  CHECK(vmin == Approx(uv.row(1).minCoeff()).margin(1.0));
  CHECK(vmax == Approx(uv.row(1).maxCoeff()).margin(1.0));
  // depth at pixels inside triangle 0 equals the ray / triangle-plane intersection
  const Vec3<double> a = cam.to_camera(Vec3<double>(v.col(0))),
                     b = cam.to_camera(Vec3<double>(v.col(1))),
                     c = cam.to_camera(Vec3<double>(v.col(2)));
  const Vec3<double> n = (b - a).cross(c - a);
  const Eigen::Vector2d centroid = (uv.col(0) + uv.col(1) + uv.col(2)) / 3.0;
  const int px = int(std::lround(centroid.x())), py = int(std::lround(centroid.y()));
  const Vec3<double> ray = cam.unproject(px, py, 1.0);
  const double z = n.dot(a) / n.dot(ray);
  CHECK(buf.depth(py, px) == Approx(z).epsilon(1e-5));
  CHECK(buf.label(px, py) == kLabelGarment);
  // the quad hides the table behind it
  CHECK(buf.depth(py, px) < r.camera().to_camera(Vec3<double>(0, 0, 0)).z());
}

TEST_CASE("measured depth noise matches the Kinect model", "[sim][noise]") {
  for (double h : {0.8, 1.5, 2.5}) {
    INFO("distance " << h);
    const auto cam = camera_down(h);
    TableSettings<double> table;
    table.half_x = table.half_y = 10;
    Renderer<double> r(cam, table);
    for (bool quantize : {false, true}) {
      KinectNoise<double> noise;
      noise.quantize = quantize;
      noise.random_dropout = 0;
      RenderBuffers buf;
      r.begin(buf);
      r.finish(buf);
      apply_kinect_noise(buf, noise, 42);
      std::vector<double> err;
      for (Index i = 0; i < buf.depth.size(); ++i)
        if (std::isfinite(buf.depth.data()[i])) err.push_back(buf.depth.data()[i] - h);
      REQUIRE(err.size() > 300000);
      const double sigma = noise.axial_sigma(h);
      const double q = noise.quantization_step(h);
      const double expected = quantize ? std::sqrt(sigma * sigma + q * q / 12.0) : sigma;
      CHECK(std_of(err) == Approx(expected).epsilon(quantize ? 0.1 : 0.03));
      CHECK(std::abs(mean_of(err)) < 0.1 * sigma + 0.002 * h * h);
    }
  }
  KinectNoise<double> k;
  CHECK(k.axial_sigma(0.4) == Approx(0.0012));
  CHECK(k.axial_sigma(1.4) == Approx(0.0012 + 0.0019));
  CHECK(k.quantize_depth(1.0) == Approx(1.0).margin(k.quantization_step(1.0)));
}

TEST_CASE("silhouettes lose pixels, interiors do not", "[sim][noise]") {
  const auto cam = Camera<double>::kinect_above_table();
  Renderer<double> r(cam);
  Points3<double> v(3, 4);    // a square 20 cm above the table
  v << -0.1, 0.1, 0.1, -0.1,  //
      -0.1, -0.1, 0.1, 0.1,   //
      0.2, 0.2, 0.2, 0.2;
  struct {
    LabelImage label;
    DepthImage depth;
  } f;
  RenderBuffers buf;
  r.begin(buf);
  r.draw(buf, v, {{0, 1, 2}, {0, 2, 3}}, Vec3<double>(0.5, 0.5, 0.5), kLabelGarment);
  r.finish(buf);
  KinectNoise<double> noise;
  noise.random_dropout = 0;
  apply_kinect_noise(buf, noise, 7);
  f.label = buf.label;
  f.depth = buf.depth;
  int edge = 0, edge_nan = 0, inner = 0, inner_nan = 0;
  for (int y = 2; y < 478; ++y)
    for (int x = 2; x < 638; ++x) {
      const auto l = f.label(x, y);
      if (l != kLabelGarment) continue;
      bool border = false, deep = true;
      for (int d = -2; d <= 2; ++d)
        for (int e = -2; e <= 2; ++e) {
          const bool other = f.label(x + e, y + d) != kLabelGarment;
          if (other && std::abs(d) + std::abs(e) == 1) border = true;
          if (other) deep = false;
        }
      if (border) {
        ++edge;
        edge_nan += std::isnan(f.depth(y, x));
      } else if (deep) {
        ++inner;
        inner_nan += std::isnan(f.depth(y, x));
      }
    }
  REQUIRE(edge > 100);
  REQUIRE(inner > 1000);
  CHECK(double(edge_nan) / edge > 0.1);
  CHECK(double(inner_nan) / inner < 0.01);
}

namespace {
// 1000 cloth steps of one scenario at the default resolution: no NaN, no explosion.
void check_cloth_stable(const std::string& cat, const std::string& name) {
  INFO(cat << " " << name);
  ScenarioOptions<double> opt;
  opt.template_dir = template_dir();
  Scenario<double> s(cat, name, 11, opt);
  const auto& mesh = s.mesh();
  double max_height = 0;
  for (int f = 0; f < 1000 / opt.steps_per_frame; ++f) {
    s.advance();
    const auto& x = s.cloth().positions();
    REQUIRE(x.allFinite());
    REQUIRE(s.cloth().velocities().allFinite());
    max_height = std::max(max_height, x.row(2).maxCoeff());
  }
  const auto& x = s.cloth().positions();
  CHECK(s.cloth().steps() == 1000);
  CHECK(x.row(2).minCoeff() > 0.0);                           // never below the table
  CHECK(x.cwiseAbs().maxCoeff() < 1.5);                       // no explosion
  CHECK(s.cloth().velocities().cwiseAbs().maxCoeff() < 1.0);  // settled (the hand holds still)
  double worst = 0;
  for (const auto& e : mesh.edges) {
    const double rest = (mesh.rest.col(e[0]) - mesh.rest.col(e[1])).norm();
    worst = std::max(worst, (x.col(e[0]) - x.col(e[1])).norm() / rest);
  }
  CHECK(worst < 1.5);  // edges stretched by less than 50 %
  if (name == "flat")
    CHECK(max_height < 0.01);
  else
    CHECK(max_height > 0.08);  // the hand lifted the garment
}
}  // namespace

TEST_CASE("cloth stays stable over 1000 steps: flat", "[sim][cloth]") {
  check_cloth_stable("pants", "flat");
}
TEST_CASE("cloth stays stable over 1000 steps: lift", "[sim][cloth]") {
  check_cloth_stable("pants", "lift");
}
TEST_CASE("cloth stays stable over 1000 steps: cap", "[sim][cloth]") {
  check_cloth_stable("cap", "cap");
}
TEST_CASE("cloth stays stable over 1000 steps: dress", "[sim][cloth]") {
  check_cloth_stable("pants", "dress");
}

TEST_CASE("dress: lifting opens the waist, a slip lets it fall", "[sim][scenario]") {
  ScenarioOptions<double> opt;
  opt.template_dir = template_dir();
  opt.slip = true;
  opt.slip_frame = 75;
  Scenario<double> s("pants", "dress", 2, opt);
  const double s0 = s.ground_truth().openings[0].opening_size;
  double held = 0;
  for (int f = 0; f < 74; ++f)
    s.advance();
  held = s.ground_truth().openings[0].opening_size;
  CHECK(s.ground_truth().grasped);
  for (int f = 0; f < 60; ++f)
    s.advance();
  const auto after = s.ground_truth();
  CHECK(!after.grasped);
  CHECK(held > s0 + 0.1);
  CHECK(after.openings[0].opening_size < held - 0.1);
  CHECK(after.openings[0].entry);
}

TEST_CASE("ground truth agrees with the rendering", "[sim][truth]") {
  for (const auto& cat : garment_categories()) {
    INFO(cat);
    ScenarioOptions<double> opt;
    opt.template_dir = template_dir();
    opt.noise.enabled = false;
    Scenario<double> s(cat, "flat", 21, opt);
    const auto f = s.render();
    const auto& gt = f.truth;
    CHECK(gt.category == cat);
    CHECK(gt.flat);
    REQUIRE(gt.openings.size() == s.garment_template().openings.size());
    for (const auto& o : gt.openings) {
      INFO(o.name);
      CHECK(o.segment_valid);
      CHECK(o.opening_size >= 0.0);
      CHECK(o.opening_size < 0.2);  // flat openings are nearly closed
      CHECK(o.loop_camera.isApprox(s.camera().points_to_camera(o.loop_table)));
      // every projected loop point lies on the garment's silhouette
      for (Index i = 0; i < o.loop_image.cols(); ++i) {
        const double u = o.loop_image(0, i), v = o.loop_image(1, i);
        CHECK(has_label_near(f.label, u, v, 2, kLabelGarment, true));
        CHECK(has_label_near(f.label, u, v, 2, kLabelGarment, false));
        CHECK(o.visible[std::size_t(i)]);
      }
      for (const auto& e : o.image_segment) {
        CHECK(has_label_near(f.label, e.x(), e.y(), 2, kLabelGarment, true));
        CHECK(has_label_near(f.label, e.x(), e.y(), 2, kLabelGarment, false));
      }
    }
    // the skeleton lies on the garment: its centre projects inside the silhouette
    const auto c = s.camera().project(s.camera().to_camera(gt.skeleton.center));
    CHECK(f.label(int(std::lround(c.x())), int(std::lround(c.y()))) == kLabelGarment);
    REQUIRE(gt.skeleton.branches.size() == gt.openings.size());
    // depth and cloud agree: the cloud point of a garment pixel is on the camera ray
    const Index mid = Index(240) * 640 + 320;
    if (std::isfinite(f.depth(240, 320))) CHECK(f.cloud.xyz(2, mid) == Approx(f.depth(240, 320)));
  }
}

TEST_CASE("scenarios are deterministic from the seed", "[sim][scenario]") {
  ScenarioOptions<double> opt;
  opt.template_dir = template_dir();
  Scenario<double> a("shorts", "lift", 9, opt), b("shorts", "lift", 9, opt),
      c("shorts", "lift", 10, opt);
  for (int i = 0; i < 20; ++i) {
    a.advance();
    b.advance();
    c.advance();
  }
  const auto fa = a.render(), fb = b.render(), fc = c.render();
  CHECK(fa.color.data == fb.color.data);
  bool same_depth = fa.depth.size() == fb.depth.size();
  for (Index i = 0; same_depth && i < fa.depth.size(); ++i) {
    const float da = fa.depth.data()[i], db = fb.depth.data()[i];
    same_depth = (std::isnan(da) && std::isnan(db)) || da == db;
  }
  CHECK(same_depth);
  CHECK(fa.label.data == fb.label.data);
  CHECK(!(fa.color.data == fc.color.data));
  CHECK(fa.truth.openings[0].loop_table == fb.truth.openings[0].loop_table);
  CHECK_THROWS_AS(Scenario<double>("pants", "juggle", 1, opt), std::invalid_argument);
  CHECK_THROWS_AS(Scenario<double>("hat", "flat", 1, opt), io::IoError);
}

TEST_CASE("single precision scenario and JSON documents of camera and ground truth", "[sim][io]") {
  ScenarioOptions<float> opt;
  opt.template_dir = template_dir();
  opt.noise.enabled = false;
  Scenario<float> s("leg_warmer", "lift", 4, opt);
  for (int i = 0; i < 40; ++i)
    s.advance();
  Frame<float> f;
  s.render(f);
  REQUIRE(f.truth.grasped);
  REQUIRE(f.cloud.width == 640);
  REQUIRE(f.cloud.height == 480);
  CHECK(f.cloud.has_colour());
  const io::Json cam = io::parse_json(camera_to_json(s.camera(), &opt.noise).dump(2));
  CHECK(cam.at("intrinsics").at("fx").as_number() == Approx(525.0));
  const auto r = io::json_to_matrix<double>(cam.at("camera_to_table").at("rotation"), 3, 3);
  CHECK(r.isApprox(s.camera().rotation.cast<double>(), 1e-6));
  const io::Json gt = io::parse_json(frame_truth_to_json(f.truth).dump());
  CHECK(gt.at("frame").as_int() == 40);
  CHECK(gt.at("grasped").as_bool());
  const auto& o = gt.at("openings").at(0);
  CHECK(o.at("name").as_string() == s.garment_template().openings[0].name);
  CHECK(o.at("image_segment").is_null());  // lifted: no flat segment
  const auto loop = io::json_to_matrix<double>(o.at("loop_camera"), 3, -1);
  CHECK(loop.isApprox(f.truth.openings[0].loop_camera.cast<double>(), 1e-6));
  CHECK(o.at("visible").size() == std::size_t(loop.cols()));
  CHECK(gt.at("skeleton").at("branches").size() == f.truth.skeleton.branches.size());
}

TEST_CASE("an arm crossing the view occludes the openings", "[sim][occluder]") {
  ScenarioOptions<double> opt;
  opt.template_dir = template_dir();
  opt.noise.enabled = false;
  opt.crossing_arm = true;
  Scenario<double> s("pants", "flat", 1, opt);
  int hidden_frames = 0, hand_frames = 0;
  Frame<double> f;
  for (int i = 0; i < 120; ++i) {
    s.advance();
    if (i % 10 != 0) continue;
    s.render(f);
    bool hand = false;
    for (auto l : f.label.data)
      hand = hand || l == kLabelHand;
    hand_frames += hand;
    bool hidden = false;
    for (const auto& o : f.truth.openings)
      for (std::size_t k = 0; k < o.visible.size(); ++k) {
        const double u = o.loop_image(0, Index(k)), v = o.loop_image(1, Index(k));
        if (u < 0 || v < 0 || u > 639 || v > 479) continue;
        if (!o.visible[k]) {
          hidden = true;
          // a hidden loop point is covered by the hand in the label image
          CHECK(has_label_near(f.label, u, v, 1, kLabelHand, true));
        }
      }
    hidden_frames += hidden;
  }
  CHECK(hand_frames >= 6);
  CHECK(hidden_frames >= 1);
}
