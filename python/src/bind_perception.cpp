// SPDX-License-Identifier: BSD-3-Clause
/// @file bind_perception.cpp
/// @brief Python bindings of abcm.perception: an (H, W, 3) float32 / float64 array as an
/// organized cloud (a view, no copy where the strides allow), the Tracker (Sec. VII) and the
/// tracking metrics.
#include <pybind11/stl.h>

#include <abcm/perception.hpp>
#include <cstdint>
#include <string>
#include <variant>

#include "arrays.hpp"
#include "bindings.hpp"

namespace abcm::python {

namespace {

using perception::OrganizedCloud;

/// @brief An organized cloud viewing an (H, W, 3) array: x, y, z of pixel (v, u) at
/// array[v, u]; NaN or z <= 0 is missing depth. The array is kept alive by the view.
struct CloudView {
  py::array array;  ///< the viewed array (the caller's unless `copied`)
  std::variant<OrganizedCloud<float>, OrganizedCloud<double>> cloud;
  bool copied = false;  ///< the array's layout needed a contiguous copy

  explicit CloudView(const py::handle& obj) {
    array = py::array::ensure(obj);
    if (!array) throw py::type_error("cloud: expected an (H, W, 3) array");
    const bool single = is_single(array, "cloud");
    if (array.ndim() != 3 || array.shape(2) != 3)
      throw py::value_error("cloud: expected an array of shape (H, W, 3), got " +
                            std::string(py::str(array.attr("shape"))));
    const py::ssize_t item = array.itemsize();
    // x, y, z adjacent, points and rows at whole, non-negative multiples of a scalar
    const bool viewable = array.strides(2) == item && array.strides(1) >= 3 * item &&
                          array.strides(1) % item == 0 && array.strides(0) % item == 0 &&
                          array.strides(0) >= array.shape(1) * array.strides(1);
    if (!viewable) {
      array = py::array::ensure(py::module_::import("numpy").attr("ascontiguousarray")(array));
      copied = true;
    }
    const Index H = Index(array.shape(0)), W = Index(array.shape(1));
    const Index ps = Index(array.strides(1) / item), rs = Index(array.strides(0) / item);
    if (single)
      cloud = OrganizedCloud<float>(static_cast<const float*>(array.data()), W, H, ps, rs);
    else
      cloud = OrganizedCloud<double>(static_cast<const double*>(array.data()), W, H, ps, rs);
  }
  Index width() const {
    return std::visit([](const auto& c) { return c.width(); }, cloud);
  }
  Index height() const {
    return std::visit([](const auto& c) { return c.height(); }, cloud);
  }
};

CloudView cloud_arg(const py::handle& obj) {
  if (py::isinstance<CloudView>(obj)) return obj.cast<CloudView>();
  return CloudView(obj);
}

/// The (H, W) mask as row-major bytes (uint8 or bool), kept alive in `holder`.
const std::uint8_t* mask_arg(const py::handle& obj, Index W, Index H, py::array& holder) {
  if (obj.is_none()) return nullptr;
  holder = py::array::ensure(obj);
  if (!holder || (!holder.dtype().is(py::dtype::of<std::uint8_t>()) &&
                  !holder.dtype().is(py::dtype::of<bool>())))
    throw py::type_error("mask: expected a uint8 or bool array");
  if (holder.ndim() != 2 || holder.shape(0) != H || holder.shape(1) != W)
    throw py::value_error("mask: expected shape (" + std::to_string(H) + ", " + std::to_string(W) +
                          ") like the cloud, got " + std::string(py::str(holder.attr("shape"))));
  if (!(holder.flags() & py::array::c_style))
    holder = py::array::ensure(py::module_::import("numpy").attr("ascontiguousarray")(holder));
  return static_cast<const std::uint8_t*>(holder.data());
}

using Settings = perception::TrackerSettings<double>;

}  // namespace

void bind_perception(py::module_& m) {
  py::class_<CloudView>(m, "OrganizedCloud",
                        "An (H, W, 3) float32 or float64 array (camera frame, metres; NaN = no "
                        "depth) viewed as an organized cloud: no copy when x, y, z of a pixel "
                        "are adjacent (any row and pixel stride), a contiguous copy otherwise.")
      .def(py::init<const py::handle&>(), py::arg("points"))
      .def_property_readonly("width", &CloudView::width)
      .def_property_readonly("height", &CloudView::height)
      .def_readonly("copied", &CloudView::copied, "True when the layout needed a copy")
      .def_readonly("array", &CloudView::array, "the array viewed")
      .def(
          "point",
          [](const CloudView& c, Index u, Index v) {
            if (u < 0 || v < 0 || u >= c.width() || v >= c.height())
              throw py::index_error("point: pixel out of range");
            return std::visit(
                [&](const auto& cl) {
                  return small_array(Vec3<double>(cl.point(u, v).template cast<double>()));
                },
                c.cloud);
          },
          py::arg("u"), py::arg("v"), "Point of pixel (u, v) (column, row), read through the view");

  py::class_<Settings>(m, "TrackerSettings",
                       "Settings of a Tracker (lengths in metres). The camera pose maps camera "
                       "to model (table) coordinates: p_model = R p_camera + t.")
      .def(py::init<>())
      .def_property(
          "intrinsics",
          [](const Settings& s) {
            return py::make_tuple(s.intrinsics.fx, s.intrinsics.fy, s.intrinsics.cx,
                                  s.intrinsics.cy);
          },
          [](Settings& s, const py::handle& k) {
            const auto a = py::array_t<double, py::array::forcecast>::ensure(k);
            if (!a || a.size() != 4 || !(a.at(0) > 0) || !(a.at(1) > 0))
              throw py::value_error("intrinsics: expected (fx, fy, cx, cy), fx, fy > 0");
            s.intrinsics = {a.at(0), a.at(1), a.at(2), a.at(3)};
          },
          "(fx, fy, cx, cy) in pixels")
      .def_property(
          "camera_rotation", [](const Settings& s) { return small_array(s.camera_rotation); },
          [](Settings& s, const py::handle& R) { s.camera_rotation = mat3(R, "camera_rotation"); })
      .def_property(
          "camera_translation", [](const Settings& s) { return small_array(s.camera_translation); },
          [](Settings& s, const py::handle& t) {
            s.camera_translation = vec3(t, "camera_translation");
          })
      .def_property(
          "table_plane",
          [](const Settings& s) -> py::object {
            if (!s.edges.use_table) return py::none();
            return py::make_tuple(small_array(s.edges.table.point),
                                  small_array(s.edges.table.normal));
          },
          [](Settings& s, const py::handle& plane) {
            if (plane.is_none()) {
              s.edges.use_table = false;
              return;
            }
            const auto t = plane.cast<py::tuple>();
            if (t.size() != 2) throw py::value_error("table_plane: expected (point, normal)");
            s.edges.use_table = true;
            s.edges.table.point = vec3(t[0], "table_plane point");
            const Vec3<double> n = vec3(t[1], "table_plane normal");
            if (!(n.norm() > 0)) throw py::value_error("table_plane: zero normal");
            s.edges.table.normal = n.normalized();
          },
          "(point, normal) of the table in the camera frame, or None (no near-table edges)")
      .def_property(
          "threads", [](const Settings& s) { return s.edges.threads; },
          [](Settings& s, int t) {
            if (t != 1 && t != 2) throw py::value_error("threads: 1 or 2");
            s.edges.threads = t;
          },
          "edge detector threads (results do not depend on it)")
      .def_readwrite("range", &Settings::range, "edge points farther from the model are ignored")
      .def_readwrite("use_icp", &Settings::use_icp)
      .def_readwrite("use_voronoi", &Settings::use_voronoi)
      .def_readwrite("voronoi_gain", &Settings::voronoi_gain)
      .def_readwrite("voronoi_shell", &Settings::voronoi_shell,
                     "only edge points this close (m) to a region's nearest one pull its point")
      .def_readwrite("min_in_view_fraction", &Settings::min_in_view_fraction,
                     "fewer of an opening's points in a camera's image: no edges from it")
      .def_readwrite("prediction", &Settings::prediction)
      .def_readwrite("min_edge_points", &Settings::min_edge_points)
      .def_readwrite("max_edge_points", &Settings::max_edge_points)
      .def_readwrite("occlusion_margin", &Settings::occlusion_margin)
      .def_readwrite("visibility_margin", &Settings::visibility_margin)
      .def_readwrite("free_space_margin", &Settings::free_space_margin)
      .def_property(
          "solver_iterations", [](const Settings& s) { return s.solver.iterations; },
          [](Settings& s, int n) {
            if (n < 1) throw py::value_error("solver_iterations: >= 1");
            s.solver.iterations = n;
          });

  using OD = perception::OpeningDiagnostics<double>;
  py::class_<OD>(m, "OpeningDiagnostics", "What the tracker did to one opening in one frame")
      .def_readonly("edge_points", &OD::edge_points)
      .def_readonly("occluded_points", &OD::occluded_points)
      .def_readonly("occluded", &OD::occluded, "not moved by vision (on-off occlusion)")
      .def_readonly("out_of_view", &OD::out_of_view,
                    "too few points in every camera's image: no edges (min_in_view_fraction)")
      .def_readonly("moved", &OD::moved)
      .def_readonly("icp_accepted", &OD::icp_accepted)
      .def_readonly("icp_rms_before", &OD::icp_rms_before)
      .def_readonly("icp_rms_after", &OD::icp_rms_after)
      .def_readonly("voronoi_moved", &OD::voronoi_moved)
      .def_readonly("free_space_moved", &OD::free_space_moved)
      .def_readonly("visible_points", &OD::visible_points)
      .def_readonly("hidden_points", &OD::hidden_points)
      .def_readonly("held_points", &OD::held_points);
  using FD = perception::FrameDiagnostics<double>;
  py::class_<FD>(m, "FrameDiagnostics", "Per-frame diagnostics of a Tracker")
      .def_readonly("openings", &FD::openings)
      .def_readonly("edge_pixels", &FD::edge_pixels)
      .def_readonly("occluded_openings", &FD::occluded_openings)
      .def_readonly("constraint_violation", &FD::constraint_violation)
      .def_readonly("ms_total", &FD::ms_total)
      .def_readonly("ms_edges", &FD::ms_edges)
      .def_readonly("ms_registration", &FD::ms_registration)
      .def_readonly("ms_solve", &FD::ms_solve);

  using T = perception::Tracker<double>;
  py::class_<T>(m, "Tracker",
                "Tracks every opening of a Garment in organized clouds (Sec. VII), one camera")
      .def(py::init<const Settings&>(), py::arg("settings") = Settings())
      .def_property("settings", &T::settings, &T::set_settings)
      .def("reset", &T::reset, "forget the motion history")
      .def(
          "track",
          [](T& t, Garment<double>& garment, const py::handle& cloud, const py::handle& mask) {
            const CloudView view = cloud_arg(cloud);
            py::array mask_holder;
            const std::uint8_t* foreign = mask_arg(mask, view.width(), view.height(), mask_holder);
            if (t.camera_count() != 1)
              throw py::value_error("track: the settings name more than one camera");
            py::gil_scoped_release release;
            return std::visit([&](const auto& c) { return t.track(garment, c, foreign); },
                              view.cloud);
          },
          py::arg("garment"), py::arg("cloud"), py::arg("mask") = py::none(),
          "One tracking step with an (H, W, 3) cloud (array or OrganizedCloud; float32 or "
          "float64, viewed in place) and an optional (H, W) mask of other objects (non-zero: "
          "the hand or robot arm). Returns the FrameDiagnostics (a copy).")
      .def("diagnostics", &T::diagnostics, "diagnostics of the last frame (a copy)");

  m.def(
      "boundary_error",
      [](const py::handle& model, const py::handle& truth) {
        const Points3<double> T = points3(truth, "boundary_error: truth", 1);
        return with_points(points_arg(model, "boundary_error: model", 1), [&](const auto& M) {
          return double(perception::boundary_error(M.template cast<double>(), T));
        });
      },
      py::arg("model"), py::arg("truth"),
      "Boundary error of a model opening against the true loop: the mean of the two directed "
      "mean point-to-polygon distances (units of the input).");
  m.def(
      "directed_mean_distance",
      [](const py::handle& a, const py::handle& b) {
        const Points3<double> B = points3(b, "directed_mean_distance: b", 1);
        return with_points(points_arg(a, "directed_mean_distance: a", 1), [&](const auto& A) {
          return double(perception::directed_mean_distance(A.template cast<double>(), B));
        });
      },
      py::arg("a"), py::arg("b"), "Mean distance from the vertices of a to the closed polygon b");
  m.def(
      "edge_coverage",
      [](const py::handle& loop, const py::handle& edges, double radius) {
        const Points3<double> L = points3(loop, "edge_coverage: loop", 1);
        return with_points(points_arg(edges, "edge_coverage: edges", 0, false),
                           [&](const auto& E) { return perception::edge_coverage(L, E, radius); });
      },
      py::arg("loop"), py::arg("edges"), py::arg("radius") = 0.01,
      "Fraction of the loop's vertices with an edge point within radius");
}

}  // namespace abcm::python
