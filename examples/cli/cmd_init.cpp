// SPDX-License-Identifier: BSD-3-Clause
/// @file cmd_init.cpp
/// @brief `abcm init`: initialisation from an image of a garment spread on a table (Sec. VI).
///
/// The pipeline is the library's abcm::init::initialise_rgbd() (abcm/init/rgbd.hpp); this
/// file reads the images, prints the result and writes it as JSON. Colour only: matching in
/// image coordinates (category and opening segments in pixels). With a registered depth
/// image and intrinsics the openings are also written as 3D boundary components (camera
/// frame, metres).
#include <abcm/init.hpp>
#include <abcm/io.hpp>
#include <abcm/sim/template_io.hpp>
#include <cmath>
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "args.hpp"
#include "command.hpp"

namespace {

using abcm::Index;

const char* kInitFooter =
    "  Classifies the garment and finds its openings (Sec. VI). The depth image must be\n"
    "  registered to the colour image (16-bit millimetres, 0 = missing). --debug-image\n"
    "  writes the image with the segmented region (green), the polygon (yellow), the best\n"
    "  template overlaid (cyan), the openings (red, b_0 magenta) and the skeleton (white).\n";

/// What `abcm init`'s options write to.
struct InitState {
  std::string color_path, depth_path, out_path, debug_path, size = "all", method = "auto";
  std::vector<double> K;
};

abcm::io::Json point_json(const Eigen::Vector2d& p) {
  return abcm::io::Json::array({p.x(), p.y()});
}

int run_init(const InitState& state) {
  const std::string &color_path = state.color_path, &depth_path = state.depth_path;
  const std::string &out_path = state.out_path, &debug_path = state.debug_path;
  const std::string& size = state.size;
  const std::vector<double>& K = state.K;
  abcm::cli::require(!color_path.empty(), "--color is required");
  abcm::cli::require(depth_path.empty() || (K.size() == 4 && K[0] > 0 && K[1] > 0),
                     "--depth needs --intrinsics fx,fy,cx,cy with positive focal lengths");
  abcm::cli::require_one_of("--size", size, {"child", "adult", "all"});
  const auto image = abcm::io::read_png8(color_path, 3);
  const int W = int(image.width), H = int(image.height);

  std::vector<abcm::init::GarmentPrior> priors;
  for (const auto& c : abcm::sim::garment_categories())
    for (const char* s : {"child", "adult"})
      if (size == "all" || size == s)
        priors.push_back(
            abcm::init::prior_from_template(abcm::sim::load_shipped_template<double>(c, s)));
  if (priors.empty()) throw std::invalid_argument("--size must be child, adult or all");

  abcm::io::DepthImage<double> depth;
  abcm::init::RgbdFrame<double> frame;
  frame.width = W;
  frame.height = H;
  frame.colour = image.data.data();
  if (!depth_path.empty()) {
    depth = abcm::io::read_depth_png<double>(depth_path);
    if (depth.cols() != W || depth.rows() != H)
      throw std::invalid_argument("depth and colour images differ in size (not registered)");
    frame.depth = depth.data();
    frame.fx = K[0];
    frame.fy = K[1];
    frame.cx = K[2];
    frame.cy = K[3];
  }
  abcm::init::RgbdInitSettings settings;
  if (state.method == "colour-models")
    settings.method = abcm::init::SegmentationMethod::ColourModels;
  else if (state.method != "auto")
    throw std::invalid_argument("--segmentation must be auto or colour-models");
  const auto init = abcm::init::initialise_rgbd<double>(frame, priors, settings);
  const auto& r = init.result;
  const bool metric = init.metric;
  const auto& prior = priors[std::size_t(r.prior)];
  auto to_pixel = [&](const Eigen::Vector2d& q) { return init.to_pixel(q); };
  std::printf("segmentation: %s\ncategory: %s\n", init.segmentation.c_str(), r.category.c_str());
  if (init.touches_border)
    std::fprintf(stderr,
                 "warning: the garment reaches the image border; openings found along it may be "
                 "where the image ends, not the garment\n");
  abcm::io::Json scores = abcm::io::Json::object();
  for (std::size_t k = 0; k < priors.size(); ++k) {
    const std::string key =
        priors[k].category + (size == "all" ? (k % 2 ? "/adult" : "/child") : "");
    scores.set(key, r.scores[k]);
    std::printf("  score %-18s %.4f\n", key.c_str(), r.scores[k]);
  }
  abcm::io::Json openings = abcm::io::Json::array();
  const auto& geometry = init.geometry;
  const Eigen::Matrix3d& R = init.table_from_camera_rotation;
  const Eigen::Vector3d& t = init.table_from_camera_translation;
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
  if (metric) {  // the 3D skeleton (camera frame): with it the result is a tracking model
    skeleton.set("center_camera",
                 abcm::io::matrix_to_json(Eigen::Vector3d(R.transpose() * (geometry.center - t))));
    abcm::io::Json b3 = abcm::io::Json::array();
    for (const auto& b : geometry.branches)
      b3.push_back(
          abcm::io::matrix_to_json(abcm::Points3<double>(R.transpose() * (b.colwise() - t))));
    skeleton.set("branches_camera", b3);
  }
  const auto result = abcm::io::Json::object({{"category", r.category},
                                              {"segmentation", init.segmentation},
                                              {"touches_border", init.touches_border},
                                              {"scores", scores},
                                              {"metric", metric},
                                              {"openings", openings},
                                              {"skeleton", skeleton}});
  if (!debug_path.empty()) {
    abcm::io::Image8 overlay = image;
    overlay.data = abcm::init::draw_debug_overlay(W, H, image.data, init.mask, init.polygon, r,
                                                  prior, to_pixel);
    abcm::io::write_png(debug_path, overlay);
    std::printf("wrote %s\n", debug_path.c_str());
  }
  if (!out_path.empty()) {
    abcm::io::write_json(out_path, result);
    std::printf("wrote %s\n", out_path.c_str());
  }
  return 0;
}

abcm::cli::RunFn setup_init(CLI::App& app) {
  auto state = std::make_shared<InitState>();
  abcm::cli::Options p(app);
  p.footer(kInitFooter);
  p.value("--color", state->color_path, "colour PNG of the garment on the table (required)");
  p.value("--depth", state->depth_path, "registered 16-bit depth PNG (needs --intrinsics)");
  p.value("--intrinsics", state->K, "fx,fy,cx,cy of the depth camera (pixels)");
  p.value("--size", state->size, "child | adult | all: the template sizes tried");
  p.value("--out", state->out_path, "result.json: category, openings, skeleton");
  p.value("--debug-image", state->debug_path, "overlay PNG (below)");
  p.value("--segmentation", state->method,
          "auto (GrabCut when built with OpenCV) | colour-models (abcm's own only)");
  return [state] { return run_init(*state); };
}

const abcm::cli::Registration reg("init", "initialise a garment model from an image (Sec. VI)",
                                  setup_init);

}  // namespace
