# SPDX-License-Identifier: BSD-3-Clause
# The Python module `abcm` (pybind11): a package python/abcm (pure Python) around the compiled
# extension abcm._abcm, one binding file per layer in python/src. Built when pybind11 is found;
# for the interpreter whose site-packages it is installed to: /usr/bin/python3 (Debian's, which
# sees python3-numpy) unless -DPython_EXECUTABLE=... says otherwise.
if(NOT DEFINED Python_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "Python interpreter of the abcm module")
endif()
set(PYBIND11_FINDPYTHON ON)
find_package(pybind11 2.6 CONFIG QUIET)
if(NOT pybind11_FOUND)
  message(STATUS "abcm: Python module: OFF (pybind11 not found; Debian: pybind11-dev)")
  return()
endif()
message(STATUS "abcm: Python module: ON (pybind11 ${pybind11_VERSION}, ${Python_EXECUTABLE})")
set(ABCM_PYTHON ON PARENT_SCOPE)
set(ABCM_PYTHON_VERSION_MAJOR ${Python_VERSION_MAJOR} PARENT_SCOPE)  # for the Debian package
set(ABCM_PYTHON_VERSION_MINOR ${Python_VERSION_MINOR} PARENT_SCOPE)

# <prefix>/lib/python3/dist-packages: where Debian's python3 looks for modules under /usr.
set(ABCM_PYTHON_INSTALL_DIR lib/python3/dist-packages CACHE STRING
    "Install directory of the Python package abcm (relative to the prefix)")
set(ABCM_PYTHON_PACKAGE_DIR ${PROJECT_BINARY_DIR}/python/abcm)

file(GLOB _sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
# NO_EXTRAS: no LTO (one link of all layers' templates is slow enough on a small machine).
pybind11_add_module(abcm_python MODULE NO_EXTRAS ${_sources})
set_target_properties(abcm_python PROPERTIES OUTPUT_NAME _abcm
                      LIBRARY_OUTPUT_DIRECTORY ${ABCM_PYTHON_PACKAGE_DIR})
target_link_libraries(abcm_python PRIVATE abcm::abcm abcm::io abcm::sim abcm::perception
                                          abcm::init Threads::Threads)
# The CLI's simulated-tracking set-up (garment from the truth, tracker settings for the simulated
# camera), shared with `abcm track` so that both track the same way (as benchmarks/ does).
target_include_directories(abcm_python PRIVATE ${PROJECT_SOURCE_DIR}/examples/cli)
abcm_set_warnings(abcm_python)

# The pure-Python part of the package next to the extension in the build tree.
file(GLOB _py CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/abcm/*.py)
foreach(_f IN LISTS _py)
  get_filename_component(_name ${_f} NAME)
  configure_file(${_f} ${ABCM_PYTHON_PACKAGE_DIR}/${_name} COPYONLY)
endforeach()

install(TARGETS abcm_python LIBRARY DESTINATION ${ABCM_PYTHON_INSTALL_DIR}/abcm
        COMPONENT python OPTIONAL)
install(FILES ${_py} DESTINATION ${ABCM_PYTHON_INSTALL_DIR}/abcm COMPONENT python)
# Not built yet: a warning for `cmake --install` (the headers need no build), an error for the
# python component alone (CPack's python3-abcm package would lack its module).
install(CODE "
  if(NOT EXISTS \"$<TARGET_FILE:abcm_python>\")
    set(_abcm_level WARNING)
    if(CMAKE_INSTALL_COMPONENT STREQUAL \"python\")
      set(_abcm_level FATAL_ERROR)
    endif()
    message(\${_abcm_level} \"abcm: the Python module is not built, so not installed; build it \"
            \"first: cmake --build ${PROJECT_BINARY_DIR} --target abcm_python\")
  endif()" COMPONENT python)

# Tests (label python): pytest on the build tree's package, one CTest test per file.
if(ABCM_BUILD_TESTS)
  execute_process(COMMAND ${Python_EXECUTABLE} -c "import pytest, numpy"
                  RESULT_VARIABLE _no_pytest OUTPUT_QUIET ERROR_QUIET)
  if(_no_pytest)
    message(STATUS "abcm: Python tests: OFF (${Python_EXECUTABLE} lacks pytest or numpy; "
                   "Debian: python3-pytest python3-numpy)")
  else()
    file(GLOB _tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/tests/test_*.py)
    foreach(_t IN LISTS _tests)
      get_filename_component(_name ${_t} NAME_WE)
      add_test(NAME python:${_name}
        COMMAND ${Python_EXECUTABLE} -m pytest -q -p no:cacheprovider ${_t})
      set_tests_properties(python:${_name} PROPERTIES LABELS python TIMEOUT 300
        ENVIRONMENT "PYTHONPATH=${PROJECT_BINARY_DIR}/python;ABCM_SOURCE_DIR=${PROJECT_SOURCE_DIR};MPLBACKEND=Agg")
    endforeach()
    # The example of docs/integration.md on a short run, checked against `abcm track`.
    if(ABCM_BUILD_EXAMPLES)  # abcm_cli
      add_test(NAME python:lift_example_matches_cli
        COMMAND ${Python_EXECUTABLE} ${PROJECT_SOURCE_DIR}/docs/python_lift.py
                ${CMAKE_CURRENT_BINARY_DIR}/python_lift.png --frames 15
                --check-cli $<TARGET_FILE:abcm_cli>)
      set_tests_properties(python:lift_example_matches_cli PROPERTIES LABELS python TIMEOUT 300
        ENVIRONMENT "PYTHONPATH=${PROJECT_BINARY_DIR}/python;MPLBACKEND=Agg")
    endif()
  endif()
endif()
