// SPDX-License-Identifier: BSD-3-Clause
/// @file io.hpp
/// @brief Umbrella header of abcm::io: the file formats (JSON, PNG, PCD, PLY, SVG).
///
/// Every reader rejects malformed input with an abcm::io::IoError whose message
/// names the file and the problem; see docs/file-formats.md.
#pragma once

#include "io/error.hpp"
#include "io/json.hpp"
#include "io/limits.hpp"
#include "io/pcd.hpp"
#include "io/ply.hpp"
#include "io/png.hpp"
#include "io/point_cloud.hpp"
#include "io/svg.hpp"
#include "io/yaml.hpp"
