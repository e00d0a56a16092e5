// SPDX-License-Identifier: BSD-3-Clause
/// @file init.hpp
/// @brief Umbrella header of the initialisation layer (Sec. VI): mask to polygon, turning
/// function matching, opening search (Eq. 25), skeleton deformation, back-projection.
#pragma once

#include "abcm.hpp"
#include "init/colour_mixture.hpp"
#include "init/colour_segmentation.hpp"
#include "init/contour.hpp"
#include "init/debug_overlay.hpp"
#include "init/evaluation.hpp"
#include "init/grabcut.hpp"
#include "init/initialiser.hpp"
#include "init/opening_search.hpp"
#include "init/rgbd.hpp"
#include "init/segmentation.hpp"
#include "init/turning_function.hpp"
