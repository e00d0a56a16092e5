// SPDX-License-Identifier: BSD-3-Clause
/// @file robot.hpp
/// @brief Umbrella header of the robot layer (Sec. II, VIII-C): PA-10 kinematics,
/// inverse kinematics, grasp heuristic, opening-size monitor, rod trajectory and the
/// dressing task.
#pragma once

#include "abcm.hpp"
#include "robot/dressing_task.hpp"
#include "robot/grasp.hpp"
#include "robot/inverse_kinematics.hpp"
#include "robot/opening_monitor.hpp"
#include "robot/pa10.hpp"
#include "robot/rod_trajectory.hpp"
#include "robot/serial_chain.hpp"
