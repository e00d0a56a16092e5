# SPDX-License-Identifier: BSD-3-Clause
# One Catch2 executable per folder; the folder name is the CTest label. With ABCM_UNITY_TESTS
# a folder's files are compiled together in batches: names local to a test file (anonymous
# namespace, static) must differ between the files of a folder; shared helpers go to support/.
# A new test file is picked up by re-running CMake (CONFIGURE_DEPENDS).
find_package(Catch2 REQUIRED)
include(Catch)

# label -> targets the tests link against
set(ABCM_TEST_LINK_core abcm::abcm)
set(ABCM_TEST_LINK_writhe abcm::abcm)
set(ABCM_TEST_LINK_skeleton abcm::abcm)
set(ABCM_TEST_LINK_io abcm::io abcm::sim)
set(ABCM_TEST_LINK_sim abcm::sim abcm::io)
set(ABCM_TEST_LINK_perception abcm::perception abcm::sim abcm::io)
set(ABCM_TEST_LINK_init abcm::init abcm::sim abcm::io)
set(ABCM_TEST_LINK_robot abcm::robot abcm::sim abcm::io)
set(ABCM_TEST_LABELS core writhe skeleton io sim perception init robot)

# Adapters: built and run when the third-party library is installed (.ci/install-deps installs
# it for CI). PCL through pkg-config: its CMake package also loads VTK, which needs MPI's
# CMake targets that a plain libpcl-dev install lacks.
find_package(OpenCV QUIET COMPONENTS core)
if(OpenCV_FOUND)
  set(ABCM_TEST_LINK_opencv abcm::opencv abcm::sim abcm::io opencv_core)
  list(APPEND ABCM_TEST_LABELS opencv)
endif()
find_package(PkgConfig QUIET)
if(PKG_CONFIG_FOUND)
  pkg_check_modules(ABCM_PCL_COMMON QUIET IMPORTED_TARGET pcl_common)
endif()
if(TARGET PkgConfig::ABCM_PCL_COMMON)
  set(ABCM_TEST_LINK_pcl abcm::pcl PkgConfig::ABCM_PCL_COMMON)
  list(APPEND ABCM_TEST_LABELS pcl)
endif()
if(PKG_CONFIG_FOUND)  # ROS1 sensor_msgs (Debian: libsensor-msgs-dev; no roscore needed)
  pkg_check_modules(ABCM_SENSOR_MSGS QUIET IMPORTED_TARGET sensor_msgs)
endif()
if(TARGET PkgConfig::ABCM_SENSOR_MSGS)
  set(ABCM_TEST_LINK_ros abcm::ros abcm::sim abcm::io PkgConfig::ABCM_SENSOR_MSGS)
  list(APPEND ABCM_TEST_LABELS ros)
endif()
message(STATUS "abcm: test labels ${ABCM_TEST_LABELS}")

