// SPDX-License-Identifier: BSD-3-Clause
/// @file abcm_tracker_node.cpp
/// @brief abcm_tracker_node: the ROS1 garment-opening tracker (tracker_node.hpp, docs/ros.md).
///
///   rosrun abcm abcm_tracker_node _model:=model.json
///       points:=/camera/depth_registered/points camera_info:=/camera/rgb/camera_info
#include <ros/ros.h>

#include <exception>

#include "tracker_node.hpp"

int main(int argc, char** argv) {
  ros::init(argc, argv, "abcm_tracker");
  ros::NodeHandle nh, pnh("~");
  try {
    abcm::ros_node::TrackerNode node(nh, pnh);
    ros::spin();
  } catch (const std::exception& e) {
    ROS_FATAL("abcm_tracker_node: %s", e.what());
    return 1;
  }
  return 0;
}
