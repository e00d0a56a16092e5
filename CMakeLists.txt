# SPDX-License-Identifier: BSD-3-Clause
cmake_minimum_required(VERSION 3.16)
project(abcm VERSION 0.1.0 LANGUAGES CXX
        DESCRIPTION "Active Boundary Component Models for robotic dressing assistance")

set(ABCM_IS_TOP_LEVEL OFF)
if(CMAKE_SOURCE_DIR STREQUAL PROJECT_SOURCE_DIR)
  set(ABCM_IS_TOP_LEVEL ON)
endif()

option(ABCM_BUILD_TESTS "Build the abcm unit and integration tests" ${ABCM_IS_TOP_LEVEL})
option(ABCM_BUILD_BENCHMARKS "Build the abcm Google Benchmark micro-benchmarks" ${ABCM_IS_TOP_LEVEL})
option(ABCM_BUILD_EXAMPLES "Build the abcm examples and the abcm command-line tool" ${ABCM_IS_TOP_LEVEL})
option(ABCM_BENCH_PCL "Build the PCL side-by-side benchmark (needs PCL, e.g. libpcl-dev)" OFF)
option(ABCM_WITH_OPENCV "abcm::init: GrabCut segmentation through OpenCV when it is found" ON)
option(ABCM_WARNINGS_AS_ERRORS "Treat compiler warnings as errors in abcm's own targets" OFF)

if(ABCM_IS_TOP_LEVEL AND NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

list(APPEND CMAKE_MODULE_PATH ${PROJECT_SOURCE_DIR}/cmake)
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(Threads REQUIRED)
find_package(ZLIB REQUIRED)  # abcm::io: PNG

# ---------------------------------------------------------------------------
# Header-only layers (see DESIGN.md "Layers"). Each is an INTERFACE target and
# a find_package component; arrows point down only.
# ---------------------------------------------------------------------------
add_library(abcm INTERFACE)
add_library(abcm::abcm ALIAS abcm)
target_include_directories(abcm INTERFACE
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_compile_features(abcm INTERFACE cxx_std_17)
target_link_libraries(abcm INTERFACE Eigen3::Eigen)

set(ABCM_LAYERS io sim perception init robot)
foreach(layer IN LISTS ABCM_LAYERS)
  add_library(abcm_${layer} INTERFACE)
  add_library(abcm::${layer} ALIAS abcm_${layer})
  set_target_properties(abcm_${layer} PROPERTIES EXPORT_NAME ${layer})
endforeach()
target_link_libraries(abcm_io INTERFACE abcm ZLIB::ZLIB)
target_link_libraries(abcm_sim INTERFACE abcm abcm_io)
# Shipped garment templates (share/abcm/templates): the source tree in a build tree, the
# installed copy after install; the environment variable ABCM_TEMPLATE_DIR overrides both.
target_compile_definitions(abcm_sim INTERFACE
  $<BUILD_INTERFACE:ABCM_TEMPLATE_DIR="${PROJECT_SOURCE_DIR}/share/abcm/templates">
  $<INSTALL_INTERFACE:ABCM_TEMPLATE_DIR="$<INSTALL_PREFIX>/${CMAKE_INSTALL_DATADIR}/abcm/templates">)
target_link_libraries(abcm_perception INTERFACE abcm)
target_link_libraries(abcm_init INTERFACE abcm)
# GrabCut (abcm/init/grabcut.hpp) when OpenCV is found; the colour models otherwise.
set(ABCM_INIT_OPENCV OFF)
if(ABCM_WITH_OPENCV)
  find_package(OpenCV QUIET COMPONENTS core imgproc)
  if(OpenCV_FOUND)
    set(ABCM_INIT_OPENCV ON)
    target_link_libraries(abcm_init INTERFACE opencv_core opencv_imgproc)
    target_compile_definitions(abcm_init INTERFACE ABCM_HAS_OPENCV=1)
  endif()
endif()
message(STATUS "abcm::init: GrabCut through OpenCV: ${ABCM_INIT_OPENCV}")
target_link_libraries(abcm_robot INTERFACE abcm abcm_perception)

# ---------------------------------------------------------------------------
# Install and export.
# ---------------------------------------------------------------------------
install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(TARGETS abcm abcm_io abcm_sim abcm_perception abcm_init abcm_robot
        EXPORT abcmTargets)
set(ABCM_CMAKE_DIR ${CMAKE_INSTALL_DATADIR}/cmake/abcm)
install(EXPORT abcmTargets NAMESPACE abcm:: DESTINATION ${ABCM_CMAKE_DIR})
configure_package_config_file(cmake/abcmConfig.cmake.in
  ${PROJECT_BINARY_DIR}/abcmConfig.cmake INSTALL_DESTINATION ${ABCM_CMAKE_DIR})
write_basic_package_version_file(${PROJECT_BINARY_DIR}/abcmConfigVersion.cmake
  COMPATIBILITY SameMinorVersion ARCH_INDEPENDENT)
install(FILES ${PROJECT_BINARY_DIR}/abcmConfig.cmake
              ${PROJECT_BINARY_DIR}/abcmConfigVersion.cmake
        DESTINATION ${ABCM_CMAKE_DIR})
if(EXISTS ${PROJECT_SOURCE_DIR}/share/abcm)
  install(DIRECTORY share/abcm/ DESTINATION ${CMAKE_INSTALL_DATADIR}/abcm)
endif()

# ---------------------------------------------------------------------------
# Project-internal targets.
# ---------------------------------------------------------------------------
if(ABCM_BUILD_TESTS OR ABCM_BUILD_BENCHMARKS OR ABCM_BUILD_EXAMPLES)
  include(abcmWarnings)
endif()
if(ABCM_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(ABCM_BUILD_BENCHMARKS)
  add_subdirectory(benchmarks)
endif()
if(ABCM_BUILD_EXAMPLES)
  add_subdirectory(examples)
endif()
