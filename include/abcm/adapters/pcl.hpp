// SPDX-License-Identifier: BSD-3-Clause
/// @file pcl.hpp
/// @brief PCL adapter (CMake component `pcl`, target abcm::pcl): organized
/// `pcl::PointCloud<PointXYZ / PointXYZRGB / PointXYZRGBA / ...>` as abcm's OrganizedCloud,
/// viewing the cloud's points without a copy.
///
/// ```cpp
/// #include <abcm/adapters/pcl.hpp>
/// pcl::PointCloud<pcl::PointXYZRGB> cloud = ...;  // organized (height > 1), e.g. a Kinect's
/// tracker.track(garment, abcm::adapters::organized_cloud(cloud));  // Tracker<double> too
/// ```
///
/// The view points into `cloud.points`: it is valid while the cloud is neither destroyed
/// nor resized. Any PCL point type with float x, y, z works; types with PCL's colour fields
/// (r, g, b) also give the view colour.
#pragma once

#include <pcl/point_cloud.h>
#include <pcl/point_types.h>
#include <pcl/type_traits.h>
#include <cstdint>
#include <stdexcept>

#include "../perception/organized_cloud.hpp"

namespace abcm::adapters {

/// @brief An organized PCL cloud as an OrganizedCloud<float> viewing `cloud.points` (x, y, z
/// of each point, PCL's NaN for missing depth; colour for point types with r, g, b).
/// @throws std::invalid_argument for an unorganized cloud (height 1) or a size mismatch.
template <class PointT>
perception::OrganizedCloud<float> organized_cloud(const pcl::PointCloud<PointT>& cloud) {
  static_assert(sizeof(PointT) % sizeof(float) == 0, "PCL point size is not whole floats");
  if (!cloud.isOrganized())
    throw std::invalid_argument(
        "abcm::adapters::organized_cloud: the PCL cloud is not organized (height 1); the "
        "tracker needs the sensor's width x height grid");
  if (cloud.points.size() != std::size_t(cloud.width) * std::size_t(cloud.height))
    throw std::invalid_argument("abcm::adapters::organized_cloud: points.size() != width * height");
  const PointT& first = cloud.points.front();
  const auto* base = reinterpret_cast<const std::uint8_t*>(&first);
  const Index stride = Index(sizeof(PointT) / sizeof(float));
  perception::OrganizedCloud<float> view(&first.x, Index(cloud.width), Index(cloud.height), stride);
  if constexpr (pcl::traits::has_color_v<PointT>)
    view.set_colour(base, Index(sizeof(PointT)),
                    Index(reinterpret_cast<const std::uint8_t*>(&first.r) - base),
                    Index(reinterpret_cast<const std::uint8_t*>(&first.g) - base),
                    Index(reinterpret_cast<const std::uint8_t*>(&first.b) - base));
  return view;
}

}  // namespace abcm::adapters
