// SPDX-License-Identifier: BSD-3-Clause
/// @file bind_geometry.cpp
/// @brief Python bindings of the core geometry: polygon measures (Eq. 14, 26), writhe
/// (Eq. 11-13), linking numbers and resampling. Every function reads a point set of shape
/// (n, 3) or (3, n), float32 or float64, in place.
#include <abcm/core/geometry/polygon.hpp>
#include <abcm/core/geometry/writhe.hpp>

#include "arrays.hpp"
#include "bindings.hpp"

namespace abcm::python {

namespace {

/// Calls `f(map)` on the point set `obj` (finite, at least `min_points` points).
template <class F>
auto on_points(const py::handle& obj, const char* what, Index min_points, F&& f) {
  return with_points(points_arg(obj, what, min_points), f);
}

const char* kPoints =
    "points: the vertices of a closed polygon, shape (n, 3) or (3, n), float32 or float64 "
    "(read in place, not copied)";

}  // namespace

void bind_geometry(py::module_& m) {
  py::enum_<WritheStatus>(m, "WritheStatus", "Whether a writhe value is defined")
      .value("OK", WritheStatus::Ok)
      .value("NEARLY_SELF_INTERSECTING", WritheStatus::NearlySelfIntersecting)
      .value("SELF_INTERSECTING", WritheStatus::SelfIntersecting)
      .value("TOO_FEW_POINTS", WritheStatus::TooFewPoints)
      .value("NON_FINITE", WritheStatus::NonFinite);

  py::class_<WritheResult<double>>(m, "WritheResult", "A writhe value and whether it is defined")
      .def_readonly("value", &WritheResult<double>::value, "writhe (Eq. 11), always finite")
      .def_readonly("status", &WritheResult<double>::status, "WritheStatus")
      .def_readonly("clearance", &WritheResult<double>::clearance,
                    "smallest distance of non-adjacent segments over the mean segment length")
      .def_property_readonly("defined", &WritheResult<double>::defined,
                             "True when the value is defined (OK or NEARLY_SELF_INTERSECTING)")
      .def("__repr__", [](const WritheResult<double>& r) {
        return "WritheResult(value=" + std::to_string(r.value) + ", status='" +
               to_string(r.status) + "')";
      });

  py::class_<CwfWrithe<double>>(m, "CwfWrithe", "Eq. (12): Wr = Lk - Tw")
      .def_readonly("writhe", &CwfWrithe<double>::writhe, "Wr = Lk - Tw")
      .def_readonly("twist", &CwfWrithe<double>::twist, "Tw of the ribbon")
      .def_readonly("linking_number", &CwfWrithe<double>::linking_number,
                    "Lk of the curve and its companion")
      .def_readonly("linking_residual", &CwfWrithe<double>::linking_residual,
                    "distance of the Gauss integral from the integer Lk")
      .def_readonly("status", &CwfWrithe<double>::status, "WritheStatus");

  m.def(
      "arc_length",
      [](py::handle p) {
        return on_points(p, "arc_length", 1, [](const auto& P) { return double(arc_length(P)); });
      },
      py::arg("points"),
      (std::string("Arc length L of a closed polygon (Eq. 20, 26).\n") + kPoints).c_str());
  m.def(
      "mean_point",
      [](py::handle p) {
        return on_points(p, "mean_point", 1, [](const auto& P) {
          return small_array(Vec3<double>(mean_point(P).template cast<double>()));
        });
      },
      py::arg("points"), "Mean of the vertices m_p (Eq. 15, 21), shape (3,).");
  m.def(
      "polygon_normal",
      [](py::handle p) {
        return on_points(p, "polygon_normal", 1, [](const auto& P) {
          return small_array(Vec3<double>(polygon_normal(P).template cast<double>()));
        });
      },
      py::arg("points"),
      "Shoelace normal n_p (Eq. 14): length twice the area, right-hand rule, shape (3,).");
  m.def(
      "polygon_area",
      [](py::handle p) {
        return on_points(p, "polygon_area", 1,
                         [](const auto& P) { return double(polygon_area(P)); });
      },
      py::arg("points"), "Enclosed vector area |n_p| / 2 of a closed polygon.");
  m.def(
      "relative_opening_size",
      [](py::handle p) {
        return on_points(p, "relative_opening_size", 1,
                         [](const auto& P) { return double(relative_opening_size(P)); });
      },
      py::arg("points"),
      "Relative opening size S = 4 pi A / L^2 in [0, 1] (Eq. 26): 1 for a circle.");
  m.def(
      "internal_angles",
      [](py::handle p) {
        return on_points(p, "internal_angles", 3, [](const auto& P) {
          const VecX<double> a = internal_angles(P).template cast<double>();
          return small_array(a);
        });
      },
      py::arg("points"), "Internal angle at every vertex in [0, pi] (Eq. 5), shape (n,).");
  m.def(
      "best_fit_plane",
      [](py::handle p) {
        return on_points(p, "best_fit_plane", 1, [](const auto& P) {
          const auto plane = best_fit_plane(P);
          return py::make_tuple(small_array(Vec3<double>(plane.point.template cast<double>())),
                                small_array(Vec3<double>(plane.normal.template cast<double>())),
                                double(plane.rms_distance));
        });
      },
      py::arg("points"),
      "Least-squares plane: (point, unit normal oriented like n_p, rms distance).");
  m.def(
      "resample_closed",
      [](py::handle p, Index count) {
        if (count < 1) throw py::value_error("resample_closed: count must be >= 1");
        return on_points(p, "resample_closed", 1, [count](const auto& P) -> py::array {
          return rows_array(resample_closed(P, count));
        });
      },
      py::arg("points"), py::arg("count"),
      "The closed polyline resampled to `count` points evenly spaced by arc length, shape "
      "(count, 3), the dtype of the input.");
  m.def(
      "writhe",
      [](py::handle p) {
        return on_points(p, "writhe", 1, [](const auto& P) { return double(writhe(P)); });
      },
      py::arg("points"),
      "Writhe Wr of a closed polygon (Eq. 11): the exact discrete Gauss integral. Fewer than "
      "4 points give 0; a self-intersecting polygon has no writhe (see writhe_with_status).");
  m.def(
      "writhe_with_status",
      [](py::handle p, double near_tolerance) {
        const PointsArg a = points_arg(p, "writhe_with_status", 1, false);
        return with_points(a, [near_tolerance](const auto& P) {
          WritheOptions<double> o;
          o.near_tolerance = near_tolerance;
          return writhe_with_status(P.template cast<double>(), o);
        });
      },
      py::arg("points"), py::arg("near_tolerance") = 1e-3,
      "Writhe and whether it is defined (WritheResult); NaN input gives status NON_FINITE.");
  m.def(
      "writhe_cwf",
      [](py::handle p) {
        return on_points(p, "writhe_cwf", 1, [](const auto& P) {
          return writhe_cwf(P.template cast<double>().eval());
        });
      },
      py::arg("points"), "Writhe by the Calugareanu-White-Fuller theorem, Wr = Lk - Tw (Eq. 12).");
  m.def(
      "writhe_gradient",
      [](py::handle p) {
        return on_points(p, "writhe_gradient", 1, [](const auto& P) {
          const Points3<double> Q = P.template cast<double>();
          Points3<double> G = Points3<double>::Zero(3, Q.cols());
          writhe_gradient(Q, G);
          return rows_array(G);
        });
      },
      py::arg("points"), "Analytic gradient dWr/dp_k of the writhe, shape (n, 3), float64.");
  m.def(
      "gauss_linking_integral",
      [](py::handle a, py::handle b) {
        const Points3<double> A = points3(a, "gauss_linking_integral: a", 2);
        return on_points(b, "gauss_linking_integral: b", 2,
                         [&](const auto& B) { return gauss_linking_integral(A, B); });
      },
      py::arg("a"), py::arg("b"), "Gauss linking integral of two closed polygons.");
  m.def(
      "linking_number",
      [](py::handle a, py::handle b) {
        const Points3<double> A = points3(a, "linking_number: a", 2);
        return on_points(b, "linking_number: b", 2, [&](const auto& B) {
          const LinkingNumber l = linking_number(A, B);
          return py::make_tuple(l.value, l.residual);
        });
      },
      py::arg("a"), py::arg("b"),
      "Linking number of two disjoint closed polygons: (integer, distance from it).");
}

}  // namespace abcm::python
