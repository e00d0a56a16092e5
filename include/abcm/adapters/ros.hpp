// SPDX-License-Identifier: BSD-3-Clause
/// @file ros.hpp
/// @brief ROS1 adapter (CMake component `ros`, target abcm::ros): `sensor_msgs` messages as
/// abcm's organized clouds and RGB-D frames, without copies.
///
/// Conversion only: every function returns a view of the message's `data` (the message must
/// outlive it and not be resized) and checks what it relies on with a clear error: the
/// fields x, y, z (name, datatype, count, adjacent offsets), the point and row steps, the
/// data size, the byte order (`is_bigendian` must be the machine's), image encodings (REP
/// 118: `16UC1` / `mono16` millimetres, `32FC1` / `64FC1` metres) and the camera matrix.
///
/// ```cpp
/// #include <abcm/adapters/ros.hpp>
/// void on_cloud(const sensor_msgs::PointCloud2& msg) {  // organized, from the sensor driver
///   tracker.track(garment, abcm::adapters::organized_cloud<float>(msg));
/// }
/// ```
#pragma once

#include <sensor_msgs/CameraInfo.h>
#include <sensor_msgs/Image.h>
#include <sensor_msgs/PointCloud2.h>
#include <sensor_msgs/PointField.h>

#include <cstdint>
#include <cstring>
#include <stdexcept>
#include <string>
#include <type_traits>

#include "../init/rgbd.hpp"
#include "../perception/organized_cloud.hpp"

