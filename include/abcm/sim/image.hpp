// SPDX-License-Identifier: BSD-3-Clause
/// @file image.hpp
/// @brief The image types of the simulated sensor: those of abcm::io, so frames are written
/// (io::write_png, io::write_depth_png) and read back without conversion.
#pragma once

#include <cstdint>

#include "../io/png.hpp"

namespace abcm::sim {

/// Registered depth in metres (camera z), height x width row-major, NaN where missing.
using DepthImage = io::DepthImage<float>;
/// 8-bit RGB colour (3 channels).
using ColorImage = io::Image8;
/// Per-pixel object label (1 channel, see PixelLabel).
using LabelImage = io::Image8;

/// What a pixel of the noise-free rendering shows.
enum PixelLabel : std::uint8_t {
  kLabelNone = 0,     ///< nothing (beyond the table)
  kLabelTable = 1,    ///< the table top
  kLabelGarment = 2,  ///< the garment
  kLabelHand = 3      ///< the hand / arm occluder
};

}  // namespace abcm::sim
