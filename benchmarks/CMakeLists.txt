# SPDX-License-Identifier: BSD-3-Clause
# One Google Benchmark executable per file: bench_<file name>.
find_package(benchmark REQUIRED)
set(ABCM_BENCH_LINK abcm::abcm abcm::io abcm::sim abcm::perception abcm::init abcm::robot)
file(GLOB _benches CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
foreach(_src IN LISTS _benches)
  get_filename_component(_name ${_src} NAME_WE)
  add_executable(bench_${_name} ${_src})
  target_link_libraries(bench_${_name} PRIVATE ${ABCM_BENCH_LINK} benchmark::benchmark_main)
  target_compile_definitions(bench_${_name} PRIVATE
    ABCM_TEST_DATA_DIR="${ABCM_DEFAULT_DATA_DIR}" ABCM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  abcm_set_warnings(bench_${_name})
endforeach()

# PCL's organized normals and edges on the frame of BM_EdgesFullFrame (issue 6). Off by
# default: PCL is a large optional dependency that abcm does not otherwise use. Found with
# pkg-config: PCL's CMake package also loads VTK, whose Debian package needs MPI's CMake
# targets that a plain libpcl-dev install lacks.
if(ABCM_BENCH_PCL)
  find_package(PkgConfig REQUIRED)
  pkg_check_modules(ABCM_PCL REQUIRED IMPORTED_TARGET pcl_features pcl_common)
  add_executable(bench_perception_pcl pcl/perception_pcl.cpp)
  target_link_libraries(bench_perception_pcl PRIVATE abcm::perception PkgConfig::ABCM_PCL
                                                     benchmark::benchmark_main)
endif()
