# SPDX-License-Identifier: BSD-3-Clause
# The ROS1 node abcm_tracker_node (docs/ros.md), built when roscpp, tf2_ros and the messages are
# found (cmake/abcmRos.cmake). This folder of the build tree is a ROS package (package.xml,
# the node, launch/), so `ROS_PACKAGE_PATH=<build>/examples/ros roslaunch abcm
# abcm_tracker.launch model:=...` finds it.
set(_node_libs abcm::abcm abcm::io abcm::sim abcm::perception abcm::init abcm::ros abcm_ros_node
               Threads::Threads)
add_executable(abcm_tracker_node abcm_tracker_node.cpp)
target_link_libraries(abcm_tracker_node PRIVATE ${_node_libs})
abcm_set_warnings(abcm_tracker_node)
# plays a bag of `abcm sim --rosbag` to the node and checks its openings (the loopback test)
add_executable(abcm_bag_check abcm_bag_check.cpp ${PROJECT_SOURCE_DIR}/examples/cli/options.cpp)
target_link_libraries(abcm_bag_check PRIVATE ${_node_libs} CLI11::CLI11)
abcm_set_warnings(abcm_bag_check)
configure_file(package.xml ${CMAKE_CURRENT_BINARY_DIR}/package.xml COPYONLY)
configure_file(launch/abcm_tracker.launch ${CMAKE_CURRENT_BINARY_DIR}/launch/abcm_tracker.launch
               COPYONLY)

# Loopback test (label ros): its own roscore on a free port, the node through the launch file,
# a simulated lift bag played in lockstep, the openings against the truth and `abcm track`.
if(ABCM_BUILD_TESTS)
  add_test(NAME ros:node_loopback
    COMMAND bash ${PROJECT_SOURCE_DIR}/tests/ros/node_loopback.sh $<TARGET_FILE:abcm_cli>
            $<TARGET_FILE:abcm_bag_check> ${CMAKE_CURRENT_BINARY_DIR})
  set_tests_properties(ros:node_loopback PROPERTIES LABELS ros TIMEOUT 300
                       SKIP_RETURN_CODE 77)
endif()
