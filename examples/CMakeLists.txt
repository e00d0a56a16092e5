# SPDX-License-Identifier: BSD-3-Clause
# The abcm command-line tool: every examples/cli/cmd_*.cpp registers one
# subcommand (see examples/cli/command.hpp).
# Options, subcommands, --help and settings files through CLI11 (header-only; Debian libcli11-dev).
find_package(CLI11 2.1 CONFIG QUIET)
if(NOT TARGET CLI11::CLI11)
  message(FATAL_ERROR "abcm: the command-line tool (ABCM_BUILD_EXAMPLES) needs CLI11 2.1 or newer "
                      "(Debian: libcli11-dev), or configure with -DABCM_BUILD_EXAMPLES=OFF")
endif()
file(GLOB _cli_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cli/*.cpp)
add_executable(abcm_cli ${_cli_sources})
set_target_properties(abcm_cli PROPERTIES OUTPUT_NAME abcm)
target_link_libraries(abcm_cli PRIVATE abcm::abcm abcm::io abcm::sim abcm::perception
                                       abcm::init abcm::robot Threads::Threads CLI11::CLI11)
target_compile_definitions(abcm_cli PRIVATE ABCM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
abcm_set_warnings(abcm_cli)
# `abcm sim --rosbag` when librosbag is found (cmake/abcmRos.cmake); the tool builds without.
include(abcmRos)
if(ABCM_ROS_BAG)  # only cmd_sim.cpp includes rosbag (and the ament folders of its bag.h)
  target_link_libraries(abcm_cli PRIVATE ${ABCM_ROS_BAG_LIBRARIES})
  set_source_files_properties(${CMAKE_CURRENT_SOURCE_DIR}/cli/cmd_sim.cpp PROPERTIES
                              COMPILE_DEFINITIONS ABCM_CLI_ROSBAG=1
                              INCLUDE_DIRECTORIES "${ABCM_ROS_BAG_INCLUDE_DIRS}")
endif()

# Small single-file examples: examples/<name>.cpp -> example_<name>.
file(GLOB _examples CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
foreach(_src IN LISTS _examples)
  get_filename_component(_name ${_src} NAME_WE)
  add_executable(example_${_name} ${_src})
  target_link_libraries(example_${_name} PRIVATE abcm::abcm abcm::io abcm::sim
                                                 abcm::perception abcm::init abcm::robot)
  abcm_set_warnings(example_${_name})
endforeach()

# CLI tests (label cli): bad inputs and options of every subcommand (tests/cli).
if(ABCM_BUILD_TESTS)
  foreach(_cmd main convert init sim track dress demo)
    add_test(NAME cli:${_cmd}_bad_input
      COMMAND bash ${PROJECT_SOURCE_DIR}/tests/cli/cli_bad_input.sh $<TARGET_FILE:abcm_cli> ${_cmd})
    set_tests_properties(cli:${_cmd}_bad_input PROPERTIES LABELS cli TIMEOUT 120)
  endforeach()
  # `abcm track --config-file`: settings files, --help, the tracker settings (CLI11)
  add_test(NAME cli:settings_file
    COMMAND bash ${PROJECT_SOURCE_DIR}/tests/cli/cli_settings_file.sh $<TARGET_FILE:abcm_cli>)
  set_tests_properties(cli:settings_file PROPERTIES LABELS cli TIMEOUT 180)
  # `abcm sim` and `abcm track` simulate the same world (issue 15, item 4)
  add_test(NAME cli:same_world
    COMMAND bash ${PROJECT_SOURCE_DIR}/tests/cli/cli_same_world.sh $<TARGET_FILE:abcm_cli>)
  set_tests_properties(cli:same_world PROPERTIES LABELS cli TIMEOUT 120)
endif()

# The ROS1 node abcm_tracker_node, its launch file and loopback test (examples/ros, docs/ros.md).
if(ABCM_ROS_NODE)
  add_subdirectory(ros)
endif()
