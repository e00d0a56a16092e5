// SPDX-License-Identifier: BSD-3-Clause
/// @file sim_rosbag.hpp
/// @brief `abcm sim --rosbag out.bag` (built when librosbag is found): a simulated scenario as
/// a ROS1 bag, the messages a Kinect driver and a robot publish plus the ground truth
/// (topics and frames in docs/ros.md).
#pragma once

#include <ros/time.h>
#include <rosbag/bag.h>
#include <sensor_msgs/CameraInfo.h>
#include <sensor_msgs/Image.h>
#include <sensor_msgs/PointCloud2.h>
#include <tf2_msgs/TFMessage.h>
#include <visualization_msgs/MarkerArray.h>

#include <Eigen/Geometry>
#include <abcm/core/geometry/writhe.hpp>
#include <abcm/sim.hpp>
#include <cmath>
#include <cstring>
#include <string>
#include <vector>

#include "../ros/markers.hpp"
#include "sim_recording.hpp"

namespace abcm::cli {

/// Topics and frames of a simulated bag (docs/ros.md "The simulated bag").
struct BagNames {
  std::string points = "/camera/depth_registered/points";  ///< organized PointCloud2
  std::string camera_info = "/camera/rgb/camera_info";     ///< CameraInfo of the cloud
  std::string depth = "/camera/depth_registered/image";    ///< 32FC1 depth, metres, NaN = none
  std::string mask = "/camera/hand_mask";                  ///< mono8, 255 = hand or arm
  std::string truth = "/abcm/truth/openings";              ///< true loops, MarkerArray
  std::string truth_state = "/abcm/truth/state";           ///< true S and writhe (state cloud)
  std::string table_frame = "table";                       ///< z = 0 is the table top, z up
  std::string camera_frame = "camera_rgb_optical_frame";   ///< the cloud's frame
  std::string hand_frame = "hand";  ///< the grasp point and hand rotation, while grasping
};

/// The stamp of a simulated frame: 1 s (ROS time 0 means "no time") plus the frame's time.
inline ros::Time bag_stamp(double time) {
  return ros::Time(1.0 + time);
}

/// @brief A geometry_msgs transform `parent` <- `child` at `stamp`: x_parent = R x_child + t.
inline geometry_msgs::TransformStamped bag_transform(const Eigen::Matrix3d& R,
                                                     const Eigen::Vector3d& t,
                                                     const ros::Time& stamp,
                                                     const std::string& parent,
                                                     const std::string& child) {
  geometry_msgs::TransformStamped tf;
  tf.header.stamp = stamp;
  tf.header.frame_id = parent;
  tf.child_frame_id = child;
  tf.transform.translation.x = t.x();
  tf.transform.translation.y = t.y();
  tf.transform.translation.z = t.z();
  const Eigen::Quaterniond q(R);
  tf.transform.rotation.x = q.x();
  tf.transform.rotation.y = q.y();
  tf.transform.rotation.z = q.z();
  tf.transform.rotation.w = q.w();
  return tf;
}

/// @brief Writes the frames of a simulated scenario to a bag, one stamp per frame: the
/// organized cloud (FLOAT32 x, y, z and a packed rgb, as openni / realsense drivers publish
/// it), the registered depth image (32FC1), their CameraInfo, the hand mask, the true loops and
/// their S, the camera pose once on /tf_static and the hand's pose on /tf while it holds the
/// garment.
class SimBagWriter {
 public:
  /// @brief Opens `path` for writing (replaces it) for the scenario `sim` (camera 0).
  /// @throws rosbag::BagException when the file cannot be written.
  SimBagWriter(const std::string& path, const sim::Scenario<double>& sim, BagNames names = {})
      : names_(std::move(names)), camera_(sim.camera()) {
    bag_.open(path, rosbag::bagmode::Write);
  }

  /// @brief Writes one frame (render() or step() of the scenario given to the constructor).
  void write(const sim::Frame<double>& frame) {
    const ros::Time stamp = bag_stamp(double(frame.time));
    if (!static_written_) {
      tf2_msgs::TFMessage tf;
      tf.transforms.push_back(bag_transform(camera_.rotation, camera_.translation, stamp,
                                            names_.table_frame, names_.camera_frame));
      bag_.write("/tf_static", stamp, tf);
      static_written_ = true;
    }
    if (frame.truth.grasped) {
      tf2_msgs::TFMessage tf;
      tf.transforms.push_back(bag_transform(frame.truth.hand_rotation, frame.truth.hand, stamp,
                                            names_.table_frame, names_.hand_frame));
      bag_.write("/tf", stamp, tf);
    }
    set_camera_info(stamp);
    bag_.write(names_.camera_info, stamp, info_);
    set_cloud(frame, stamp);
    bag_.write(names_.points, stamp, cloud_);
    set_depth(frame, stamp);
    bag_.write(names_.depth, stamp, depth_);
    set_mask(frame, stamp);
    bag_.write(names_.mask, stamp, mask_);
    set_truth(frame.truth, stamp);
    bag_.write(names_.truth, stamp, truth_);
    bag_.write(names_.truth_state, stamp, truth_state_);
  }

  /// Closes the bag (also done by the destructor).
  void close() { bag_.close(); }

 private:
  void set_camera_info(const ros::Time& stamp) {
    const auto& k = camera_.intrinsics;
    info_.header.stamp = stamp;
    info_.header.frame_id = names_.camera_frame;
    info_.width = std::uint32_t(k.width);
    info_.height = std::uint32_t(k.height);
    info_.distortion_model = "plumb_bob";
    info_.D.assign(5, 0.0);
    info_.K = {k.fx, 0, k.cx, 0, k.fy, k.cy, 0, 0, 1};
    info_.R = {1, 0, 0, 0, 1, 0, 0, 0, 1};
    info_.P = {k.fx, 0, k.cx, 0, 0, k.fy, k.cy, 0, 0, 0, 1, 0};
  }

