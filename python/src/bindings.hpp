// SPDX-License-Identifier: BSD-3-Clause
/// @file bindings.hpp
/// @brief The binding functions of the Python module, one per layer (one file each).
#pragma once

#include <pybind11/pybind11.h>

#include <string>

namespace abcm::python {

/// Core geometry: polygon measures, writhe, linking number, resampling (bind_geometry.cpp).
void bind_geometry(pybind11::module_& m);
/// Garment models: categories, geometry, parameters, factories, Garment (bind_garment.cpp).
void bind_garment(pybind11::module_& m);
/// abcm.perception: organized clouds, Tracker, metrics (bind_perception.cpp).
void bind_perception(pybind11::module_& m);
/// abcm.init: RGB-D initialisation from colour and depth arrays (bind_init.cpp).
void bind_init(pybind11::module_& m);
/// abcm.sim: templates, scenarios, frames and ground truth (bind_sim.cpp).
void bind_sim(pybind11::module_& m);
/// The garment-template directory of the module (the package sets it to the installed one).
std::string template_directory();

}  // namespace abcm::python
