<?xml version="1.0"?>
<!-- SPDX-License-Identifier: BSD-3-Clause -->
<!-- The ROS package of abcm_tracker_node (docs/ros.md): lets roslaunch and rosrun find the
     node in the build tree (ROS_PACKAGE_PATH=<build>/examples/ros). Built with CMake, not
     catkin. -->
<package format="2">
  <name>abcm</name>
  <version>0.1.0</version>
  <description>Active Boundary Component Models: garment-opening tracking for robotic
    dressing (abcm_tracker_node)</description>
  <maintainer email="abcm@localhost">abcm developers</maintainer>
  <license>BSD-3-Clause</license>
  <depend>roscpp</depend>
  <depend>sensor_msgs</depend>
  <depend>visualization_msgs</depend>
  <depend>tf2_ros</depend>
</package>
