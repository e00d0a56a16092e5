// SPDX-License-Identifier: BSD-3-Clause
/// @file abcm.hpp
/// @brief Umbrella header of the abcm core: geometry, constraints, solver, models.
#pragma once

#include "core/config.hpp"
#include "core/constraints/alignment.hpp"
#include "core/constraints/angle.hpp"
#include "core/constraints/connectedness.hpp"
#include "core/constraints/constraint.hpp"
#include "core/constraints/distance.hpp"
#include "core/constraints/min_distance.hpp"
#include "core/constraints/planarity.hpp"
#include "core/constraints/segment_distance.hpp"
#include "core/constraints/writhe.hpp"
#include "core/geometry/particle_store.hpp"
#include "core/geometry/polygon.hpp"
#include "core/geometry/rigid_motion.hpp"
#include "core/geometry/segment.hpp"
#include "core/geometry/writhe.hpp"
#include "core/models/abcm_builder.hpp"
#include "core/models/boundary_component.hpp"
#include "core/models/dressing_path.hpp"
#include "core/models/garment.hpp"
#include "core/models/garment_factories.hpp"
#include "core/models/non_penetration.hpp"
#include "core/models/skeleton.hpp"
#include "core/models/uncoiling.hpp"
#include "core/solver/solver.hpp"
