# SPDX-License-Identifier: BSD-3-Clause
# Install rules, the installed and the build-tree package configuration, pkg-config modules and
# the Debian package (CPack). Included by the top-level CMakeLists.txt once the targets exist.
#
# One export set per component: abcm-<component>-targets.cmake. The package configuration
# (cmake/abcmConfig.cmake.in) loads the core and only the components asked for, and looks for a
# component's third-party dependencies only then: the Eigen-only core configures on a machine
# without libpng's and zlib's development files.

# Everything installed is a header, data or a generated file: `cmake --install` and CPack need
# no build of the tests and tools first.
set(CMAKE_SKIP_INSTALL_ALL_DEPENDENCY ON)
# Install components: `dev` (headers, CMake package, pkg-config, templates; Debian package
# abcm-dev) and, with the Python module, `python` (python/CMakeLists.txt; python3-abcm).
set(CMAKE_INSTALL_DEFAULT_COMPONENT_NAME dev)
set(ABCM_CMAKE_DIR ${CMAKE_INSTALL_DATADIR}/cmake/abcm)
set(ABCM_PKGCONFIG_DIR ${CMAKE_INSTALL_DATADIR}/pkgconfig)

install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(DIRECTORY share/abcm/ DESTINATION ${CMAKE_INSTALL_DATADIR}/abcm)
install(FILES LICENSE README.md DESTINATION ${CMAKE_INSTALL_DOCDIR})
install(FILES ${ABCM_GENERATED_INCLUDE}/abcm/init/opencv_config.hpp
        DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/abcm/init)
