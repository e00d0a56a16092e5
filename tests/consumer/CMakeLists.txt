# SPDX-License-Identifier: BSD-3-Clause
# A separate project that uses an installed abcm exactly as a downstream
# robotics project would: find_package and the stable names of DESIGN.md.
cmake_minimum_required(VERSION 3.16)
project(abcm_consumer LANGUAGES CXX)
find_package(abcm 0.1 REQUIRED COMPONENTS io sim perception init robot)
add_executable(abcm_consumer main.cpp)
target_link_libraries(abcm_consumer PRIVATE abcm::abcm abcm::io abcm::sim abcm::perception
                                            abcm::init abcm::robot)
