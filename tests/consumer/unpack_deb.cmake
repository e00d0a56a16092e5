# SPDX-License-Identifier: BSD-3-Clause
# cmake -DCPACK=<cpack> -DBUILD_DIR=<abcm build dir> -DOUT=<dir> -P unpack_deb.cmake
# Builds the Debian packages with CPack in BUILD_DIR and unpacks abcm-dev into OUT (dpkg-deb -x).
file(REMOVE_RECURSE ${OUT})
file(GLOB _old ${BUILD_DIR}/abcm*.deb ${BUILD_DIR}/python3-abcm*.deb)
if(_old)
  file(REMOVE ${_old})
endif()
execute_process(COMMAND ${CPACK} -G DEB WORKING_DIRECTORY ${BUILD_DIR} RESULT_VARIABLE rc)
file(GLOB _deb ${BUILD_DIR}/abcm-dev_*.deb)
if(NOT rc EQUAL 0 OR NOT _deb)
  message(FATAL_ERROR "cpack -G DEB failed (${rc})")
endif()
execute_process(COMMAND dpkg-deb -x ${_deb} ${OUT} RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "dpkg-deb -x ${_deb} failed (${rc})")
endif()
execute_process(COMMAND dpkg-deb -f ${_deb} Package Version Architecture Depends)
