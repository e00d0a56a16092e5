// SPDX-License-Identifier: BSD-3-Clause
/// @file module.cpp
/// @brief The extension module abcm._abcm (re-exported by the package abcm): the core in the
/// top level, the layers as submodules perception, init and sim.
#include <abcm/io/error.hpp>

#include "bindings.hpp"

PYBIND11_MODULE(_abcm, m) {
  m.doc() = "abcm: Active Boundary Component Models for garment openings (C++ core, pybind11)";
  // abcm::io errors (file, position, reason) are ValueErrors of their own class.
  pybind11::register_exception<abcm::io::IoError>(m, "IoError", PyExc_ValueError);
  abcm::python::bind_geometry(m);
  abcm::python::bind_garment(m);
  auto perception = m.def_submodule("perception", "Tracking garment openings in point clouds");
  abcm::python::bind_perception(perception);
  auto init = m.def_submodule("init", "Initialisation from an RGB-D image (Sec. VI)");
  abcm::python::bind_init(init);
  auto sim = m.def_submodule("sim", "Simulated scenes with ground truth");
  abcm::python::bind_sim(sim);
}
