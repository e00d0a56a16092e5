# SPDX-License-Identifier: BSD-3-Clause
include_guard(GLOBAL)
# abcm_set_warnings(<target>): the warning set abcm's own targets build with.
function(abcm_set_warnings target)
  if(CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
    target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic)
    if(ABCM_WARNINGS_AS_ERRORS)
      target_compile_options(${target} PRIVATE -Werror)
    endif()
  endif()
endfunction()

# The folder with the real recordings (../shared/data next to the checkout);
# tests look at the environment variable ABCM_DATA_DIR first.
set(ABCM_DEFAULT_DATA_DIR "${PROJECT_SOURCE_DIR}/../shared/data" CACHE PATH
    "Folder with the real recordings (clopema/, kinect/)")
