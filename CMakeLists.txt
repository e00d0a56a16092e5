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
option(ABCM_BUILD_FUZZERS "Build the libFuzzer targets of the readers (clang; fuzz/, docs/reliability.md)" OFF)
option(ABCM_WITH_OPENCV "abcm::init: GrabCut segmentation through OpenCV when it is found" ON)
option(ABCM_WARNINGS_AS_ERRORS "Treat compiler warnings as errors in abcm's own targets" OFF)
option(ABCM_UNITY_TESTS "Compile each test executable in unity batches of its folder's files" OFF)
set(ABCM_UNITY_TESTS_BATCH_SIZE 4 CACHE STRING "Test files per unity batch (0: one per folder)")
option(ABCM_BUILD_PYTHON "Build the Python module abcm (python/) when pybind11 is found"
       ${ABCM_IS_TOP_LEVEL})

if(ABCM_IS_TOP_LEVEL AND NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

list(APPEND CMAKE_MODULE_PATH ${PROJECT_SOURCE_DIR}/cmake)
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
set(THREADS_PREFER_PTHREAD_FLAG ON)
find_package(Threads REQUIRED)  # abcm::perception: worker threads
find_package(PNG REQUIRED)      # abcm::io: PNG through libpng (libpng-dev)

# ---------------------------------------------------------------------------
# Header-only layers (see docs/user-guide.md "Layers"). Each is an INTERFACE target, a
# find_package component with its own export set (so that the installed package looks for a
# component's dependencies only when that component is asked for) and a pkg-config module.
# Arrows point down only.
# ---------------------------------------------------------------------------
add_library(abcm INTERFACE)
add_library(abcm::abcm ALIAS abcm)
target_include_directories(abcm INTERFACE
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_compile_features(abcm INTERFACE cxx_std_17)
target_link_libraries(abcm INTERFACE Eigen3::Eigen)

# Components in dependency order. Adapters (opencv, pcl, ros) are header-only bridges to third-party
# types; their third-party targets are attached by the package configuration (and below for the
# build tree) because the consumer may already have found them its own way.
set(ABCM_COMPONENTS io sim perception init robot opencv pcl ros)
foreach(comp IN LISTS ABCM_COMPONENTS)
  add_library(abcm_${comp} INTERFACE)
  add_library(abcm::${comp} ALIAS abcm_${comp})
  set_target_properties(abcm_${comp} PROPERTIES EXPORT_NAME ${comp})
endforeach()
target_link_libraries(abcm_io INTERFACE abcm PNG::PNG)
target_link_libraries(abcm_sim INTERFACE abcm abcm_io)
target_link_libraries(abcm_perception INTERFACE abcm Threads::Threads)
target_link_libraries(abcm_init INTERFACE abcm)
# GrabCut (abcm/init/grabcut.hpp) when OpenCV is found; the colour models otherwise.
set(ABCM_INIT_OPENCV OFF)
if(ABCM_WITH_OPENCV)
  find_package(OpenCV QUIET COMPONENTS core imgproc)
  if(OpenCV_FOUND)
    set(ABCM_INIT_OPENCV ON)
    target_link_libraries(abcm_init INTERFACE opencv_core opencv_imgproc)
  endif()
endif()
message(STATUS "abcm::init: GrabCut through OpenCV: ${ABCM_INIT_OPENCV}")
target_link_libraries(abcm_robot INTERFACE abcm abcm_perception)
target_link_libraries(abcm_opencv INTERFACE abcm abcm_perception abcm_init)
target_link_libraries(abcm_pcl INTERFACE abcm abcm_perception)
target_link_libraries(abcm_ros INTERFACE abcm abcm_perception abcm_init)

# Shipped garment templates (share/abcm/templates). No compile definition leaks into consumers:
# the path lives in a generated header, <abcm/sim/data_directory.hpp>, that points to the
# source tree in a build tree and is written with the final prefix at install time.
set(ABCM_GENERATED_INCLUDE ${PROJECT_BINARY_DIR}/generated/include)
set(ABCM_DATA_DIR_HEADER_IN ${PROJECT_SOURCE_DIR}/cmake/data_directory.hpp.in)
set(ABCM_TEMPLATE_DIR_VALUE ${PROJECT_SOURCE_DIR}/share/abcm/templates)
configure_file(${ABCM_DATA_DIR_HEADER_IN} ${ABCM_GENERATED_INCLUDE}/abcm/sim/data_directory.hpp
               @ONLY)
target_include_directories(abcm_sim INTERFACE $<BUILD_INTERFACE:${ABCM_GENERATED_INCLUDE}>)
# Whether abcm::init was built with GrabCut: a generated header too (no macro for consumers).
if(ABCM_INIT_OPENCV)
  set(ABCM_HAS_OPENCV_VALUE 1)
else()
  set(ABCM_HAS_OPENCV_VALUE 0)
endif()
file(WRITE ${ABCM_GENERATED_INCLUDE}/abcm/init/opencv_config.hpp.tmp
     "// SPDX-License-Identifier: BSD-3-Clause\n"
     "/// @file opencv_config.hpp\n"
     "/// @brief Generated by CMake: 1 when abcm::init was built with GrabCut (OpenCV).\n"
     "#pragma once\n#define ABCM_HAS_OPENCV ${ABCM_HAS_OPENCV_VALUE}\n")
configure_file(${ABCM_GENERATED_INCLUDE}/abcm/init/opencv_config.hpp.tmp
               ${ABCM_GENERATED_INCLUDE}/abcm/init/opencv_config.hpp COPYONLY)
target_include_directories(abcm_init INTERFACE $<BUILD_INTERFACE:${ABCM_GENERATED_INCLUDE}>)

# Python bindings (python/, docs/integration.md "Python"): a compiled module, installed with
# its own install component and Debian package (python3-abcm), so it comes before packaging.
set(ABCM_PYTHON OFF)
if(ABCM_BUILD_PYTHON)
  if(ABCM_BUILD_TESTS)
    enable_testing()  # python/ adds its tests before tests/
  endif()
  include(abcmWarnings)
  add_subdirectory(python)
endif()

include(abcmPackaging)

# ---------------------------------------------------------------------------
# Project-internal targets.
# ---------------------------------------------------------------------------
if(ABCM_BUILD_TESTS OR ABCM_BUILD_BENCHMARKS OR ABCM_BUILD_EXAMPLES OR ABCM_BUILD_FUZZERS)
  include(abcmWarnings)
endif()
if(ABCM_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
  include(abcmDoxygen)  # docs:doxygen, the API reference
endif()
if(ABCM_BUILD_BENCHMARKS)
  add_subdirectory(benchmarks)
endif()
if(ABCM_BUILD_EXAMPLES)
  add_subdirectory(examples)
endif()
if(ABCM_BUILD_FUZZERS)
  add_subdirectory(fuzz)
endif()
