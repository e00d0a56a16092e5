// SPDX-License-Identifier: BSD-3-Clause
/// @file table_heights.hpp
/// @brief Per-pixel height above the table of a simulated frame: the input of the depth
/// pre-segmentation of Sec. VI.
#pragma once

#include <cmath>
#include <limits>
#include <vector>

#include "scenario.hpp"

namespace abcm::sim {

/// @brief Height above the table plane z = 0 (metres) of every pixel of `frame`'s organized
/// cloud (row-major, NaN where the depth is missing). Needs `make_cloud` (the default).
template <class Scalar>
std::vector<float> heights_above_table(const Frame<Scalar>& frame, const Camera<Scalar>& camera) {
  const Index n = frame.cloud.xyz.cols();
  std::vector<float> h(std::size_t(n), std::numeric_limits<float>::quiet_NaN());
  for (Index p = 0; p < n; ++p) {
    const Vec3<Scalar> x = frame.cloud.xyz.col(p);
    if (x.allFinite()) h[std::size_t(p)] = float(camera.to_table(x).z());
  }
  return h;
}

}  // namespace abcm::sim
