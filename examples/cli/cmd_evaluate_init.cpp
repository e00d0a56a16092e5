// SPDX-License-Identifier: BSD-3-Clause
/// @file cmd_evaluate_init.cpp
/// @brief `abcm evaluate-init`: the paper's Table I (Sec. VIII-A) and the confusion matrix on
/// random simulated flat garments (all seven categories, child and adult, black table and
/// multicoloured table cloth, random position, rotation, shape variation and wrinkles), or
/// (`--photo`) on simulated colour photographs of garments on a wooden floor.
#include <abcm/init.hpp>
#include <abcm/io.hpp>
#include <abcm/sim.hpp>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "args.hpp"
#include "command.hpp"

namespace {

using abcm::Index;

const char* kEvaluateFooter =
    "  Runs the initialisation (Sec. VI) on N random simulated flat scenes per category\n"
    "  (sizes child/adult and backgrounds black/multicolor alternate), seeds\n"
    "  S + 1000 * category + scene, and prints Table I (opening position,\n"
    "  length and orientation errors against the true segments, image pixels and millimetres\n"
    "  on the table, per background) and the confusion matrix. Child garments are seen by the\n"
    "  default simulated Kinect (0.9 m above the table), adult ones from F times as far\n"
    "  (--adult-view) so that they fit in the image. A scene whose garment reaches the image\n"
    "  border is drawn again with the seed + 100000 (up to 20 times; --allow-cut keeps it).\n"
    "  --photo: colour-only 1280 x 1024 photographs of the garment on a wooden floor under\n"
    "  uneven light with a contact shadow; the two columns are garments of a colour that\n"
    "  stands out from the wood (dark, saturated) and of a low-contrast one (grey, white,\n"
    "  beige, light blue).\n";

/// What `abcm evaluate-init`'s options write to.
struct EvaluateState {
  int per_category = 10;
  std::uint64_t seed = 5000;
  std::string out_path, method = "auto", debug_dir;
  bool colour_only = false, photo = false, allow_cut = false;
  double adult_eye = 1.25;
  double photo_focal = 1100;  ///< --photo: focal length of the 1280 x 1024 camera (pixels)
  abcm::init::RgbdInitSettings settings;
};

/// Table I errors of one background condition.
struct Condition {
  abcm::init::RunningStats pos_px, pos_mm, len_px, len_mm, ori_img, ori_world, iou;
  /// the same on the openings whose true segment lies inside the image
  abcm::init::RunningStats pos_mm_visible, len_mm_visible, ori_visible;
  int scenes = 0, correct = 0, cut = 0, hidden = 0;
};

struct Worst {
  double pos_mm = 0;
  std::string what;
};

abcm::io::Json stats_json(const Condition& c) {
  auto o = abcm::io::Json::object();
  auto put = [&](const char* name, const abcm::init::RunningStats& s) {
    o.set(std::string(name) + "_mean", s.mean());
    o.set(std::string(name) + "_sd", s.sd());
  };
  put("position_px", c.pos_px);
  put("position_mm", c.pos_mm);
  put("length_px", c.len_px);
  put("length_mm", c.len_mm);
  put("orientation_deg_image", c.ori_img);
  put("orientation_deg", c.ori_world);
  put("mask_iou", c.iou);
  put("position_mm_visible", c.pos_mm_visible);
  put("length_mm_visible", c.len_mm_visible);
  put("orientation_deg_visible", c.ori_visible);
  o.set("openings_outside_image", c.hidden);
  o.set("orientation_deg_mean", c.ori_world.mean());
  o.set("scenes", c.scenes);
  o.set("classified_correctly", c.correct);
  o.set("scenes_touching_image_border", c.cut);
  o.set("segments", double(c.pos_px.count));
  return o;
}

/// --photo garment colours (RGB in [0, 1]): [0] stands out from light wood, [1] does not.
const double kPhotoPalette[2][6][3] = {{{0.08, 0.09, 0.12},
                                        {0.16, 0.22, 0.42},
                                        {0.62, 0.10, 0.12},
                                        {0.10, 0.32, 0.18},
                                        {0.05, 0.05, 0.05},
                                        {0.30, 0.14, 0.38}},
                                       {{0.55, 0.55, 0.56},
                                        {0.74, 0.74, 0.74},
                                        {0.93, 0.93, 0.90},
                                        {0.80, 0.70, 0.55},
                                        {0.64, 0.72, 0.85},
                                        {0.66, 0.60, 0.46}}};

/// The garment pixels of a simulated label image.
abcm::init::Mask garment_mask(const abcm::sim::LabelImage& label) {
  abcm::init::Mask m;
  m.width = int(label.width);
  m.height = int(label.height);
  m.data.resize(label.data.size());
  for (std::size_t p = 0; p < m.data.size(); ++p)
    m.data[p] = label.data[p] == abcm::sim::kLabelGarment ? 1 : 0;
  return m;
}

/// The scenario options of scene `i` (seed `s`) of the run.
abcm::sim::ScenarioOptions<double> scene_options(const EvaluateState& state, int i,
                                                 std::uint64_t s) {
  const int b = i % 2;
  abcm::sim::ScenarioOptions<double> so;
  so.size = (i / 2) % 2 ? "adult" : "child";
  const bool adult = so.size == "adult";
  if (state.photo) {
    const auto* c = kPhotoPalette[b][abcm::sim::detail::mix64(s * 977ULL) % 6];
    return abcm::sim::photo_scenario_options(so.size, Eigen::Vector3d(c[0], c[1], c[2]),
                                             state.photo_focal);
  }
  so.background = b ? abcm::sim::Background::Multicolor : abcm::sim::Background::Black;
  if (adult)  // the same view from higher up, so an adult garment fits
    so.camera = abcm::sim::Camera<double>::look_at(
        state.adult_eye * Eigen::Vector3d(0, -0.33, 0.9), Eigen::Vector3d::Zero(),
        Eigen::Vector3d(0, 1, 0), abcm::sim::Intrinsics<double>::kinect_v1());
  return so;
}

int run_evaluate_init(EvaluateState& state) {
  const int per_category = state.per_category;
  const std::uint64_t seed = state.seed;
  const std::string &out_path = state.out_path, &method = state.method;
  const std::string& debug_dir = state.debug_dir;
  const bool colour_only = state.colour_only || state.photo;
  abcm::init::RgbdInitSettings& settings = state.settings;
  if (per_category < 1) throw std::invalid_argument("--scenes-per-category must be >= 1");
  if (method == "colour-models")
    settings.method = abcm::init::SegmentationMethod::ColourModels;
  else if (method != "auto")
    throw std::invalid_argument("--segmentation must be auto or colour-models");

  const auto& categories = abcm::sim::garment_categories();
  const std::vector<std::string> sizes{"child", "adult"};
  std::vector<abcm::init::GarmentPrior> priors;
  for (const auto& c : categories)
    for (const auto& s : sizes)
      priors.push_back(
          abcm::init::prior_from_template(abcm::sim::load_shipped_template<double>(c, s)));
  const std::size_t C = categories.size();
  std::vector<std::vector<int>> confusion(C, std::vector<int>(C, 0));
  Condition cond[2];
  const char* cond_name[2] = {"black", "multicolor"};
  if (state.photo) {
    cond_name[0] = "wood";
    cond_name[1] = "wood_low_contrast";
  }
  int redrawn = 0, kept_cut = 0;
  std::vector<Worst> worst;
  std::string segmentation_ran;
  const double deg = 180.0 / EIGEN_PI;

  for (std::size_t ci = 0; ci < C; ++ci)
    for (int i = 0; i < per_category; ++i) {
      const int b = i % 2;
      // a scene whose garment reaches the image border is drawn again (the paper's set-up:
      // the whole garment in view), with the seed + 100000
      std::unique_ptr<abcm::sim::Scenario<double>> scene_ptr;
      abcm::sim::Frame<double> frame;
      abcm::sim::ScenarioOptions<double> so;
      std::uint64_t s = 0;
      for (int attempt = 0;; ++attempt) {
        s = seed + 1000 * ci + std::uint64_t(i) + 100000 * std::uint64_t(attempt);
        so = scene_options(state, i, s);
        scene_ptr = std::make_unique<abcm::sim::Scenario<double>>(categories[ci], "flat", s, so);
        frame = scene_ptr->render();
        const bool cut = abcm::init::touches_border(garment_mask(frame.label));
        if (!cut || state.allow_cut || attempt == 19) {
          kept_cut += cut ? 1 : 0;
          break;
        }
        ++redrawn;
      }
      if (state.photo) abcm::sim::apply_photo_lighting<double>(frame.color, frame.label, s);
      const abcm::sim::Scenario<double>& scene = *scene_ptr;
      const auto& cam = scene.camera();
      const int W = int(frame.color.width), H = int(frame.color.height);
      settings.table = abcm::init::table_pose_from(cam);  // the known camera pose
      auto to_table = [&](const Eigen::Vector2d& px, Eigen::Vector2d& q) {
        Eigen::Vector3d p = Eigen::Vector3d::Zero();
        const auto& k = cam.intrinsics;
        if (!abcm::init::image_to_table(px.x(), px.y(), k.fx, k.fy, k.cx, k.cy, settings.table->R,
                                        settings.table->t, p))
          return false;
        q = p.head<2>();
        return true;
      };
      auto rgbd = abcm::init::rgbd_frame_from(frame, cam);
      if (colour_only) rgbd.depth = nullptr;
      const std::string label =
          categories[ci] + "/" + so.size + "/" + cond_name[b] + " seed " + std::to_string(s);
      // the debug overlay of this scene (a misclassification or a gross opening error)
      auto dump = [&](const abcm::init::RgbdInitialisation<double>& r) {
        if (debug_dir.empty()) return;
        abcm::io::Image8 overlay = frame.color;
        overlay.data =
            abcm::init::draw_debug_overlay(W, H, frame.color.data, r.mask, r.polygon, r.result,
                                           priors[std::size_t(r.result.prior)],
                                           [&](const Eigen::Vector2d& q) { return r.to_pixel(q); });
        const std::string path = debug_dir + "/" + categories[ci] + "_" + so.size + "_" +
                                 cond_name[b] + "_" + std::to_string(s) + ".png";
        abcm::io::write_png(path, overlay);
        std::printf("  wrote %s\n", path.c_str());
      };
      abcm::init::RgbdInitialisation<double> r;
      try {
        r = abcm::init::initialise_rgbd(rgbd, priors, settings);
      } catch (const std::exception& e) {  // counted as a misclassification
        std::printf("  failed: %s: %s\n", label.c_str(), e.what());
        ++cond[b].scenes;
        continue;
      }
      segmentation_ran = r.segmentation;
      const abcm::init::Mask truth_mask = garment_mask(frame.label);
      const bool cut = abcm::init::touches_border(truth_mask);  // the garment reaches the border
      Condition& c = cond[b];
      c.cut += cut ? 1 : 0;
      const double iou = abcm::init::mask_iou(r.mask, truth_mask);
      c.iou.add(iou);
      ++c.scenes;
      const std::size_t pred = std::size_t(
          std::find(categories.begin(), categories.end(), r.result.category) - categories.begin());
      if (pred < C) ++confusion[ci][pred];
      if (pred != ci) {
        std::printf("  misclassified: %s as %s (mask IoU %.2f)\n", label.c_str(),
                    r.result.category.c_str(), iou);
        dump(r);
        continue;
      }
      ++c.correct;
      double scene_worst = 0;
      for (std::size_t o = 0; o < r.result.openings.size(); ++o) {
        const auto& truth = frame.truth.openings[o];
        const Eigen::Vector2d ta = truth.image_segment[0], tb = truth.image_segment[1];
        const Eigen::Vector2d pa = r.to_pixel(r.result.openings[o].a),
                              pb = r.to_pixel(r.result.openings[o].b);
        const auto px = abcm::init::segment_error(pa, pb, ta, tb);
        // on the table through the true camera pose (colour only has no metric result)
        Eigen::Vector2d qa, qb, fa, fb;
        if (!to_table(ta, qa) || !to_table(tb, qb) || !to_table(pa, fa) || !to_table(pb, fb))
          continue;
        const auto mm = abcm::init::segment_error(fa, fb, qa, qb);
        c.pos_px.add(px.position);
        c.len_px.add(px.length);
        c.ori_img.add(px.orientation * deg);
        c.pos_mm.add(1000 * mm.position);
        c.len_mm.add(1000 * mm.length);
        c.ori_world.add(mm.orientation * deg);
        const auto inside = [&](const Eigen::Vector2d& p) {
          return p.x() >= 0 && p.y() >= 0 && p.x() <= W - 1 && p.y() <= H - 1;
        };
        if (inside(ta) && inside(tb)) {
          c.pos_mm_visible.add(1000 * mm.position);
          c.len_mm_visible.add(1000 * mm.length);
          c.ori_visible.add(mm.orientation * deg);
        } else {
          ++c.hidden;
        }
        worst.push_back({1000 * mm.position, label + " " + truth.name +
                                                 (inside(ta) && inside(tb) ? "" : " (outside)")});
        scene_worst = std::max(scene_worst, 1000 * mm.position);
      }
      if (scene_worst > 50) dump(r);
    }

  std::printf("segmentation: %s%s%s\n", segmentation_ran.c_str(),
              colour_only ? " (colour only, no depth)" : "",
              state.photo ? ", simulated photographs on a wooden floor" : "");
  std::printf("scenes drawn again because the garment reached the image border: %d%s\n", redrawn,
              kept_cut ? (" (" + std::to_string(kept_cut) + " kept cut)").c_str() : "");
  std::printf("\nTable I: initialisation errors against the true opening segments\n");
  std::printf("%-34s %9s %9s   %9s %9s\n", "", state.photo ? "wood" : "black", "",
              state.photo ? "low contr" : "multicol", "");
  std::printf("%-34s %9s %9s   %9s %9s\n", "", "mean", "SD", "mean", "SD");
  auto row = [&](const char* name, abcm::init::RunningStats Condition::*m) {
    std::printf("%-34s %9.2f %9.2f   %9.2f %9.2f\n", name, (cond[0].*m).mean(), (cond[0].*m).sd(),
                (cond[1].*m).mean(), (cond[1].*m).sd());
  };
  row("position error, pixels (image)", &Condition::pos_px);
  row("position error, mm (table)", &Condition::pos_mm);
  row("length error, pixels (image)", &Condition::len_px);
  row("length error, mm (table)", &Condition::len_mm);
  row("orientation error, deg (image)", &Condition::ori_img);
  row("orientation error, deg (table)", &Condition::ori_world);
  row("mask IoU against the true mask", &Condition::iou);
  std::printf("openings inside the image only:\n");
  row("position error, mm (table)", &Condition::pos_mm_visible);
  row("length error, mm (table)", &Condition::len_mm_visible);
  row("orientation error, deg (table)", &Condition::ori_visible);
  std::printf("openings (of correctly classified garments) outside the image: %d %s, %d %s\n",
              cond[0].hidden, cond_name[0], cond[1].hidden, cond_name[1]);
  std::printf("scenes with the garment touching the image border: %d %s, %d %s\n", cond[0].cut,
              cond_name[0], cond[1].cut, cond_name[1]);
  int total = 0, correct = 0;
  for (const auto& c : cond) {
    total += c.scenes;
    correct += c.correct;
  }
  const double accuracy = double(correct) / double(total);
  std::printf("\nconfusion matrix (rows: true category, columns: classified as)\n%-11s", "");
  for (const auto& c : categories)
    std::printf(" %10.10s", c.c_str());
  std::printf("\n");
  for (std::size_t i = 0; i < C; ++i) {
    std::printf("%-11s", categories[i].c_str());
    for (std::size_t j = 0; j < C; ++j)
      std::printf(" %10d", confusion[i][j]);
    std::printf("\n");
  }
  std::printf("classification accuracy: %d / %d = %.1f %%\n", correct, total, 100 * accuracy);
  std::sort(worst.begin(), worst.end(),
            [](const Worst& x, const Worst& y) { return x.pos_mm > y.pos_mm; });
  std::printf("worst opening positions:\n");
  for (std::size_t k = 0; k < std::min<std::size_t>(5, worst.size()); ++k)
    std::printf("  %6.1f mm  %s\n", worst[k].pos_mm, worst[k].what.c_str());

  if (!out_path.empty()) {
    auto cm = abcm::io::Json::array();
    for (const auto& r : confusion) {
      auto row_json = abcm::io::Json::array();
      for (int v : r)
        row_json.push_back(v);
      cm.push_back(row_json);
    }
    auto cats = abcm::io::Json::array();
    for (const auto& c : categories)
      cats.push_back(c);
    const auto table = abcm::io::Json::object({{"classification_accuracy", accuracy},
                                               {"scenes", total},
                                               {"seed", double(seed)},
                                               {"segmentation", segmentation_ran},
                                               {"colour_only", colour_only},
                                               {"photo", state.photo},
                                               {"scenes_redrawn", redrawn},
                                               {"categories", cats},
                                               {"confusion", cm},
                                               {cond_name[0], stats_json(cond[0])},
                                               {cond_name[1], stats_json(cond[1])}});
    abcm::io::write_json(out_path, table);
    std::printf("wrote %s\n", out_path.c_str());
  }
  return 0;
}

abcm::cli::RunFn setup_evaluate_init(CLI::App& app) {
  auto state = std::make_shared<EvaluateState>();
  abcm::cli::Options p(app);
  p.footer(kEvaluateFooter);
  p.value("--scenes-per-category", state->per_category, "N: scenes per garment category");
  p.value("--seed", state->seed, "S: the seeds are S + 1000 * category + scene");
  p.value("--out", state->out_path, "table.json: Table I and the confusion matrix");
  p.value("--segmentation", state->method, "auto | colour-models");
  p.value("--adult-view", state->adult_eye,
          "F: adult garments are seen from F times the child camera distance");
  p.value("--tolerance", state->settings.tolerance_metric,
          "Douglas-Peucker tolerance on the table (m)");
  p.value("--linearity", state->settings.linearity_metric, "OpeningSearchSettings linearity");
  p.value("--candidate-ratio", state->settings.openings.candidate_ratio,
          "OpeningSearchSettings candidate ratio");
  p.value("--debug-dir", state->debug_dir,
          "the debug overlay (as abcm init --debug-image) of every misclassified scene and "
          "every scene with an opening more than 50 mm off, as DIR/<scene>.png");
  p.flag("--colour-only", state->colour_only, true,
         "without the depth image (colour segmentation, matching in pixels; the errors are "
         "still measured on the table through the true camera pose)");
  p.flag("--photo", state->photo, true,
         "simulated colour photographs (1280 x 1024) on a wooden floor under uneven light, "
         "garments of contrasting and of low-contrast colours (implies --colour-only)");
  p.value("--photo-focal", state->photo_focal, "--photo: focal length in pixels");
  p.flag("--allow-cut", state->allow_cut, true,
         "keep scenes whose garment reaches the image border instead of drawing them again");
  return [state] { return run_evaluate_init(*state); };
}

const abcm::cli::Registration reg("evaluate-init",
                                  "Table I and the confusion matrix on random simulated scenes",
                                  setup_evaluate_init);

}  // namespace
