// SPDX-License-Identifier: BSD-3-Clause
/// @file perception.hpp
/// @brief Umbrella header of abcm/perception: organized clouds, normals and edges,
/// reverse ICP, the Voronoi step, occlusion and the garment Tracker (Sec. VII).
#pragma once

#include "abcm.hpp"
#include "perception/cloud_traits.hpp"
#include "perception/edges.hpp"
#include "perception/hand_estimate.hpp"
#include "perception/metrics.hpp"
#include "perception/organized_cloud.hpp"
#include "perception/registration.hpp"
#include "perception/tracker.hpp"
