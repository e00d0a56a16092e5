// SPDX-License-Identifier: BSD-3-Clause
/// @file cmd_init.cpp
/// @brief `abcm init`: initialisation from an image of a garment spread on a table (Sec. VI).
///
/// Colour only: segmentation by colour, matching in image coordinates (category and
/// opening segments in pixels). With a registered depth image and intrinsics: the table
/// plane is fitted to the background, the garment is segmented by height and colour, the
/// outline is corrected onto the table plane, and the openings become 3D boundary
/// components (camera frame, metres).
#include <abcm/init.hpp>
#include <abcm/io.hpp>
#include <abcm/sim/template_io.hpp>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "args.hpp"
#include "command.hpp"

namespace {

using abcm::Index;

const char* kInitUsage =
    "usage: abcm init --color C.png [--depth D.png --intrinsics fx,fy,cx,cy]\n"
    "                 [--size child|adult|all] [--out result.json] [--debug-image overlay.png]\n"
    "  Classifies the garment and finds its openings (Sec. VI). The depth image must be\n"
    "  registered to the colour image (16-bit millimetres, 0 = missing). --debug-image\n"
    "  writes the image with the segmented region (green), the polygon (yellow), the best\n"
    "  template overlaid (cyan), the openings (red, b_0 magenta) and the skeleton (white).\n";

abcm::io::Json point_json(const Eigen::Vector2d& p) {
  return abcm::io::Json::array({p.x(), p.y()});
}

int run_init(const std::vector<std::string>& args) {
  std::string color_path, depth_path, out_path, debug_path, size = "all";
  std::vector<double> K;
  abcm::cli::ArgParser parser("abcm init", kInitUsage);
  parser.value("--color", color_path).value("--depth", depth_path).value("--intrinsics", K);
  parser.value("--size", size).value("--out", out_path).value("--debug-image", debug_path);
  if (!parser.parse(args)) return 0;
  if (color_path.empty()) throw std::invalid_argument("--color is required");
  if (!depth_path.empty() && K.size() != 4)
    throw std::invalid_argument("--depth needs --intrinsics fx,fy,cx,cy");
  const auto image = abcm::io::read_png8(color_path, 3);
  const int W = int(image.width), H = int(image.height);

  std::vector<abcm::init::GarmentPrior> priors;
  for (const auto& c : abcm::sim::garment_categories())
    for (const char* s : {"child", "adult"})
      if (size == "all" || size == s)
        priors.push_back(
            abcm::init::prior_from_template(abcm::sim::load_shipped_template<double>(c, s)));
  if (priors.empty()) throw std::invalid_argument("--size must be child, adult or all");

  abcm::init::Mask mask;
  bool metric = false;
  Eigen::Matrix3d R = Eigen::Matrix3d::Identity();  // camera -> table
  Eigen::Vector3d t = Eigen::Vector3d::Zero();
  if (!depth_path.empty()) {
    const auto depth = abcm::io::read_depth_png<double>(depth_path);
    if (depth.cols() != W || depth.rows() != H)
      throw std::invalid_argument("depth and colour images differ in size (not registered)");
    // table plane: fitted to the points the colour segmentation calls background
    const auto colour_mask = abcm::init::segment_by_colour(W, H, image.data);
    std::vector<Eigen::Vector3d> bg;
    for (int v = 0; v < H; v += 2)
      for (int u = 0; u < W; u += 2) {
        const double z = depth(v, u);
        if (std::isfinite(z) && z > 0 && !colour_mask.at(u, v))
          bg.emplace_back((u - K[2]) * z / K[0], (v - K[3]) * z / K[1], z);
      }
    if (bg.size() < 100) throw std::runtime_error("too few background depth points for the table");
    abcm::Points3<double> B(3, Index(bg.size()));
    for (std::size_t k = 0; k < bg.size(); ++k)
      B.col(Index(k)) = bg[k];
    auto plane = abcm::best_fit_plane(B);
    if (plane.normal.z() > 0) plane.normal = -plane.normal;  // towards the camera
    // table frame: z along the normal, origin on the plane below the camera axis
    const Eigen::Vector3d z = plane.normal, x = z.unitOrthogonal(), y = z.cross(x);
    R.row(0) = x.transpose();
    R.row(1) = y.transpose();
    R.row(2) = z.transpose();
    t = -R * plane.point;  // x_table = R x_cam + t
    std::vector<float> heights(std::size_t(W) * std::size_t(H), NAN);
    for (int v = 0; v < H; ++v)
      for (int u = 0; u < W; ++u) {
        const double d = depth(v, u);
        if (std::isfinite(d) && d > 0)
          heights[std::size_t(v) * std::size_t(W) + std::size_t(u)] = float(z.dot(
              Eigen::Vector3d((u - K[2]) * d / K[0], (v - K[3]) * d / K[1], d) - plane.point));
      }
    mask = abcm::init::segment_garment(W, H, heights, image.data);
    metric = true;
  } else {
    mask = abcm::init::segment_by_colour(W, H, image.data);
  }
  const auto boundary = abcm::init::trace_boundary(mask);
  if (boundary.cols() < 10) throw std::runtime_error("no garment found in the image");
  // the outline in a y-up frame: table coordinates (m) or mirrored pixels
  Eigen::Matrix2Xd outline(2, boundary.cols());
  for (Index i = 0; i < boundary.cols(); ++i) {
    if (metric) {
      Eigen::Vector3d p = Eigen::Vector3d::Zero();
      if (!abcm::init::image_to_table(boundary(0, i), boundary(1, i), K[0], K[1], K[2], K[3], R, t,
                                      p))
        throw std::runtime_error("an outline pixel's view ray misses the table plane");
      outline.col(i) = p.head<2>();
    } else {
      outline.col(i) << boundary(0, i), -boundary(1, i);
    }
  }
  const double tolerance = metric ? 0.01 : 6.0;
  const auto polygon = abcm::init::approximate_polygon(outline, tolerance);
  const auto r = abcm::init::initialise_polygon(polygon, priors);
  const auto& prior = priors[std::size_t(r.prior)];

  auto to_pixel = [&](const Eigen::Vector2d& q) -> Eigen::Vector2d {
    if (!metric) return Eigen::Vector2d(q.x(), -q.y());
    const Eigen::Vector3d c = R.transpose() * (Eigen::Vector3d(q.x(), q.y(), 0) - t);
    return Eigen::Vector2d(K[0] * c.x() / c.z() + K[2], K[1] * c.y() / c.z() + K[3]);
  };
  std::printf("category: %s\n", r.category.c_str());
  abcm::io::Json scores = abcm::io::Json::object();
  for (std::size_t k = 0; k < priors.size(); ++k) {
    const std::string key =
        priors[k].category + (size == "all" ? (k % 2 ? "/adult" : "/child") : "");
    scores.set(key, r.scores[k]);
    std::printf("  score %-18s %.4f\n", key.c_str(), r.scores[k]);
  }
  abcm::io::Json openings = abcm::io::Json::array();
  abcm::GarmentGeometry<double> geometry;
  if (metric) geometry = abcm::init::garment_geometry_on_table(r, prior, 32);
  for (std::size_t k = 0; k < r.openings.size(); ++k) {
    const Eigen::Vector2d a = to_pixel(r.openings[k].a), b = to_pixel(r.openings[k].b);
    std::printf("  opening %-12s (%.1f, %.1f) - (%.1f, %.1f) px%s\n",
                prior.openings[k].name.c_str(), a.x(), a.y(), b.x(), b.y(),
                Index(k) == prior.entry ? "  [b_0]" : "");
    auto o = abcm::io::Json::object(
        {{"name", prior.openings[k].name},
         {"entry", Index(k) == prior.entry},
         {"image_segment", abcm::io::Json::array({point_json(a), point_json(b)})}});
    if (metric) {
      const abcm::Points3<double> cam = (R.transpose() * (geometry.openings[k].loop.colwise() - t));
      o.set("boundary_camera", abcm::io::matrix_to_json(cam));
    }
    openings.push_back(o);
  }
  abcm::io::Json skeleton =
      abcm::io::Json::object({{"center_image", point_json(to_pixel(r.center))}});
  abcm::io::Json branches = abcm::io::Json::array();
  for (const auto& b : r.branches) {
    abcm::io::Json pts = abcm::io::Json::array();
    for (Index i = 0; i < b.cols(); ++i)
      pts.push_back(point_json(to_pixel(b.col(i))));
    branches.push_back(pts);
  }
  skeleton.set("branches_image", branches);
  const auto result = abcm::io::Json::object({{"category", r.category},
                                              {"scores", scores},
                                              {"metric", metric},
                                              {"openings", openings},
                                              {"skeleton", skeleton}});
  if (!debug_path.empty()) {
    abcm::io::Image8 overlay = image;
    overlay.data =
        abcm::init::draw_debug_overlay(W, H, image.data, mask, polygon, r, prior, to_pixel);
    abcm::io::write_png(debug_path, overlay);
    std::printf("wrote %s\n", debug_path.c_str());
  }
  if (!out_path.empty()) {
    abcm::io::write_json(out_path, result);
    std::printf("wrote %s\n", out_path.c_str());
  }
  return 0;
}

const abcm::cli::Registration reg("init", "initialise a garment model from an image (Sec. VI)",
                                  run_init);

}  // namespace
