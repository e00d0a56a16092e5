// SPDX-License-Identifier: BSD-3-Clause
/// @file math_constants.hpp
/// @brief Test-only constants shared by the test files (one definition per unity build).
#pragma once

namespace abcm::test {

inline constexpr double kPi = 3.14159265358979323846;

}  // namespace abcm::test
