# SPDX-License-Identifier: BSD-3-Clause
# The API reference (docs/Doxyfile.in, docs/integration.md "API reference"): configured into
# <build>/docs/Doxyfile, HTML in <build>/docs/api/html. With doxygen found, the CTest test
# docs:doxygen (label docs, about 2 s) builds it and fails on any doxygen warning, such as a
# public entity without a doc comment (`detail` namespaces and folders excluded).
find_package(Doxygen QUIET)
if(NOT DOXYGEN_FOUND)
  message(STATUS "abcm: doxygen not found, no docs:doxygen test (Debian: doxygen)")
  return()
endif()
set(ABCM_DOXYGEN_OUT ${PROJECT_BINARY_DIR}/docs/api)
configure_file(${PROJECT_SOURCE_DIR}/docs/Doxyfile.in ${PROJECT_BINARY_DIR}/docs/Doxyfile @ONLY)
add_custom_target(abcm_api_reference
  COMMAND ${DOXYGEN_EXECUTABLE} ${PROJECT_BINARY_DIR}/docs/Doxyfile
  COMMENT "abcm: API reference in ${ABCM_DOXYGEN_OUT}/html" VERBATIM)
# Headers still being written elsewhere whose warnings are reported but do not fail the test
# yet (paths below include/abcm/); every other warning fails it. Empty this list once they
# are documented.
set(ABCM_DOXYGEN_PENDING "")
add_test(NAME docs:doxygen
  COMMAND ${CMAKE_COMMAND} -DDOXYGEN=${DOXYGEN_EXECUTABLE}
          -DDOXYFILE=${PROJECT_BINARY_DIR}/docs/Doxyfile
          -DPREFIX=${PROJECT_SOURCE_DIR}/include/abcm/
          "-DPENDING=${ABCM_DOXYGEN_PENDING}"
          -P ${PROJECT_SOURCE_DIR}/cmake/abcmDoxygenCheck.cmake)
set_tests_properties(docs:doxygen PROPERTIES LABELS docs)
