// SPDX-License-Identifier: BSD-3-Clause
/// @file bind_init.cpp
/// @brief Python bindings of abcm.init: initialise_rgbd() (Sec. VI) from an (H, W, 3) uint8
/// colour array and an optional registered (H, W) depth array (uint16 millimetres, float32 or
/// float64 metres), read in place where the layout allows.
#include <pybind11/stl.h>

#include <abcm/init.hpp>
#include <abcm/sim/template_io.hpp>
#include <cstdint>
#include <string>
#include <vector>

#include "arrays.hpp"
#include "bindings.hpp"

namespace abcm::python {

namespace {

using Init = init::RgbdInitialisation<double>;

/// `a` with a C-contiguous copy when its layout is not `pixel` bytes per pixel, rows apart.
py::array pixel_rows(const py::array& a, py::ssize_t pixel_bytes) {
  if (a.strides(1) == pixel_bytes && a.strides(0) >= a.shape(1) * pixel_bytes &&
      a.strides(0) % a.itemsize() == 0 && (a.ndim() == 2 || a.strides(2) == 1))
    return a;
  return py::array::ensure(py::module_::import("numpy").attr("ascontiguousarray")(a));
}

template <class Depth>
Init run(init::RgbdFrame<Depth> frame, const py::array& depth,
         const std::vector<init::GarmentPrior>& priors, const init::RgbdInitSettings& s) {
  frame.depth = static_cast<const Depth*>(depth.data());
  frame.depth_row_stride = std::size_t(depth.strides(0) / depth.itemsize());
  py::gil_scoped_release release;
  return init::initialise_rgbd<double>(frame, priors, s);
}

std::vector<init::GarmentPrior> shipped_priors(const std::string& size) {
  std::vector<init::GarmentPrior> priors;
  for (const auto& c : sim::garment_categories())
    for (const char* s : {"child", "adult"})
      if (size == "all" || size == s)
        priors.push_back(init::prior_from_template(
            sim::load_shipped_template<double>(c, s, template_directory())));
  if (priors.empty()) throw py::value_error("size: child, adult or all");
  return priors;
}

Init initialise(const py::handle& colour_obj, const py::handle& depth_obj,
                const py::handle& intrinsics, const py::handle& scale_obj, bool bgr,
                const py::handle& priors_obj, Index points) {
  const std::vector<init::GarmentPrior> priors =
      priors_obj.is_none() ? shipped_priors("all")
                           : priors_obj.cast<std::vector<init::GarmentPrior>>();
  py::array colour = py::array::ensure(colour_obj);
  if (!colour || !colour.dtype().is(py::dtype::of<std::uint8_t>()))
    throw py::type_error("colour: expected a uint8 array of shape (H, W, 3)");
  if (colour.ndim() != 3 || colour.shape(2) != 3)
    throw py::value_error("colour: expected shape (H, W, 3), got " +
                          std::string(py::str(colour.attr("shape"))));
  colour = pixel_rows(colour, 3);
  if (priors.empty()) throw py::value_error("priors: empty");
  if (points < 3) throw py::value_error("points_per_opening must be >= 3");
  const auto K = py::array_t<double, py::array::forcecast>::ensure(intrinsics);
  if (!K || K.size() != 4 || !(K.at(0) > 0) || !(K.at(1) > 0))
    throw py::value_error("intrinsics: expected (fx, fy, cx, cy), fx, fy > 0");
  init::RgbdInitSettings settings;
  settings.points_per_opening = points;
  init::RgbdFrame<float> f;  // the fields every depth type shares
  f.width = int(colour.shape(1));
  f.height = int(colour.shape(0));
  f.colour = static_cast<const std::uint8_t*>(colour.data());
  f.colour_row_bytes = std::size_t(colour.strides(0));
  f.bgr = bgr;
  f.fx = K.at(0);
  f.fy = K.at(1);
  f.cx = K.at(2);
  f.cy = K.at(3);
  if (depth_obj.is_none()) {
    py::gil_scoped_release release;
    return init::initialise_rgbd<double>(f, priors, settings);
  }
  py::array depth = py::array::ensure(depth_obj);
  if (!depth) throw py::type_error("depth: expected an (H, W) array");
  if (depth.ndim() != 2 || depth.shape(0) != colour.shape(0) || depth.shape(1) != colour.shape(1))
    throw py::value_error("depth: expected shape (" + std::to_string(f.height) + ", " +
                          std::to_string(f.width) + ") like the colour image, got " +
                          std::string(py::str(depth.attr("shape"))) + " (not registered?)");
  depth = pixel_rows(depth, depth.itemsize());
  const bool mm = depth.dtype().is(py::dtype::of<std::uint16_t>());
  f.depth_scale = scale_obj.is_none() ? (mm ? 0.001 : 1.0) : scale_obj.cast<double>();
  if (!(f.depth_scale > 0)) throw py::value_error("depth_scale must be > 0");
  const auto with = [&](auto tag) {
    using D = decltype(tag);
    init::RgbdFrame<D> g;
    g.width = f.width;
    g.height = f.height;
    g.colour = f.colour;
    g.colour_row_bytes = f.colour_row_bytes;
    g.bgr = f.bgr;
    g.depth_scale = f.depth_scale;
    g.fx = f.fx;
    g.fy = f.fy;
    g.cx = f.cx;
    g.cy = f.cy;
    return run(g, depth, priors, settings);
  };
  if (mm) return with(std::uint16_t());
  if (depth.dtype().is(py::dtype::of<float>())) return with(float());
  if (depth.dtype().is(py::dtype::of<double>())) return with(double());
  throw py::type_error("depth: expected uint16 (millimetres), float32 or float64 (metres), got " +
                       std::string(py::str(depth.dtype())));
}

}  // namespace

void bind_init(py::module_& m) {
  py::class_<init::GarmentPrior>(m, "GarmentPrior", "A garment category's prior (a template)")
      .def_readonly("category", &init::GarmentPrior::category)
      .def_property_readonly("opening_names", [](const init::GarmentPrior& p) {
        std::vector<std::string> n;
        for (const auto& o : p.openings)
          n.push_back(o.name);
        return n;
      });
  m.def("shipped_priors", &shipped_priors, py::arg("size") = "all",
        "Priors from the shipped templates: size 'child', 'adult' or 'all'");
  m.def(
      "prior_from_template",
      [](const sim::GarmentTemplate<double>& t) { return init::prior_from_template(t); },
      py::arg("template"));

  py::class_<Init>(m, "RgbdInitialisation", "The result of initialise_rgbd()")
      .def_property_readonly("category", [](const Init& r) { return r.result.category; })
      .def_property_readonly(
          "scores", [](const Init& r) { return r.result.scores; },
          "turning-function distance to every prior (same order)")
      .def_property_readonly(
          "prior", [](const Init& r) { return r.result.prior; }, "index of the best prior")
      .def_readonly("metric", &Init::metric, "True with depth: geometry and pose are defined")
      .def_readonly("touches_border", &Init::touches_border,
                    "True when the mask reaches the image border (the garment may be cut)")
      .def_property_readonly(
          "mask",
          [](const Init& r) {
            py::array_t<bool> a({py::ssize_t(r.mask.height), py::ssize_t(r.mask.width)});
            bool* d = a.mutable_data();
            for (std::size_t i = 0; i < r.mask.data.size(); ++i)
              d[i] = r.mask.data[i] != 0;
            return a;
          },
          "(H, W) bool foreground mask")
      .def_property_readonly(
          "polygon",
          [](const Init& r) { return small_array(Eigen::MatrixXd(r.polygon.transpose())); },
          "(n, 2) outline polygon (table metres, or mirrored pixels)")
      .def_property_readonly(
          "openings",
          [](const Init& r) {
            py::list out;
            for (const auto& o : r.result.openings)
              out.append(py::make_tuple(small_array(o.a), small_array(o.b)));
            return out;
          },
          "per opening of the prior: its end points (polygon frame)")
      .def_property_readonly(
          "table_from_camera_rotation",
          [](const Init& r) { return small_array(r.table_from_camera_rotation); })
      .def_property_readonly(
          "table_from_camera_translation",
          [](const Init& r) { return small_array(r.table_from_camera_translation); })
      .def_readonly("geometry", &Init::geometry, "openings and skeleton, table frame (metric)")
      .def("garment", &Init::garment, py::arg("params") = GarmentParameters<double>(),
           "The Garment of `geometry` (RuntimeError without depth)");

  m.def("initialise_rgbd", &initialise, py::arg("colour"), py::arg("depth") = py::none(),
        py::arg("intrinsics") = py::make_tuple(525.0, 525.0, 319.5, 239.5),
        py::arg("depth_scale") = py::none(), py::arg("bgr") = false, py::arg("priors") = py::none(),
        py::arg("points_per_opening") = 32,
        "Classifies the garment of an RGB-D frame against the priors (default: all shipped "
        "templates) and finds its openings (Sec. VI). colour: (H, W, 3) uint8 (RGB, or BGR "
        "with bgr=True); depth: None (colour only), (H, W) uint16 (depth_scale default 0.001) "
        "or float32 / float64 metres (default 1), 0 or NaN = missing.");
}

}  // namespace abcm::python