# The generated data-directory header, written with the prefix the files are installed to
# (`cmake --install --prefix`, CPack's /usr), not the one configured.
install(CODE "
  set(ABCM_TEMPLATE_DIR_VALUE \"\${CMAKE_INSTALL_PREFIX}/${CMAKE_INSTALL_DATADIR}/abcm/templates\")
  set(_abcm_header \"\$ENV{DESTDIR}\${CMAKE_INSTALL_PREFIX}/${CMAKE_INSTALL_INCLUDEDIR}/abcm/sim/data_directory.hpp\")
  message(STATUS \"Installing: \${_abcm_header}\")
  configure_file(\"${ABCM_DATA_DIR_HEADER_IN}\" \"\${_abcm_header}\" @ONLY)
  list(APPEND CMAKE_INSTALL_MANIFEST_FILES \"\${_abcm_header}\")")

install(TARGETS abcm EXPORT abcm-core)
install(EXPORT abcm-core NAMESPACE abcm:: FILE abcm-core-targets.cmake
        DESTINATION ${ABCM_CMAKE_DIR})
export(EXPORT abcm-core NAMESPACE abcm:: FILE ${PROJECT_BINARY_DIR}/abcm-core-targets.cmake)
foreach(comp IN LISTS ABCM_COMPONENTS)
  install(TARGETS abcm_${comp} EXPORT abcm-${comp})
  install(EXPORT abcm-${comp} NAMESPACE abcm:: FILE abcm-${comp}-targets.cmake
          DESTINATION ${ABCM_CMAKE_DIR})
  export(EXPORT abcm-${comp} NAMESPACE abcm:: FILE ${PROJECT_BINARY_DIR}/abcm-${comp}-targets.cmake)
endforeach()

# Installed configuration (relocatable) and the build-tree one (find_package(abcm) with
# abcm_DIR=<build dir> uses the source tree's headers and data without installing).
set(ABCM_DATA_DIR ${CMAKE_INSTALL_DATADIR}/abcm)
configure_package_config_file(cmake/abcmConfig.cmake.in
  ${PROJECT_BINARY_DIR}/install-config/abcmConfig.cmake
  INSTALL_DESTINATION ${ABCM_CMAKE_DIR} PATH_VARS ABCM_DATA_DIR)
set(ABCM_DATA_DIR ${PROJECT_SOURCE_DIR}/share/abcm)
configure_package_config_file(cmake/abcmConfig.cmake.in ${PROJECT_BINARY_DIR}/abcmConfig.cmake
  INSTALL_DESTINATION ${PROJECT_BINARY_DIR} INSTALL_PREFIX ${PROJECT_BINARY_DIR}
  PATH_VARS ABCM_DATA_DIR)
write_basic_package_version_file(${PROJECT_BINARY_DIR}/abcmConfigVersion.cmake
  COMPATIBILITY SameMinorVersion ARCH_INDEPENDENT)
install(FILES ${PROJECT_BINARY_DIR}/install-config/abcmConfig.cmake
              ${PROJECT_BINARY_DIR}/abcmConfigVersion.cmake
        DESTINATION ${ABCM_CMAKE_DIR})

# pkg-config: abcm (core) and abcm-<component>, relocatable through ${pcfiledir}.
set(ABCM_PC_REQUIRES_abcm "eigen3 >= 3.3")
set(ABCM_PC_REQUIRES_io "abcm libpng")
set(ABCM_PC_REQUIRES_sim "abcm-io")
set(ABCM_PC_REQUIRES_perception "abcm")
set(ABCM_PC_FLAGS_perception "-pthread")
if(ABCM_INIT_OPENCV)  # built with GrabCut
  set(ABCM_PC_REQUIRES_init "abcm opencv4")
else()
  set(ABCM_PC_REQUIRES_init "abcm")
endif()
set(ABCM_PC_REQUIRES_robot "abcm-perception")
set(ABCM_PC_REQUIRES_opencv "abcm opencv4")
set(ABCM_PC_REQUIRES_pcl "abcm pcl_common")
set(ABCM_PC_REQUIRES_ros "abcm sensor_msgs")
foreach(module IN ITEMS abcm ${ABCM_COMPONENTS})
  if(module STREQUAL "abcm")
    set(ABCM_PC_NAME abcm)
    set(ABCM_PC_WHAT "core (geometry, constraints, solver, models)")
  else()
    set(ABCM_PC_NAME abcm-${module})
    set(ABCM_PC_WHAT "component ${module}")
  endif()
  set(ABCM_PC_REQUIRES "${ABCM_PC_REQUIRES_${module}}")
  set(ABCM_PC_FLAGS "${ABCM_PC_FLAGS_${module}}")
  configure_file(cmake/abcm.pc.in ${PROJECT_BINARY_DIR}/pkgconfig/${ABCM_PC_NAME}.pc @ONLY)
  install(FILES ${PROJECT_BINARY_DIR}/pkgconfig/${ABCM_PC_NAME}.pc DESTINATION ${ABCM_PKGCONFIG_DIR})
endforeach()

# Debian packages: `cpack -G DEB` in the build directory writes abcm-dev_<version>_all.deb (the
# header-only library) and, when the Python module is built, python3-abcm_<version>_<arch>.deb
# (the module for the Debian python3 it was built for; build it before running cpack).
set(CPACK_PACKAGE_NAME abcm)
set(CPACK_PACKAGE_VENDOR "abcm developers")
set(CPACK_PACKAGE_CONTACT "abcm developers <abcm@localhost>")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY "${PROJECT_DESCRIPTION} (header-only C++17 library)")
set(CPACK_RESOURCE_FILE_LICENSE ${PROJECT_SOURCE_DIR}/LICENSE)
set(CPACK_PACKAGING_INSTALL_PREFIX /usr)
set(CPACK_DEB_COMPONENT_INSTALL ON)
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
set(CPACK_DEBIAN_DEV_PACKAGE_NAME abcm-dev)
set(CPACK_DEBIAN_DEV_PACKAGE_SECTION libdevel)
set(CPACK_DEBIAN_DEV_PACKAGE_ARCHITECTURE all)
set(CPACK_DEBIAN_DEV_PACKAGE_DEPENDS "libeigen3-dev (>= 3.3)")
set(CPACK_DEBIAN_DEV_PACKAGE_RECOMMENDS "libpng-dev, pkg-config")
set(CPACK_DEBIAN_DEV_PACKAGE_SUGGESTS "libopencv-dev, libpcl-dev, libsensor-msgs-dev, python3-abcm")
set(CPACK_COMPONENT_DEV_DESCRIPTION
    "${PROJECT_DESCRIPTION} (header-only C++17 library)")
set(CPACK_COMPONENTS_ALL dev)
if(ABCM_PYTHON)
  list(APPEND CPACK_COMPONENTS_ALL python)
  execute_process(COMMAND dpkg --print-architecture OUTPUT_VARIABLE _arch
                  OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
  math(EXPR _next_minor "${ABCM_PYTHON_VERSION_MINOR} + 1")
  set(_py "${ABCM_PYTHON_VERSION_MAJOR}.${ABCM_PYTHON_VERSION_MINOR}")
  set(CPACK_DEBIAN_PYTHON_PACKAGE_NAME python3-abcm)
  set(CPACK_DEBIAN_PYTHON_PACKAGE_SECTION python)
  set(CPACK_DEBIAN_PYTHON_PACKAGE_ARCHITECTURE ${_arch})
  # libstdc++ and libc through dpkg-shlibdeps; numpy is imported at run time
  set(CPACK_DEBIAN_PYTHON_PACKAGE_SHLIBDEPS ON)
  set(CPACK_DEBIAN_PYTHON_PACKAGE_DEPENDS
      "python3 (>= ${_py}), python3 (<< ${ABCM_PYTHON_VERSION_MAJOR}.${_next_minor}), python3-numpy")
  set(CPACK_DEBIAN_PYTHON_PACKAGE_SUGGESTS "python3-matplotlib")
  set(CPACK_COMPONENT_PYTHON_DESCRIPTION
      "${PROJECT_DESCRIPTION} (Python module abcm for python${_py})")
endif()
set(CPACK_GENERATOR DEB)
set(CPACK_SOURCE_GENERATOR TGZ)
set(CPACK_SOURCE_IGNORE_FILES "/build/;/\\\\.git/")
include(CPack)
