# SPDX-License-Identifier: BSD-3-Clause
include_guard(GLOBAL)
# ROS1 from Debian for the examples (docs/ros.md): no catkin, pkg-config for roscpp and the
# messages. Defines
#   abcm_ros_bag   (INTERFACE) writing bags: librosbag_storage and the messages of a bag
#                  (Debian: librosbag-storage-dev, libvisualization-msgs-dev, libtf2-msgs-dev);
#                  its pkg-config file requires pluginlib, which Debian ships for ament only,
#                  so the library is found directly
#   abcm_ros_node  (INTERFACE) a node: roscpp, tf2_ros, message_filters and abcm_ros_bag
#                  (Debian: libroscpp-dev, libtf2-ros-dev)
# and ABCM_ROS_BAG / ABCM_ROS_NODE (ON when found).
set(ABCM_ROS_BAG OFF)
set(ABCM_ROS_NODE OFF)
find_package(PkgConfig QUIET)
if(PKG_CONFIG_FOUND)
  pkg_check_modules(ABCM_ROS_MSGS QUIET IMPORTED_TARGET sensor_msgs visualization_msgs tf2_msgs
                    geometry_msgs std_msgs roscpp_serialization rostime)
  pkg_check_modules(ABCM_ROSCPP QUIET IMPORTED_TARGET roscpp tf2_ros)
endif()
find_library(ABCM_ROSBAG_STORAGE_LIBRARY rosbag_storage)
find_path(ABCM_ROSBAG_INCLUDE_DIR rosbag/bag.h)
find_library(ABCM_CONSOLE_BRIDGE_LIBRARY console_bridge)
if(TARGET PkgConfig::ABCM_ROS_MSGS AND ABCM_ROSBAG_STORAGE_LIBRARY AND ABCM_ROSBAG_INCLUDE_DIR
   AND ABCM_CONSOLE_BRIDGE_LIBRARY)
  set(ABCM_ROS_BAG ON)
  if(NOT TARGET abcm_ros_bag)
    add_library(abcm_ros_bag INTERFACE)
    target_include_directories(abcm_ros_bag SYSTEM INTERFACE ${ABCM_ROSBAG_INCLUDE_DIR})
    target_link_libraries(abcm_ros_bag INTERFACE ${ABCM_ROSBAG_STORAGE_LIBRARY}
                          ${ABCM_CONSOLE_BRIDGE_LIBRARY} PkgConfig::ABCM_ROS_MSGS)
  endif()
  if(TARGET PkgConfig::ABCM_ROSCPP)
    set(ABCM_ROS_NODE ON)
    if(NOT TARGET abcm_ros_node)
      add_library(abcm_ros_node INTERFACE)
      target_link_libraries(abcm_ros_node INTERFACE abcm_ros_bag PkgConfig::ABCM_ROSCPP)
    endif()
  endif()
endif()
message(STATUS "abcm: ROS1 bags (abcm sim --rosbag): ${ABCM_ROS_BAG}; "
               "ROS1 node (abcm_tracker_node): ${ABCM_ROS_NODE}")
