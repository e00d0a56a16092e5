# SPDX-License-Identifier: BSD-3-Clause
# One Catch2 executable per folder; the folder name is the CTest label.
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

foreach(label core writhe skeleton io sim perception init robot)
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
  catch_discover_tests(${_exe} TEST_PREFIX "${label}:" PROPERTIES LABELS ${label})
endforeach()

# find_package consumption: install into a temporary prefix, then configure and
# build a separate project that only says find_package(abcm REQUIRED).
set(_prefix ${CMAKE_CURRENT_BINARY_DIR}/consumer-prefix)
set(_consumer_build ${CMAKE_CURRENT_BINARY_DIR}/consumer-build)
add_test(NAME package:install
  COMMAND ${CMAKE_COMMAND} --install ${PROJECT_BINARY_DIR} --prefix ${_prefix})
add_test(NAME package:consumer_configure
  COMMAND ${CMAKE_COMMAND} -S ${CMAKE_CURRENT_SOURCE_DIR}/consumer -B ${_consumer_build}
          -DCMAKE_PREFIX_PATH=${_prefix} -DCMAKE_CXX_COMPILER=${CMAKE_CXX_COMPILER}
          -DCMAKE_BUILD_TYPE=Release)
add_test(NAME package:consumer_build COMMAND ${CMAKE_COMMAND} --build ${_consumer_build})
add_test(NAME package:consumer_run COMMAND ${_consumer_build}/abcm_consumer)
set_tests_properties(package:install PROPERTIES FIXTURES_SETUP abcm_installed LABELS "core;package")
set_tests_properties(package:consumer_configure PROPERTIES FIXTURES_REQUIRED abcm_installed
  FIXTURES_SETUP abcm_consumer_configured LABELS "core;package")
set_tests_properties(package:consumer_build PROPERTIES FIXTURES_REQUIRED abcm_consumer_configured
  FIXTURES_SETUP abcm_consumer_built LABELS "core;package")
set_tests_properties(package:consumer_run PROPERTIES FIXTURES_REQUIRED abcm_consumer_built
  LABELS "core;package")
