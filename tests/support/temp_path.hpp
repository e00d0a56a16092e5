// SPDX-License-Identifier: BSD-3-Clause
/// @file temp_path.hpp
/// @brief Test-only: paths for scratch files in the system's temporary folder.
#pragma once

#include <filesystem>
#include <random>
#include <string>

namespace abcm::test {

/// A path in the temporary folder, `abcm_test_<tag>_<name>`; the random tag is drawn once per
/// process, so that test processes running in parallel do not share files.
inline std::string temp_path(const std::string& name) {
  static const std::string tag = std::to_string(std::random_device{}());
  return (std::filesystem::temp_directory_path() / ("abcm_test_" + tag + "_" + name)).string();
}

}  // namespace abcm::test
