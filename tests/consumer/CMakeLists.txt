# SPDX-License-Identifier: BSD-3-Clause
# A separate project that uses abcm exactly as a downstream robotics project would: through
# find_package and the stable names (docs/integration.md). Run by the `package` tests against
# the installed package, the build tree and the Debian package.
#
#   -DABCM_CONSUMER_CORE_ONLY=ON  asks for the Eigen-only core and checks that it needs nothing
#                                 else (run with -DCMAKE_DISABLE_FIND_PACKAGE_PNG=ON and _ZLIB:
#                                 as on a machine without libpng's and zlib's development files).
#   -DABCM_CONSUMER_ADAPTER=opencv|pcl|ros  builds the consumer of that adapter instead.
cmake_minimum_required(VERSION 3.16)
project(abcm_consumer LANGUAGES CXX)
option(ABCM_CONSUMER_CORE_ONLY "Only the core: abcm::abcm" OFF)
set(ABCM_CONSUMER_ADAPTER "" CACHE STRING "opencv, pcl or ros: the adapter consumer")

if(ABCM_CONSUMER_ADAPTER)
  find_package(abcm 0.1 REQUIRED COMPONENTS ${ABCM_CONSUMER_ADAPTER})
  add_executable(abcm_consumer ${ABCM_CONSUMER_ADAPTER}.cpp)
  target_link_libraries(abcm_consumer PRIVATE abcm::${ABCM_CONSUMER_ADAPTER})
  return()
endif()

if(ABCM_CONSUMER_CORE_ONLY)
  find_package(abcm 0.1 REQUIRED)
  if(TARGET PNG::PNG OR TARGET ZLIB::ZLIB OR TARGET Threads::Threads OR TARGET abcm::io)
    message(FATAL_ERROR "abcm's core loaded PNG, ZLIB, Threads or a component nobody asked for")
  endif()
  if(CMAKE_DISABLE_FIND_PACKAGE_PNG)
    find_package(abcm 0.1 QUIET COMPONENTS io)
    if(abcm_io_FOUND OR NOT abcm_NOT_FOUND_MESSAGE MATCHES "io needs PNG")
      message(FATAL_ERROR "abcm::io without PNG: found=${abcm_io_FOUND}, "
                          "message '${abcm_NOT_FOUND_MESSAGE}'")
    endif()
  endif()
  add_executable(abcm_consumer core.cpp)
  target_link_libraries(abcm_consumer PRIVATE abcm::abcm)
  return()
endif()

find_package(abcm 0.1 REQUIRED COMPONENTS io sim perception init robot)
add_executable(abcm_consumer main.cpp)
target_link_libraries(abcm_consumer PRIVATE abcm::abcm abcm::io abcm::sim abcm::perception
                                            abcm::init abcm::robot)
# No macro of abcm's leaks into a consumer; perception passes Threads on.
foreach(target abcm io sim perception init robot)
  get_target_property(defs abcm::${target} INTERFACE_COMPILE_DEFINITIONS)
  if(defs)
    message(FATAL_ERROR "abcm::${target} defines macros for its consumers: ${defs}")
  endif()
endforeach()
get_target_property(perception_links abcm::perception INTERFACE_LINK_LIBRARIES)
if(NOT "Threads::Threads" IN_LIST perception_links)
  message(FATAL_ERROR "abcm::perception does not pass Threads::Threads on: ${perception_links}")
endif()
