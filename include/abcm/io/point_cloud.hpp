// SPDX-License-Identifier: BSD-3-Clause
/// @file point_cloud.hpp
/// @brief The in-memory point cloud of abcm::io (PCD and PLY points).
#pragma once

#include <Eigen/Core>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include "../core/config.hpp"
#include "error.hpp"

namespace abcm {
namespace io {

/// @brief A point cloud, organized (`width x height`, like a depth image) or not
/// (`height == 1`), with optional 8-bit colour.
///
/// `xyz` is one contiguous `3 x (width * height)` column-major matrix in row-major
/// pixel order: point (u, v) (column u, row v) is column `v * width + u`. A missing
/// measurement is a point with NaN coordinates. `rgba`, when not empty, holds 4
/// bytes r, g, b, a per point in the same order. Both buffers can be wrapped
/// without copying, e.g. by `abcm::perception::OrganizedCloud::from_packed(xyz, w, h)`
/// with `set_colour(rgba.data(), 4)`.
template <class Scalar_>
struct PointCloud {
  /// Coordinate type.
  using Scalar = Scalar_;

  /// Points per row.
  Index width = 0;
  /// Rows (1 for an unorganized cloud).
  Index height = 1;
  /// Coordinates, 3 x (width * height), metres; NaN = missing.
  Points3<Scalar> xyz;
  /// Empty, or 4 * width * height bytes: r, g, b, a per point.
  std::vector<std::uint8_t> rgba;
  /// Sensor pose of PCD files: translation tx ty tz, then quaternion qw qx qy qz.
  std::array<double, 7> viewpoint = {0, 0, 0, 1, 0, 0, 0};

  /// An empty cloud.
  PointCloud() = default;
  /// @brief A `w x h` cloud of missing (NaN) points, with black opaque colour if `colour`.
  PointCloud(Index w, Index h, bool colour = false) : width(w), height(h), xyz(3, w * h) {
    xyz.setConstant(std::numeric_limits<Scalar>::quiet_NaN());
    if (colour) {
      rgba.assign(static_cast<std::size_t>(4 * w * h), 0);
      for (std::size_t i = 3; i < rgba.size(); i += 4)
        rgba[i] = 255;
    }
  }

  /// Number of points, width * height.
  Index size() const { return width * height; }
  /// Whether colour is present.
  bool has_colour() const { return !rgba.empty(); }
  /// Whether the cloud is organized (more than one row).
  bool is_organized() const { return height > 1; }
  /// Column of point (u, v) in xyz.
  Index index(Index u, Index v) const { return v * width + u; }
  /// Whether point i has three finite coordinates.
  bool is_valid(Index i) const { return xyz.col(i).allFinite(); }
  /// Number of points without three finite coordinates.
  Index missing_count() const {
    Index n = 0;
    for (Index i = 0; i < xyz.cols(); ++i)
      n += is_valid(i) ? 0 : 1;
    return n;
  }

  /// @brief Checks that the buffers match width and height.
  /// @throws IoError naming `source` otherwise.
  void check(const std::string& source) const {
    if (width < 0 || height < 0)
      throw IoError(
          source, "negative cloud size " + std::to_string(width) + " x " + std::to_string(height));
    if (xyz.cols() != size())
      throw IoError(source, "cloud has " + std::to_string(xyz.cols()) +
                                " points, expected width * height = " + std::to_string(size()));
    if (!rgba.empty() && rgba.size() != static_cast<std::size_t>(4 * size()))
      throw IoError(source, "cloud colour has " + std::to_string(rgba.size()) +
                                " bytes, expected 4 per point");
  }
};

/// Single-precision point cloud.
using PointCloudf = PointCloud<float>;
/// Double-precision point cloud.
using PointCloudd = PointCloud<double>;

}  // namespace io
}  // namespace abcm