namespace abcm::adapters {

namespace detail {

[[noreturn]] inline void ros_error(const std::string& what) {
  throw std::invalid_argument("abcm::adapters (ROS): " + what);
}

// True on a big-endian machine (messages must be in the machine's byte order).
inline bool host_big_endian() {
  const std::uint16_t one = 1;
  unsigned char first = 0;
  std::memcpy(&first, &one, 1);
  return first == 0;
}

inline void require_host_order(std::uint8_t is_bigendian, const char* what) {
  if (bool(is_bigendian) != host_big_endian())
    ros_error(std::string(what) + " is " + (is_bigendian ? "big" : "little") +
              "-endian, this machine is not: convert the byte order first");
}

// The PointField datatype of a scalar (FLOAT32 for float, FLOAT64 for double).
template <class S>
constexpr std::uint8_t point_field_type() {
  static_assert(std::is_same_v<S, float> || std::is_same_v<S, double>,
                "abcm::adapters::organized_cloud: float (FLOAT32) or double (FLOAT64) fields");
  return std::is_same_v<S, float> ? sensor_msgs::PointField::FLOAT32
                                  : sensor_msgs::PointField::FLOAT64;
}

// The field called `name`, or null.
template <class Msg>
const sensor_msgs::PointField* find_field(const Msg& msg, const char* name) {
  for (const auto& f : msg.fields)
    if (f.name == name) return &f;
  return nullptr;
}

// The scalar type of a depth image encoding: 2 (uint16 millimetres), 4 (float), 8 (double).
inline std::size_t depth_bytes(const std::string& encoding) {
  if (encoding == "16UC1" || encoding == "mono16") return 2;
  if (encoding == "32FC1") return 4;
  if (encoding == "64FC1") return 8;
  return 0;
}

}  // namespace detail

/// @brief Pinhole intrinsics of a `sensor_msgs::CameraInfo` (its K matrix: fx = K[0],
/// fy = K[4], cx = K[2], cy = K[5]; the image is assumed rectified, D is not applied).
/// @throws std::invalid_argument when fx or fy is not positive (an uncalibrated camera).
template <class Scalar = double>
perception::PinholeIntrinsics<Scalar> intrinsics(const sensor_msgs::CameraInfo& info) {
  if (!(info.K[0] > 0) || !(info.K[4] > 0))
    detail::ros_error("CameraInfo K has no positive focal lengths (uncalibrated camera?)");
  return {Scalar(info.K[0]), Scalar(info.K[4]), Scalar(info.K[2]), Scalar(info.K[5])};
}

/// @brief An organized `sensor_msgs::PointCloud2` (height > 1, e.g. from openni2_launch or
/// realsense2_camera with an ordered cloud) as an OrganizedCloud viewing its data: point
/// (u, v) is the point at `data[v * row_step + u * point_step]`. `Scalar` is the fields'
/// type: float for FLOAT32 x, y, z (what drivers publish), double for FLOAT64. A packed
/// colour field `rgb` or `rgba` (b, g, r, a bytes) is attached when the rows are unpadded.
/// @throws std::invalid_argument for an unorganized cloud, a missing x, y or z field, fields
/// of another type, with a count other than 1 or not adjacent (y = x + 1 scalar, z = y + 1),
/// steps that are not whole scalars or too short, too little data, or another byte order.
template <class Scalar>
perception::OrganizedCloud<Scalar> organized_cloud(const sensor_msgs::PointCloud2& msg) {
  constexpr std::uint8_t type = detail::point_field_type<Scalar>();
  constexpr std::size_t s = sizeof(Scalar);
  if (msg.height < 2)
    detail::ros_error("PointCloud2 is unorganized (height " + std::to_string(msg.height) +
                      "): the tracker needs the sensor's pixel grid");
  detail::require_host_order(msg.is_bigendian, "PointCloud2");
  const sensor_msgs::PointField* xyz[3] = {
      detail::find_field(msg, "x"), detail::find_field(msg, "y"), detail::find_field(msg, "z")};
  for (int d = 0; d < 3; ++d) {
    const char* name = d == 0 ? "x" : d == 1 ? "y" : "z";
    if (!xyz[d]) detail::ros_error(std::string("PointCloud2 has no field '") + name + "'");
    if (xyz[d]->datatype != type)
      detail::ros_error(std::string("PointCloud2 field '") + name + "' has datatype " +
                        std::to_string(int(xyz[d]->datatype)) + ", expected " +
                        std::to_string(int(type)) + (s == 4 ? " (FLOAT32)" : " (FLOAT64)"));
    if (xyz[d]->count != 1)
      detail::ros_error(std::string("PointCloud2 field '") + name + "' has count " +
                        std::to_string(xyz[d]->count) + ", expected 1");
  }
  const std::size_t x = xyz[0]->offset;
  if (xyz[1]->offset != x + s || xyz[2]->offset != x + 2 * s || x % s != 0)
    detail::ros_error("PointCloud2 fields x, y, z are not adjacent scalars (offsets " +
                      std::to_string(x) + ", " + std::to_string(xyz[1]->offset) + ", " +
                      std::to_string(xyz[2]->offset) + ")");
  const std::size_t W = msg.width, H = msg.height;
  if (msg.point_step % s != 0 || msg.point_step < x + 3 * s)
    detail::ros_error("PointCloud2 point_step " + std::to_string(msg.point_step) +
                      " is not whole scalars or shorter than x, y, z");
  if (msg.row_step % s != 0 || msg.row_step < W * msg.point_step)
    detail::ros_error("PointCloud2 row_step " + std::to_string(msg.row_step) +
                      " is not whole scalars or shorter than width * point_step");
  if (msg.data.size() < (H - 1) * msg.row_step + W * msg.point_step)
    detail::ros_error("PointCloud2 data has " + std::to_string(msg.data.size()) +
                      " bytes, fewer than height x row_step");
  const std::uint8_t* base = msg.data.data();
  if (reinterpret_cast<std::uintptr_t>(base) % alignof(Scalar) != 0)
    detail::ros_error("PointCloud2 data is not aligned for its scalar type");
  perception::OrganizedCloud<Scalar> cloud(reinterpret_cast<const Scalar*>(base + x), Index(W),
                                           Index(H), Index(msg.point_step / s),
                                           Index(msg.row_step / s));
  const sensor_msgs::PointField* rgb = detail::find_field(msg, "rgb");
  if (!rgb) rgb = detail::find_field(msg, "rgba");
  if (rgb && msg.row_step == W * msg.point_step && rgb->offset + 4 <= msg.point_step)
    cloud.set_colour(base + rgb->offset, Index(msg.point_step), 2, 1, 0);  // b, g, r, a bytes
  return cloud;
}

/// @brief A depth `sensor_msgs::Image` with its `CameraInfo` as a DepthImageCloud (points
/// computed on access, no copy). `Depth` must match the encoding: `std::uint16_t` for
/// `16UC1` / `mono16` (millimetres, scale 0.001), `float` for `32FC1`, `double` for `64FC1`
/// (metres).
/// @throws std::invalid_argument for another encoding, byte order, a step that is not whole
/// pixels, too little data, a CameraInfo of another size or without focal lengths.
template <class Scalar, class Depth>
perception::DepthImageCloud<Scalar, Depth> depth_cloud(const sensor_msgs::Image& depth,
                                                       const sensor_msgs::CameraInfo& info) {
  const std::size_t bytes = detail::depth_bytes(depth.encoding);
  if (bytes == 0)
    detail::ros_error("depth Image encoding '" + depth.encoding +
                      "' is not a depth encoding (16UC1, mono16, 32FC1, 64FC1)");
  if (bytes != sizeof(Depth) || (bytes == 2 && !std::is_same_v<Depth, std::uint16_t>) ||
      (bytes > 2 && !std::is_floating_point_v<Depth>))
    detail::ros_error("depth Image encoding '" + depth.encoding +
                      "' does not match the Depth type (16UC1: std::uint16_t, 32FC1: float, "
                      "64FC1: double)");
  detail::require_host_order(depth.is_bigendian, "depth Image");
  if (depth.step % sizeof(Depth) != 0 || depth.step < depth.width * sizeof(Depth))
    detail::ros_error("depth Image step " + std::to_string(depth.step) + " is not whole pixels");
  if (depth.data.size() < std::size_t(depth.height) * depth.step)
    detail::ros_error("depth Image data is shorter than height x step");
  if ((info.width != 0 || info.height != 0) &&
      (info.width != depth.width || info.height != depth.height))
    detail::ros_error("CameraInfo is for " + std::to_string(info.width) + " x " +
                      std::to_string(info.height) + ", the depth Image is " +
                      std::to_string(depth.width) + " x " + std::to_string(depth.height));
  if (reinterpret_cast<std::uintptr_t>(depth.data.data()) % alignof(Depth) != 0)
    detail::ros_error("depth Image data is not aligned for its pixel type");
  return perception::DepthImageCloud<Scalar, Depth>(
      reinterpret_cast<const Depth*>(depth.data.data()), Index(depth.width), Index(depth.height),
      intrinsics<Scalar>(info), Scalar(bytes == 2 ? 0.001 : 1.0),
      Index(depth.step / sizeof(Depth)));
}

/// @brief A colour `sensor_msgs::Image` (`rgb8` or `bgr8`), an optional registered depth Image
/// (null: colour only; `Depth` as for depth_cloud()) and the CameraInfo as the RGB-D frame of
/// abcm::init::initialise_rgbd().
/// @throws std::invalid_argument for other encodings, sizes that differ (not registered) or
/// the errors of depth_cloud().
template <class Depth>
init::RgbdFrame<Depth> rgbd_frame(const sensor_msgs::Image& colour, const sensor_msgs::Image* depth,
                                  const sensor_msgs::CameraInfo& info) {
  if (colour.encoding != "rgb8" && colour.encoding != "bgr8")
    detail::ros_error("colour Image encoding '" + colour.encoding + "', expected rgb8 or bgr8");
  if (colour.step < 3 * colour.width ||
      colour.data.size() < std::size_t(colour.height) * colour.step)
    detail::ros_error("colour Image step or data too short");
  init::RgbdFrame<Depth> f;
  f.width = int(colour.width);
  f.height = int(colour.height);
  f.colour = colour.data.data();
  f.colour_row_bytes = colour.step;
  f.bgr = colour.encoding == "bgr8";
  const auto K = intrinsics<double>(info);
  f.fx = K.fx;
  f.fy = K.fy;
  f.cx = K.cx;
  f.cy = K.cy;
  if (depth) {
    if (depth->width != colour.width || depth->height != colour.height)
      detail::ros_error("depth and colour Images differ in size (not registered)");
    depth_cloud<double, Depth>(*depth, info);  // checks encoding, order, steps, data, size
    f.depth = reinterpret_cast<const Depth*>(depth->data.data());
    f.depth_row_stride = depth->step / sizeof(Depth);
    f.depth_scale = detail::depth_bytes(depth->encoding) == 2 ? 0.001 : 1.0;
  }
  return f;
}

}  // namespace abcm::adapters