  // x, y, z FLOAT32 at 0, 4, 8 and rgb (b, g, r, 0 bytes) at 12: 16 bytes a point
  void set_cloud(const sim::Frame<double>& frame, const ros::Time& stamp) {
    const io::PointCloud<double>& c = frame.cloud;
    cloud_.header.stamp = stamp;
    cloud_.header.frame_id = names_.camera_frame;
    cloud_.width = std::uint32_t(c.width);
    cloud_.height = std::uint32_t(c.height);
    if (cloud_.fields.empty()) {
      const char* names[] = {"x", "y", "z", "rgb"};
      cloud_.fields.resize(4);
      for (std::uint32_t f = 0; f < 4; ++f) {
        cloud_.fields[f].name = names[f];
        cloud_.fields[f].offset = 4 * f;
        cloud_.fields[f].datatype = sensor_msgs::PointField::FLOAT32;
        cloud_.fields[f].count = 1;
      }
    }
    cloud_.is_bigendian = false;
    cloud_.point_step = 16;
    cloud_.row_step = cloud_.point_step * cloud_.width;
    cloud_.is_dense = false;
    const std::size_t n = std::size_t(c.width * c.height);
    cloud_.data.resize(n * cloud_.point_step);
    const bool colour = c.rgba.size() == 4 * n;
    for (std::size_t i = 0; i < n; ++i) {
      std::uint8_t* p = cloud_.data.data() + i * cloud_.point_step;
      const float xyz[3] = {float(c.xyz(0, Index(i))), float(c.xyz(1, Index(i))),
                            float(c.xyz(2, Index(i)))};
      std::memcpy(p, xyz, sizeof(xyz));
      const std::uint8_t bgra[4] = {colour ? c.rgba[4 * i + 2] : std::uint8_t(0),
                                    colour ? c.rgba[4 * i + 1] : std::uint8_t(0),
                                    colour ? c.rgba[4 * i] : std::uint8_t(0), 0};
      std::memcpy(p + 12, bgra, 4);
    }
  }

  // the registered depth the cloud is computed from (REP 118: 32FC1 metres, NaN = no depth)
  void set_depth(const sim::Frame<double>& frame, const ros::Time& stamp) {
    const sim::DepthImage& d = frame.depth;
    depth_.header.stamp = stamp;
    depth_.header.frame_id = names_.camera_frame;
    depth_.width = std::uint32_t(d.cols());
    depth_.height = std::uint32_t(d.rows());
    depth_.encoding = "32FC1";
    depth_.is_bigendian = false;
    depth_.step = depth_.width * 4;
    depth_.data.resize(std::size_t(depth_.step) * depth_.height);
    std::memcpy(depth_.data.data(), d.data(), depth_.data.size());  // row-major floats
  }

  void set_mask(const sim::Frame<double>& frame, const ros::Time& stamp) {
    const io::Image8 m = hand_mask(frame.label);
    mask_.header.stamp = stamp;
    mask_.header.frame_id = names_.camera_frame;
    mask_.width = std::uint32_t(m.width);
    mask_.height = std::uint32_t(m.height);
    mask_.encoding = "mono8";
    mask_.is_bigendian = false;
    mask_.step = mask_.width;
    mask_.data = m.data;
  }

  void set_truth(const sim::FrameTruth<double>& truth, const ros::Time& stamp) {
    const std::size_t n = truth.openings.size();
    if (truth_.markers.size() != n + 1) {
      std::vector<std::string> names;
      for (const auto& o : truth.openings)
        names.push_back(o.name);
      ros_node::init_garment_markers(truth_, names, names_.table_frame, 0.1f, 0.9f, 0.1f);
      ros_node::init_state(truth_state_, n, names_.table_frame);
    }
    for (std::size_t k = 0; k < n; ++k) {
      const auto& o = truth.openings[k];
      ros_node::set_loop(truth_.markers[k], o.loop_table);
      ros_node::OpeningState s;
      s.centre = o.loop_table.rowwise().mean();
      s.s = double(o.opening_size);
      s.writhe = writhe(o.loop_table);
      s.edge_points = int(std::count(o.visible.begin(), o.visible.end(), char(1)));
      ros_node::set_state(truth_state_, k, s);
    }
    // the skeleton's branches: central point, then the branch's points (end point last)
    const auto& sk = truth.skeleton;
    ros_node::set_skeleton(
        truth_.markers[n], Index(sk.branches.size()),
        [&](Index b) { return sk.branches[std::size_t(b)].cols() + 1; },
        [&](Index b, Index k) -> Eigen::Vector3d {
          return k == 0 ? sk.center : Eigen::Vector3d(sk.branches[std::size_t(b)].col(k - 1));
        });
    for (auto& m : truth_.markers)
      m.header.stamp = stamp;
    truth_state_.header.stamp = stamp;
  }

  rosbag::Bag bag_;
  BagNames names_;
  sim::Camera<double> camera_;
  bool static_written_ = false;
  sensor_msgs::CameraInfo info_;
  sensor_msgs::PointCloud2 cloud_;
  sensor_msgs::Image depth_, mask_;
  visualization_msgs::MarkerArray truth_;
  sensor_msgs::PointCloud2 truth_state_;
};

}  // namespace abcm::cli
