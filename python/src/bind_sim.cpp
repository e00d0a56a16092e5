// SPDX-License-Identifier: BSD-3-Clause
/// @file bind_sim.cpp
/// @brief Python bindings of abcm.sim: shipped templates, the simulated scenarios, their
/// frames (images and cloud as numpy views) and ground truth, and the set-up that
/// `abcm track` uses (garment model from the truth, tracker settings for the simulated
/// camera), shared with the command-line tool (examples/cli/track_session.hpp).
#include <pybind11/stl.h>

#include <abcm/sim.hpp>
#include <memory>
#include <string>
#include <vector>

#include "arrays.hpp"
#include "bindings.hpp"
#include "track_session.hpp"

namespace abcm::python {

namespace {

using Frame = sim::Frame<double>;
using Truth = sim::FrameTruth<double>;
using OpeningTruth = sim::OpeningTruth<double>;
using Scenario = sim::Scenario<double>;

/// The template directory of this module: set by the package (abcm/__init__.py) to the
/// installed templates; empty: the library's default (sim::template_directory()).
std::string& template_dir() {
  static std::string dir;
  return dir;
}

/// A depth image (row-major H x W matrix) as an (H, W) view owned by `base`.
inline py::array image_view(const sim::DepthImage& d, const py::handle& base) {
  const auto s = py::ssize_t(sizeof(float));
  return py::array_t<float>({py::ssize_t(d.rows()), py::ssize_t(d.cols())},
                            {py::ssize_t(d.outerStride()) * s, s}, d.data(), base);
}

/// An image's pixels as an (H, W[, C]) view owned by `base`.
template <class Image>
py::array image_view(const Image& img, const py::handle& base) {
  using T = typename std::decay_t<decltype(img.data)>::value_type;
  const auto H = py::ssize_t(img.height), W = py::ssize_t(img.width), C = py::ssize_t(img.channels);
  const auto s = py::ssize_t(sizeof(T));
  if (C == 1) return py::array_t<T>({H, W}, {W * s, s}, img.data.data(), base);
  return py::array_t<T>({H, W, C}, {W * C * s, C * s, s}, img.data.data(), base);
}

/// A scenario with the world options of `abcm sim` / `abcm track` (cli::scenario_options()):
/// the same values give the same world, frame by frame.
std::unique_ptr<Scenario> make_scenario(const std::string& category, const std::string& scenario,
                                        std::uint64_t seed, const std::string& size,
                                        const std::string& background, double resolution,
                                        bool noise, bool show_hand, const std::string& camera,
                                        bool crossing_arm, bool slip, int slip_frame) {
  if (!(resolution > 0)) throw py::value_error("resolution must be > 0 (metres)");
  cli::TrackOptions o;
  o.size = size;
  o.background = background;
  o.resolution = resolution;
  o.noise = noise;
  o.show_hand = show_hand;
  o.camera = camera;
  o.crossing_arm = crossing_arm;
  o.slip = slip;
  o.slip_frame = slip_frame;
  sim::ScenarioOptions<double> so = cli::scenario_options(o);
  so.template_dir = template_dir();
  return std::make_unique<Scenario>(category, scenario, seed, so);
}

}  // namespace

std::string template_directory() {
  return template_dir().empty() ? sim::template_directory() : template_dir();
}

void bind_sim(py::module_& m) {
  m.def("_set_template_directory", [](const std::string& d) { template_dir() = d; });
  m.def("template_directory", &template_directory,
        "Where the shipped garment templates are read from");
  m.def("garment_categories", &sim::garment_categories, "Categories of the shipped templates");
  m.def("scenario_names", &sim::scenario_names, "Scenario names ('flat', 'lift', ...)");

  using Tpl = sim::GarmentTemplate<double>;
  py::class_<Tpl>(m, "GarmentTemplate",
                  "A garment template: flat 2D outline (metres), openings, skeleton (Sec. VI)")
      .def_readonly("category", &Tpl::category)
      .def_readonly("size", &Tpl::size)
      .def_readonly("entry_opening", &Tpl::entry_opening, "name of b_0")
      .def_property_readonly(
          "outline",
          [](const Tpl& t) { return small_array(Eigen::MatrixXd(t.outline.transpose())); },
          "(n, 2) counter-clockwise polygon")
      .def_property_readonly("opening_names", [](const Tpl& t) {
        std::vector<std::string> n;
        for (const auto& o : t.openings)
          n.push_back(o.name);
        return n;
      });
  m.def(
      "load_shipped_template",
      [](const std::string& category, const std::string& size) {
        return sim::load_shipped_template<double>(category, size, template_dir());
      },
      py::arg("category"), py::arg("size") = "child",
      "The shipped template <category>_<size>.json (IoError for a missing or bad file)");
  m.def(
      "load_template", [](const std::string& path) { return sim::load_template<double>(path); },
      py::arg("path"), "A garment template file (docs/file-formats.md)");

  using Cam = sim::Camera<double>;
  py::class_<Cam>(m, "Camera", "Pinhole camera; pose maps camera to table: p = R p_c + t")
      .def_property_readonly("intrinsics",
                             [](const Cam& c) {
                               return py::make_tuple(c.intrinsics.fx, c.intrinsics.fy,
                                                     c.intrinsics.cx, c.intrinsics.cy);
                             })
      .def_property_readonly(
          "size",
          [](const Cam& c) { return py::make_tuple(c.intrinsics.width, c.intrinsics.height); },
          "(width, height) in pixels")
      .def_property_readonly("rotation", [](const Cam& c) { return small_array(c.rotation); })
      .def_property_readonly("translation", [](const Cam& c) { return small_array(c.translation); })
      .def(
          "to_table",
          [](const Cam& c, const py::handle& p) {
            return with_points(points_arg(p, "to_table", 0), [&](const auto& P) {
              const Points3<double> Q =
                  (c.rotation * P.template cast<double>()).colwise() + c.translation;
              return rows_array(Q);
            });
          },
          py::arg("points"), "camera-frame points to the table frame, (n, 3)")
      .def(
          "to_camera",
          [](const Cam& c, const py::handle& p) {
            return with_points(points_arg(p, "to_camera", 0),
                               [&](const auto& P) { return rows_array(c.points_to_camera(P)); });
          },
          py::arg("points"), "table-frame points to the camera frame, (n, 3)");

  py::class_<OpeningTruth>(m, "OpeningTruth", "Ground truth of one opening in one frame")
      .def_readonly("name", &OpeningTruth::name)
      .def_readonly("entry", &OpeningTruth::entry, "True for b_0")
      .def_property_readonly(
          "loop_table", [](const OpeningTruth& o) { return rows_array(o.loop_table); },
          "(n, 3) true loop, table frame, metres")
      .def_property_readonly(
          "loop_camera", [](const OpeningTruth& o) { return rows_array(o.loop_camera); },
          "(n, 3) true loop, camera frame")
      .def_property_readonly(
          "loop_image",
          [](const OpeningTruth& o) {
            return small_array(Eigen::MatrixXd(o.loop_image.transpose()));
          },
          "(n, 2) pixel projections (u, v)")
      .def_property_readonly("visible",
                             [](const OpeningTruth& o) {
                               py::array_t<bool> a(py::ssize_t(o.visible.size()));
                               for (std::size_t i = 0; i < o.visible.size(); ++i)
                                 a.mutable_at(i) = o.visible[i] != 0;
                               return a;
                             })
      .def_readonly("opening_size", &OpeningTruth::opening_size, "S (Eq. 26) of the true loop");

  py::class_<Truth>(m, "FrameTruth", "Ground truth of one frame")
      .def_readonly("frame", &Truth::frame)
      .def_readonly("time", &Truth::time)
      .def_readonly("category", &Truth::category)
      .def_readonly("flat", &Truth::flat)
      .def_readonly("grasped", &Truth::grasped)
      .def_property_readonly("hand", [](const Truth& t) { return small_array(t.hand); })
      .def_property_readonly("hand_rotation",
                             [](const Truth& t) { return small_array(t.hand_rotation); })
      .def_readonly("openings", &Truth::openings)
      .def_property_readonly("skeleton_center",
                             [](const Truth& t) { return small_array(t.skeleton.center); })
      .def_property_readonly(
          "skeleton_branches",
          [](const Truth& t) {
            py::dict d;
            for (std::size_t b = 0; b < t.skeleton.branches.size(); ++b)
              d[py::str(t.skeleton.openings[b])] = rows_array(t.skeleton.branches[b]);
            return d;
          },
          "{opening name: (k, 3) branch ending at the opening's centre}")
      .def(
          "garment",
          [](const Truth& t, int points, const std::string& config) {
            if (points < 3) throw py::value_error("points must be >= 3");
            return cli::garment_from_truth(t, cli::garment_parameters(config), points);
          },
          py::arg("points") = 32, py::arg("config") = "constrained",
          "A Garment model of this frame's truth (table frame), each opening resampled to "
          "`points` points, as `abcm track` starts (config: constrained, unconstrained, "
          "no-entanglement, stretch, stretch-no-entanglement)")
      .def("geometry", &cli::geometry_from_truth, "The true shape as a GarmentGeometry");

  py::class_<Frame>(m, "Frame",
                    "One simulated sensor frame. Images and cloud are views of its memory")
      .def_readonly("index", &Frame::index)
      .def_readonly("time", &Frame::time)
      .def_property_readonly(
          "cloud",
          [](const py::object& self) {
            const auto& c = self.cast<const Frame&>().cloud;
            const auto H = py::ssize_t(c.height), W = py::ssize_t(c.width);
            const auto s = py::ssize_t(sizeof(double));
            return py::array_t<double>({H, W, py::ssize_t(3)}, {3 * W * s, 3 * s, s}, c.xyz.data(),
                                       self);
          },
          "(H, W, 3) float64 organized cloud, camera frame, NaN = no depth")
      .def_property_readonly(
          "depth",
          [](const py::object& self) { return image_view(self.cast<const Frame&>().depth, self); },
          "(H, W) float32 depth, metres, NaN = missing")
      .def_property_readonly(
          "color",
          [](const py::object& self) { return image_view(self.cast<const Frame&>().color, self); },
          "(H, W, 3) uint8 RGB")
      .def_property_readonly(
          "label",
          [](const py::object& self) { return image_view(self.cast<const Frame&>().label, self); },
          "(H, W) uint8 labels: 0 none, 1 table, 2 garment, 3 hand")
      .def(
          "hand_mask",
          [](const Frame& f) {
            std::vector<std::uint8_t> mask;
            cli::hand_mask(f, mask);
            py::array_t<std::uint8_t> a({py::ssize_t(f.cloud.height), py::ssize_t(f.cloud.width)});
            std::copy(mask.begin(), mask.end(), a.mutable_data());
            return a;
          },
          "(H, W) uint8: 1 on the hand and arm (the tracker's mask of other objects)")
      .def_readonly("truth", &Frame::truth);

  py::class_<Scenario>(m, "Scenario",
                       "A deterministic simulated scene with ground truth: the same arguments "
                       "give the same frames (and the world of `abcm sim` / `abcm track` with "
                       "the same options)")
      .def(py::init(&make_scenario), py::arg("category"), py::arg("scenario"), py::arg("seed") = 1,
           py::arg("size") = "child", py::arg("background") = "black", py::arg("resolution") = 0.02,
           py::arg("noise") = true, py::arg("show_hand") = true, py::arg("camera") = "overhead",
           py::arg("crossing_arm") = false, py::arg("slip") = false, py::arg("slip_frame") = 75)
      .def_property_readonly("name", &Scenario::name)
      .def_property_readonly("frame_index", &Scenario::frame_index)
      .def_property_readonly("camera", [](const Scenario& s) { return s.camera(); })
      .def_property_readonly("garment_template", &Scenario::garment_template)
      .def(
          "render",
          [](Scenario& s) {
            py::gil_scoped_release release;
            return s.render();
          },
          "The current state as the sensor sees it (frame 0 after construction)")
      .def(
          "step",
          [](Scenario& s) {
            py::gil_scoped_release release;
            return s.step();
          },
          "Advance one sensor frame and render it")
      .def("ground_truth", [](const Scenario& s) { return s.ground_truth(); });

  m.def(
      "tracker_settings", [](const sim::Camera<double>& cam) { return cli::tracker_settings(cam); },
      py::arg("camera"),
      "TrackerSettings for a simulated camera (intrinsics, pose, table plane), as abcm track's");
}

}  // namespace abcm::python