foreach(label IN LISTS ABCM_TEST_LABELS)
  file(GLOB _sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${label}/*.cpp)
  if(NOT _sources)
    continue()
  endif()
  set(_exe abcm_test_${label})
  add_executable(${_exe} ${_sources})
  target_link_libraries(${_exe} PRIVATE ${ABCM_TEST_LINK_${label}} Catch2::Catch2WithMain
                                        Threads::Threads)
  target_include_directories(${_exe} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/support)
  target_compile_definitions(${_exe} PRIVATE
    ABCM_TEST_DATA_DIR="${ABCM_DEFAULT_DATA_DIR}"
    ABCM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  abcm_set_warnings(${_exe})
  if(ABCM_UNITY_TESTS)  # the heavy headers parsed once per batch instead of once per file
    set_target_properties(${_exe} PROPERTIES UNITY_BUILD ON
                          UNITY_BUILD_BATCH_SIZE ${ABCM_UNITY_TESTS_BATCH_SIZE})
  endif()
  catch_discover_tests(${_exe} TEST_PREFIX "${label}:" PROPERTIES LABELS ${label})
endforeach()

# Packaging (label `package`): install into a temporary prefix, then configure, build and run a
# separate project (tests/consumer) against it with find_package(abcm); the same against the
# build tree, the Eigen-only core with libpng and zlib made unfindable, pkg-config, and the Debian package
# from CPack (unpacked, not installed: .ci/deb-install installs it for real).
set(_consumer_src ${CMAKE_CURRENT_SOURCE_DIR}/consumer)
set(_prefix ${CMAKE_CURRENT_BINARY_DIR}/consumer-prefix)
set(_deb_root ${CMAKE_CURRENT_BINARY_DIR}/consumer-deb)
add_test(NAME package:install
  COMMAND ${CMAKE_COMMAND} --install ${PROJECT_BINARY_DIR} --prefix ${_prefix})
set_tests_properties(package:install PROPERTIES FIXTURES_SETUP abcm_installed
  LABELS "core;package")
add_test(NAME package:deb
  COMMAND ${CMAKE_COMMAND} -DCPACK=${CMAKE_CPACK_COMMAND} -DBUILD_DIR=${PROJECT_BINARY_DIR}
          -DOUT=${_deb_root}
          -P ${CMAKE_CURRENT_SOURCE_DIR}/consumer/unpack_deb.cmake)
set_tests_properties(package:deb PROPERTIES FIXTURES_SETUP abcm_deb LABELS "core;package")

# abcm_consumer_test(<name> <fixture> <env> <configure args>...): configure, build, run.
function(abcm_consumer_test name fixture env)
  set(_build ${CMAKE_CURRENT_BINARY_DIR}/consumer-${name})
  add_test(NAME package:${name}_configure
    COMMAND ${CMAKE_COMMAND} -S ${_consumer_src} -B ${_build}
            -DCMAKE_CXX_COMPILER=${CMAKE_CXX_COMPILER} -DCMAKE_BUILD_TYPE=Release ${ARGN})
  add_test(NAME package:${name}_build COMMAND ${CMAKE_COMMAND} --build ${_build})
  add_test(NAME package:${name}_run COMMAND ${_build}/abcm_consumer)
  set_tests_properties(package:${name}_configure PROPERTIES FIXTURES_REQUIRED "${fixture}"
    FIXTURES_SETUP abcm_${name}_configured LABELS "core;package")
  set_tests_properties(package:${name}_build PROPERTIES FIXTURES_REQUIRED abcm_${name}_configured
    FIXTURES_SETUP abcm_${name}_built LABELS "core;package")
  set_tests_properties(package:${name}_run PROPERTIES FIXTURES_REQUIRED abcm_${name}_built
    LABELS "core;package" ENVIRONMENT "${env}")
endfunction()
abcm_consumer_test(consumer abcm_installed "" -DCMAKE_PREFIX_PATH=${_prefix})
abcm_consumer_test(core_without_zlib abcm_installed "" -DCMAKE_PREFIX_PATH=${_prefix}
                   -DABCM_CONSUMER_CORE_ONLY=ON -DCMAKE_DISABLE_FIND_PACKAGE_PNG=ON
                   -DCMAKE_DISABLE_FIND_PACKAGE_ZLIB=ON)
abcm_consumer_test(build_tree "" "" -Dabcm_DIR=${PROJECT_BINARY_DIR})
abcm_consumer_test(deb abcm_deb "ABCM_TEMPLATE_DIR=${_deb_root}/usr/share/abcm/templates"
                   -DCMAKE_PREFIX_PATH=${_deb_root}/usr)

if(OpenCV_FOUND)
  abcm_consumer_test(opencv abcm_installed "" -DCMAKE_PREFIX_PATH=${_prefix}
                     -DABCM_CONSUMER_ADAPTER=opencv)
endif()
if(TARGET PkgConfig::ABCM_PCL_COMMON)
  abcm_consumer_test(pcl abcm_installed "" -DCMAKE_PREFIX_PATH=${_prefix} -DABCM_CONSUMER_ADAPTER=pcl)
endif()
if(TARGET PkgConfig::ABCM_SENSOR_MSGS)
  abcm_consumer_test(ros abcm_installed "" -DCMAKE_PREFIX_PATH=${_prefix} -DABCM_CONSUMER_ADAPTER=ros)
endif()

# pkg-config: the same consumer compiled by hand from the installed .pc files.
find_program(ABCM_PKG_CONFIG pkg-config)
if(ABCM_PKG_CONFIG)
  add_test(NAME package:pkgconfig
    COMMAND sh -c "set -e; export PKG_CONFIG_PATH='${_prefix}/share/pkgconfig'; \
                   ${CMAKE_CXX_COMPILER} -std=c++17 -O1 -o '${CMAKE_CURRENT_BINARY_DIR}/consumer-pc' \
                   '${_consumer_src}/main.cpp' \
                   $(${ABCM_PKG_CONFIG} --cflags --libs abcm-robot abcm-sim abcm-init); \
                   '${CMAKE_CURRENT_BINARY_DIR}/consumer-pc'")
  set_tests_properties(package:pkgconfig PROPERTIES FIXTURES_REQUIRED abcm_installed
    LABELS "core;package")
endif()
