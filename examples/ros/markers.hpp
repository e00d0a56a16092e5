// SPDX-License-Identifier: BSD-3-Clause
/// @file markers.hpp
/// @brief The ROS messages of abcm_tracker_node and of `abcm sim --rosbag` (docs/ros.md):
/// openings and skeleton as a visualization_msgs/MarkerArray, the per-opening state as a
/// stamped sensor_msgs/PointCloud2 (one point per opening), and the way back from a marker to
/// a loop for the loopback test. Filled in place: once sized, a message is rewritten every
/// frame without allocating.
#pragma once

#include <sensor_msgs/PointCloud2.h>
#include <sensor_msgs/PointField.h>
#include <std_msgs/Header.h>
#include <visualization_msgs/MarkerArray.h>

#include <Eigen/Core>
#include <abcm/core/config.hpp>
#include <cstdint>
#include <cstring>
#include <stdexcept>
#include <string>
#include <vector>

namespace abcm::ros_node {

/// Namespace of the opening markers (one LINE_STRIP per opening, id = opening index).
inline const char* const kOpeningsNs = "openings";
/// Namespace of the skeleton marker (one LINE_LIST: every branch from the central point).
inline const char* const kSkeletonNs = "skeleton";
/// The fields of the state cloud after x, y, z (the opening's centre), all FLOAT32.
inline const char* const kStateFields[] = {"S", "writhe", "occluded", "lost", "edge_points"};
/// Number of FLOAT32 values per state point (x, y, z and kStateFields).
constexpr int kStateValues = 8;

/// @brief Sizes `msg` for `openings` opening markers and one skeleton marker in `frame`,
/// coloured (r, g, b); the opening names go to the markers' `text` (RViz does not draw it on
/// a LINE_STRIP; readers find the openings by it).
inline void init_garment_markers(visualization_msgs::MarkerArray& msg,
                                 const std::vector<std::string>& names, const std::string& frame,
                                 float r, float g, float b) {
  msg.markers.resize(names.size() + 1);
  for (std::size_t k = 0; k <= names.size(); ++k) {
    visualization_msgs::Marker& m = msg.markers[k];
    const bool skeleton = k == names.size();
    m.header.frame_id = frame;
    m.ns = skeleton ? kSkeletonNs : kOpeningsNs;
    m.id = skeleton ? 0 : int(k);
    m.type =
        skeleton ? visualization_msgs::Marker::LINE_LIST : visualization_msgs::Marker::LINE_STRIP;
    m.action = visualization_msgs::Marker::ADD;
    m.pose.orientation.w = 1;
    m.scale.x = skeleton ? 0.004 : 0.006;  // line width, m
    m.color.r = r;
    m.color.g = g;
    m.color.b = b;
    m.color.a = skeleton ? 0.6f : 1.0f;
    m.text = skeleton ? std::string("skeleton") : names[k];
  }
}

/// @brief Writes the closed loop `P` (3 x N, marker frame) into the LINE_STRIP `m` (N + 1
/// points: the first repeated at the end).
template <class Derived>
void set_loop(visualization_msgs::Marker& m, const Eigen::MatrixBase<Derived>& P) {
  const Index n = P.cols();
  m.points.resize(std::size_t(n + 1));
  for (Index i = 0; i <= n; ++i) {
    const Index j = i == n ? 0 : i;
    m.points[std::size_t(i)].x = double(P(0, j));
    m.points[std::size_t(i)].y = double(P(1, j));
    m.points[std::size_t(i)].z = double(P(2, j));
  }
}

/// @brief Writes a skeleton into the LINE_LIST `m`: for each of `branches` branches the
/// segments from the central point along `point(b, k)`, k = 1 ... `size(b)` - 1 (k = 0 is the
/// central point), as pairs of points.
template <class PointFn, class SizeFn>
void set_skeleton(visualization_msgs::Marker& m, Index branches, const SizeFn& size,
                  const PointFn& point) {
  std::size_t n = 0;
  for (Index b = 0; b < branches; ++b)
    n += 2 * std::size_t(size(b) - 1);
  m.points.resize(n);
  std::size_t i = 0;
  for (Index b = 0; b < branches; ++b)
    for (Index k = 1; k < size(b); ++k)
      for (Index e = k - 1; e <= k; ++e, ++i) {
        const auto p = point(b, e);
        m.points[i].x = double(p.x());
        m.points[i].y = double(p.y());
        m.points[i].z = double(p.z());
      }
}

/// @brief The loop of an opening marker (its LINE_STRIP without the closing point), 3 x N.
/// @throws std::invalid_argument for a marker that is not a closed LINE_STRIP of 4 or more
/// points.
inline Points3<double> loop_of(const visualization_msgs::Marker& m) {
  const std::size_t n = m.points.size();
  if (m.type != visualization_msgs::Marker::LINE_STRIP || n < 4)
    throw std::invalid_argument("marker " + m.ns + "/" + std::to_string(m.id) +
                                " is not a closed LINE_STRIP of 3 or more points");
  Points3<double> P(3, Index(n - 1));
  for (std::size_t i = 0; i + 1 < n; ++i)
    P.col(Index(i)) << m.points[i].x, m.points[i].y, m.points[i].z;
  return P;
}

/// @brief Sizes the state message for `openings` openings in `frame`: a PointCloud2 of width
/// `openings`, height 1, FLOAT32 fields x, y, z (the opening's centre) and kStateFields;
/// point k is opening k (the order of the opening markers).
inline void init_state(sensor_msgs::PointCloud2& msg, std::size_t openings,
                       const std::string& frame) {
  msg.header.frame_id = frame;
  msg.height = 1;
  msg.width = std::uint32_t(openings);
  msg.fields.resize(kStateValues);
  const char* xyz[] = {"x", "y", "z"};
  for (int f = 0; f < kStateValues; ++f) {
    msg.fields[std::size_t(f)].name = f < 3 ? xyz[f] : kStateFields[f - 3];
    msg.fields[std::size_t(f)].offset = std::uint32_t(4 * f);
    msg.fields[std::size_t(f)].datatype = sensor_msgs::PointField::FLOAT32;
    msg.fields[std::size_t(f)].count = 1;
  }
  msg.is_bigendian = false;
  msg.point_step = 4 * kStateValues;
  msg.row_step = msg.point_step * msg.width;
  msg.is_dense = true;
  msg.data.resize(msg.row_step);
}

/// One opening's state as published (the fields of the state cloud).
struct OpeningState {
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();  ///< mean of the loop's points
  double s = 0;                                      ///< relative opening size S (Eq. 26)
  double writhe = 0;                                 ///< writhe of the loop (Eq. 11-12)
  bool occluded = false;                             ///< not moved by vision this frame
  bool lost = false;                                 ///< no edges for `lost_frames` frames in a row
  int edge_points = 0;                               ///< edge points used this frame
};

/// @brief Writes opening `k`'s state into the state cloud (init_state()).
inline void set_state(sensor_msgs::PointCloud2& msg, std::size_t k, const OpeningState& s) {
  const float v[kStateValues] = {float(s.centre.x()), float(s.centre.y()), float(s.centre.z()),
                                 float(s.s),          float(s.writhe),     s.occluded ? 1.f : 0.f,
                                 s.lost ? 1.f : 0.f,  float(s.edge_points)};
  std::memcpy(msg.data.data() + k * msg.point_step, v, sizeof(v));
}

/// @brief Reads opening `k`'s state back from a state cloud written by set_state().
/// @throws std::invalid_argument for a message of another layout.
inline OpeningState state_of(const sensor_msgs::PointCloud2& msg, std::size_t k) {
  if (msg.point_step != 4 * kStateValues || msg.fields.size() != std::size_t(kStateValues) ||
      k >= msg.width || msg.data.size() < (k + 1) * msg.point_step)
    throw std::invalid_argument("not an abcm state cloud with opening " + std::to_string(k));
  float v[kStateValues];
  std::memcpy(v, msg.data.data() + k * msg.point_step, sizeof(v));
  OpeningState s;
  s.centre = Eigen::Vector3d(v[0], v[1], v[2]);
  s.s = v[3];
  s.writhe = v[4];
  s.occluded = v[5] != 0;
  s.lost = v[6] != 0;
  s.edge_points = int(v[7]);
  return s;
}

}  // namespace abcm::ros_node
