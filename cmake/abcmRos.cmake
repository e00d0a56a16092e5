# SPDX-License-Identifier: BSD-3-Clause
include_guard(GLOBAL)
# ROS1 from Debian for the examples (docs/ros.md): no catkin, pkg-config for roscpp and the
# messages. Defines
#   abcm_ros_bag   (INTERFACE) writing bags: librosbag_storage and the messages of a bag
#                  (Debian: librosbag-storage-dev, libvisualization-msgs-dev, libtf2-msgs-dev);
#                  its pkg-config file requires pluginlib, which Debian ships for ament only
#                  (headers in /usr/include/<package>/), so the library and the include
#                  folders its bag.h needs are found directly
#   abcm_ros_node  (INTERFACE) a node: roscpp, tf2_ros, message_filters and abcm_ros_bag
#                  (Debian: libroscpp-dev, libtf2-ros-dev)
# and ABCM_ROS_BAG / ABCM_ROS_NODE (ON when found), ABCM_ROS_BAG_INCLUDE_DIRS and
# ABCM_ROS_BAG_LIBRARIES (what abcm_ros_bag carries, for a single source file).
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
# rosbag/bag.h -> pluginlib -> class_loader -> rcutils, rcpputils, ament_index_cpp
set(_abcm_bag_include_vars)
foreach(_pair pluginlib:pluginlib/class_loader.hpp class_loader:class_loader/class_loader.hpp
        rcutils:rcutils/types.h rcpputils:rcpputils/filesystem_helper.hpp
        ament_index_cpp:ament_index_cpp/get_package_prefix.hpp)
  string(REPLACE ":" ";" _pair ${_pair})
  list(GET _pair 0 _pkg)
  list(GET _pair 1 _header)
  find_path(ABCM_ROSBAG_${_pkg}_INCLUDE_DIR ${_header} PATH_SUFFIXES ${_pkg})
  list(APPEND _abcm_bag_include_vars ABCM_ROSBAG_${_pkg}_INCLUDE_DIR)
endforeach()
set(_abcm_bag_includes ${ABCM_ROSBAG_INCLUDE_DIR})
set(_abcm_bag_found ON)
foreach(_var IN LISTS _abcm_bag_include_vars)
  if(${_var})
    list(APPEND _abcm_bag_includes ${${_var}})
  else()
    set(_abcm_bag_found OFF)
  endif()
endforeach()
if(TARGET PkgConfig::ABCM_ROS_MSGS AND ABCM_ROSBAG_STORAGE_LIBRARY AND ABCM_ROSBAG_INCLUDE_DIR
   AND ABCM_CONSOLE_BRIDGE_LIBRARY AND _abcm_bag_found)
  set(ABCM_ROS_BAG ON)
  list(REMOVE_DUPLICATES _abcm_bag_includes)
  # /usr/include itself as -I would break the C++ headers' #include_next
  list(REMOVE_ITEM _abcm_bag_includes ${CMAKE_CXX_IMPLICIT_INCLUDE_DIRECTORIES} /usr/include)
  set(ABCM_ROS_BAG_INCLUDE_DIRS ${_abcm_bag_includes})
  set(ABCM_ROS_BAG_LIBRARIES ${ABCM_ROSBAG_STORAGE_LIBRARY} ${ABCM_CONSOLE_BRIDGE_LIBRARY}
                             PkgConfig::ABCM_ROS_MSGS)
  if(NOT TARGET abcm_ros_bag)
    add_library(abcm_ros_bag INTERFACE)
    target_include_directories(abcm_ros_bag SYSTEM INTERFACE ${ABCM_ROS_BAG_INCLUDE_DIRS})
    target_link_libraries(abcm_ros_bag INTERFACE ${ABCM_ROS_BAG_LIBRARIES})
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
