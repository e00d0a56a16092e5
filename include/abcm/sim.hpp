// SPDX-License-Identifier: BSD-3-Clause
/// @file sim.hpp
/// @brief Umbrella header of abcm::sim: garment templates and meshes, cloth on the core
/// solver, a simulated Kinect (rendering and noise), scenarios with exact ground truth.
/// See docs/simulation.md.
#pragma once

#include "sim/camera.hpp"
#include "sim/cloth.hpp"
#include "sim/cloth_prior.hpp"
#include "sim/dressing_truth.hpp"
#include "sim/dressing_world.hpp"
#include "sim/garment_mesh.hpp"
#include "sim/garment_template.hpp"
#include "sim/hand.hpp"
#include "sim/image.hpp"
#include "sim/photo.hpp"
#include "sim/renderer.hpp"
#include "sim/scenario.hpp"
#include "sim/sensor.hpp"
#include "sim/table_heights.hpp"
#include "sim/template_io.hpp"
#include "sim/truth_io.hpp"
