// SPDX-License-Identifier: BSD-3-Clause
/// @file bind_garment.cpp
/// @brief Python bindings of the garment models (Sec. IV-V): categories, GarmentGeometry,
/// the parameters, the factories and Garment<double>, whose points Python sees in place.
#include <pybind11/stl.h>

#include <abcm/abcm.hpp>
#include <string>
#include <vector>

#include "arrays.hpp"
#include "bindings.hpp"

namespace abcm::python {

namespace {

using G = Garment<double>;

GarmentCategory category_arg(const py::handle& c) {
  if (py::isinstance<GarmentCategory>(c)) return c.cast<GarmentCategory>();
  if (py::isinstance<py::str>(c)) {
    const std::string name = c.cast<std::string>();
    if (const auto cat = garment_category_from_name(name)) return *cat;
    std::string known;
    for (GarmentCategory k : all_garment_categories())
      known += std::string(known.empty() ? "" : ", ") + garment_category_name(k);
    throw py::value_error("unknown garment category '" + name + "' (" + known + ")");
  }
  throw py::type_error("garment category: expected a GarmentCategory or its name");
}

/// A geometry from Python: [(name, points), ...] openings and one branch per opening.
GarmentGeometry<double> make_geometry(const py::handle& category, const py::list& openings,
                                      const py::list& branches, const py::handle& center,
                                      Index entry) {
  GarmentGeometry<double> g;
  g.category = category_arg(category);
  for (const auto& o : openings) {
    const auto t = o.cast<py::tuple>();
    if (t.size() != 2) throw py::value_error("openings: expected (name, points) pairs");
    const std::string name = t[0].cast<std::string>();
    g.openings.push_back({name, points3(t[1], "opening '" + name + "'", 3)});
  }
  for (std::size_t b = 0; b < branches.size(); ++b)
    g.branches.push_back(points3(branches[b], "branch " + std::to_string(b), 1));
  g.center = vec3(center, "center");
  g.entry = entry;
  return g;
}

py::list opening_list(const GarmentGeometry<double>& g) {
  py::list out;
  for (const auto& o : g.openings)
    out.append(py::make_tuple(o.name, rows_array(o.loop)));
  return out;
}

/// (n, 3) writable view of store points [first, first + count) of the garment `self`.
py::array store_view(const py::object& self, Index first, Index count) {
  G& g = self.cast<G&>();
  return rows_view(g.store().positions().data() + 3 * first, count, self);
}

}  // namespace

void bind_garment(py::module_& m) {
  auto cat = py::enum_<GarmentCategory>(m, "GarmentCategory", "Garment category (Sec. VI)");
  for (GarmentCategory c : all_garment_categories()) {
    std::string upper = garment_category_name(c);
    for (auto& ch : upper)
      ch = char(std::toupper(static_cast<unsigned char>(ch)));
    cat.value(upper.c_str(), c);
  }
  cat.def_property_readonly(
      "label", [](GarmentCategory c) { return garment_category_name(c); },
      "the category's name, e.g. 'pants'");
  m.def(
      "garment_categories",
      [] {
        std::vector<std::string> names;
        for (GarmentCategory c : all_garment_categories())
          names.push_back(garment_category_name(c));
        return names;
      },
      "Names of the garment categories ('leg_warmer', 'pants', ...).");

  py::class_<GarmentGeometry<double>>(
      m, "GarmentGeometry",
      "A garment model's shape: openings (name, (n, 3) loop), entry opening b_0, skeleton "
      "centre and one branch per opening ((k, 3), from next to the centre to the end point).")
      .def(py::init(&make_geometry), py::arg("category"), py::arg("openings"), py::arg("branches"),
           py::arg("center"), py::arg("entry") = 0)
      .def_property_readonly("category",
                             [](const GarmentGeometry<double>& g) { return g.category; })
      .def_readonly("entry", &GarmentGeometry<double>::entry, "index of b_0")
      .def_property_readonly("center",
                             [](const GarmentGeometry<double>& g) { return small_array(g.center); })
      .def_property_readonly("openings", &opening_list, "[(name, (n, 3) array)] (copies)")
      .def_property_readonly("opening_names",
                             [](const GarmentGeometry<double>& g) {
                               std::vector<std::string> n;
                               for (const auto& o : g.openings)
                                 n.push_back(o.name);
                               return n;
                             })
      .def_property_readonly("branches", [](const GarmentGeometry<double>& g) {
        py::list out;
        for (const auto& b : g.branches)
          out.append(rows_array(b));
        return out;
      });

  py::class_<AbcmParameters<double>>(m, "AbcmParameters",
                                     "ABCM constraints of every opening (Sec. IV)")
      .def(py::init<>())
      .def_readwrite("smoothness", &AbcmParameters<double>::smoothness, "k_s in [0, 1] (Eq. 10)")
      .def_readwrite("planarity", &AbcmParameters<double>::planarity, "k_Pl in [0, 1] (Eq. 20)")
      .def_readwrite("stretch_tolerance", &AbcmParameters<double>::stretch_tolerance,
                     "segment lengths within d (1 +- t) (Eq. 2); 0 = equality")
      .def_readwrite("max_writhe", &AbcmParameters<double>::max_writhe, "d_Wr of Eq. (13)")
      .def_readwrite("min_distance_factor", &AbcmParameters<double>::min_distance_factor)
      .def_readwrite("use_distance", &AbcmParameters<double>::use_distance, "C1")
      .def_readwrite("use_angle", &AbcmParameters<double>::use_angle, "C2")
      .def_readwrite("use_planarity", &AbcmParameters<double>::use_planarity, "C4")
      .def_readwrite("use_writhe", &AbcmParameters<double>::use_writhe, "C3")
      .def_static("unconstrained", &AbcmParameters<double>::unconstrained,
                  "no constraints (pure vision)")
      .def_static("without_entanglement_constraints",
                  &AbcmParameters<double>::without_entanglement_constraints,
                  "no planarity and no writhe constraint");

  py::class_<AttachmentParameters<double>>(m, "AttachmentParameters", "C5 / C6 (Eq. 21, 24)")
      .def(py::init<>())
      .def_readwrite("use_connectedness", &AttachmentParameters<double>::use_connectedness)
      .def_readwrite("use_alignment", &AttachmentParameters<double>::use_alignment)
      .def_readwrite("connection_distance", &AttachmentParameters<double>::connection_distance)
      .def_readwrite("alignment_tolerance", &AttachmentParameters<double>::alignment_tolerance);

  py::class_<GarmentParameters<double>>(m, "GarmentParameters", "All parameters of a garment model")
      .def(py::init<>())
      .def_readwrite("abcm", &GarmentParameters<double>::abcm)
      .def_readwrite("attachment", &GarmentParameters<double>::attachment)
      .def_readwrite("boundary_inverse_mass", &GarmentParameters<double>::boundary_inverse_mass)
      .def_readwrite("skeleton_inverse_mass", &GarmentParameters<double>::skeleton_inverse_mass)
      .def_readwrite("predict_skeleton", &GarmentParameters<double>::predict_skeleton);

  m.def(
      "default_garment_geometry",
      [](const py::handle& category, Index points_per_opening, double scale, double flatness) {
        DefaultGarmentOptions<double> o;
        o.points_per_opening = points_per_opening;
        o.scale = scale;
        o.flatness = flatness;
        return default_garment_geometry(category_arg(category), o);
      },
      py::arg("category"), py::arg("points_per_opening") = 32, py::arg("scale") = 1.0,
      py::arg("flatness") = 0.5,
      "The default geometry of a category (child size, lying on the table z = 0).");
  m.def(
      "make_garment",
      [](const py::handle& category, const GarmentParameters<double>& params,
         Index points_per_opening, double scale, double flatness) {
        DefaultGarmentOptions<double> o;
        o.points_per_opening = points_per_opening;
        o.scale = scale;
        o.flatness = flatness;
        return make_garment(category_arg(category), params, o);
      },
      py::arg("category"), py::arg("params") = GarmentParameters<double>(),
      py::arg("points_per_opening") = 32, py::arg("scale") = 1.0, py::arg("flatness") = 0.5,
      "A Garment of a category with its default geometry.");

  py::class_<SolverStatistics<double>>(m, "SolverStatistics", "What a solve did")
      .def_readonly("max_violation_before", &SolverStatistics<double>::max_violation_before)
      .def_readonly("max_violation_after", &SolverStatistics<double>::max_violation_after)
      .def_readonly("iterations", &SolverStatistics<double>::iterations)
      .def_readonly("projections", &SolverStatistics<double>::projections);

  py::class_<G>(m, "Garment",
                "A whole-garment model (openings, skeleton, constraints; double precision). "
                "Point arrays it returns are (n, 3) views of its memory: writing to them moves "
                "the model's points.")
      .def(py::init<const GarmentGeometry<double>&, const GarmentParameters<double>&>(),
           py::arg("geometry"), py::arg("params") = GarmentParameters<double>())
      .def_property_readonly("category", &G::category)
      .def_property_readonly("opening_count", &G::opening_count)
      .def_property_readonly("opening_names",
                             [](const G& g) {
                               std::vector<std::string> n;
                               for (const auto& o : g.openings())
                                 n.push_back(o.name);
                               return n;
                             })
      .def_property_readonly("entry_index", &G::entry_index, "index of b_0")
      .def_property_readonly("target_indices", &G::target_indices, "the openings but b_0")
      .def(
          "find_opening",
          [](const G& g, const std::string& name) {
            const Index k = g.find_opening(name);
            if (k < 0) throw py::key_error("no opening '" + name + "'");
            return k;
          },
          py::arg("name"))
      .def(
          "opening_points",
          [](const py::object& self, Index k) {
            const auto& c = self.cast<const G&>().opening(k).component;
            return store_view(self, c.first, c.count);
          },
          py::arg("k"), "Points of opening k, a writable (n, 3) view")
      .def_property_readonly(
          "positions",
          [](const py::object& self) {
            return store_view(self, 0, self.cast<const G&>().store().size());
          },
          "All particles (openings, then the skeleton), a writable (n, 3) view")
      .def_property_readonly(
          "skeleton_points",
          [](const G& g) {
            // the central point, then every branch
            const auto& s = g.skeleton();
            Points3<double> P(3, 1);
            P.col(0) = g.store().positions().col(s.center);
            for (const auto& b : s.branches) {
              P.conservativeResize(3, P.cols() + b.count);
              P.rightCols(b.count) = g.store().positions().middleCols(b.first, b.count);
            }
            return rows_array(P);
          },
          "The skeleton: central point, then each branch's points (a copy)")
      .def(
          "center", [](const G& g) { return small_array(g.center()); }, "skeleton centre")
      .def(
          "opening_center", [](const G& g, Index k) { return small_array(g.opening_center(k)); },
          py::arg("k"))
      .def(
          "opening_normal", [](const G& g, Index k) { return small_array(g.opening_normal(k)); },
          py::arg("k"), "Eq. (14) normal of opening k (into the garment)")
      .def(
          "solve",
          [](G& g, int iterations) {
            if (iterations < 1) throw py::value_error("solve: iterations must be >= 1");
            SolverSettings<double> s;
            s.iterations = iterations;
            py::gil_scoped_release release;
            return g.solve(s);
          },
          py::arg("iterations") = 10, "Projects all constraints (Eq. 1)")
      .def("max_violation", &G::max_violation)
      .def("geometry", &G::geometry, "The current shape as a GarmentGeometry")
      .def_property_readonly("parameters", &G::parameters)
      .def("set_parameters", &G::set_parameters, py::arg("params"))
      .def("rebuild_constraints", &G::rebuild_constraints,
           "Rest lengths and angles from the current state")
      .def("reset_reference", &G::reset_reference)
      .def(
          "grasp_near",
          [](G& g, int id, const py::handle& point, const py::handle& rotation,
             const py::handle& translation, double radius, double reach, const py::object& facing) {
            GraspSettings<double> s;
            s.radius = radius;
            s.reach = reach;
            if (!facing.is_none()) s.facing = vec3(facing, "facing");
            const RigidMotion<double> pose{mat3(rotation, "rotation"),
                                           vec3(translation, "translation")};
            return g.grasp_near(id, vec3(point, "point"), pose, s);
          },
          py::arg("id"), py::arg("point"), py::arg("rotation"), py::arg("translation"),
          py::arg("radius") = 0.015, py::arg("reach") = 0.08, py::arg("facing") = py::none(),
          "Grasp `id` at the tool point; returns the store indices held. `facing`: the side "
          "the fingers come from (e.g. the table's normal): they pinch the layer facing them")
      .def(
          "set_grasp_pose",
          [](G& g, int id, const py::handle& rotation, const py::handle& translation) {
            g.set_grasp_pose(id, {mat3(rotation, "rotation"), vec3(translation, "translation")});
          },
          py::arg("id"), py::arg("rotation"), py::arg("translation"))
      .def("release", &G::release, py::arg("id"))
      .def("holds", &G::holds, py::arg("id"))
      .def("__repr__", [](const G& g) {
        return "<abcm.Garment " + std::string(garment_category_name(g.category())) + ", " +
               std::to_string(g.opening_count()) + " openings>";
      });
}

}  // namespace abcm::python
