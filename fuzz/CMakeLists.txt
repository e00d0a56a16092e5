# SPDX-License-Identifier: BSD-3-Clause
# libFuzzer targets of the abcm::io readers (docs/reliability.md), built with
# -DABCM_BUILD_FUZZERS=ON and clang: one fuzz_<reader> per reader, with address and
# undefined-behaviour sanitizers, and seed corpora written by the build into
# <build>/fuzz/corpus/<reader> (abcm_fuzz_make_seeds). fuzz/run.sh runs them all.
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "ABCM_BUILD_FUZZERS needs clang (libFuzzer): -DCMAKE_CXX_COMPILER=clang++")
endif()

set(ABCM_FUZZ_FLAGS -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=undefined
                    -fno-omit-frame-pointer -g)
set(ABCM_FUZZ_TARGETS json yaml template png pcd ply)
foreach(reader IN LISTS ABCM_FUZZ_TARGETS)
  add_executable(fuzz_${reader} fuzz_${reader}.cpp)
  target_link_libraries(fuzz_${reader} PRIVATE abcm::io abcm::sim)
  target_compile_options(fuzz_${reader} PRIVATE ${ABCM_FUZZ_FLAGS})
  target_link_options(fuzz_${reader} PRIVATE ${ABCM_FUZZ_FLAGS})
  abcm_set_warnings(fuzz_${reader})
endforeach()

# Seed corpora: made by the build from abcm::io's writers and the shipped templates.
add_executable(abcm_fuzz_make_seeds make_seeds.cpp)
target_link_libraries(abcm_fuzz_make_seeds PRIVATE abcm::io)
target_include_directories(abcm_fuzz_make_seeds PRIVATE ${PROJECT_SOURCE_DIR}/tests/support)
abcm_set_warnings(abcm_fuzz_make_seeds)
set(_stamp ${CMAKE_CURRENT_BINARY_DIR}/corpus/.stamp)
file(GLOB _shipped CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/share/abcm/templates/*.json)
add_custom_command(OUTPUT ${_stamp}
  COMMAND abcm_fuzz_make_seeds ${CMAKE_CURRENT_BINARY_DIR}/corpus
          ${PROJECT_SOURCE_DIR}/share/abcm/templates
  COMMAND ${CMAKE_COMMAND} -E touch ${_stamp}
  DEPENDS abcm_fuzz_make_seeds ${_shipped}
  COMMENT "abcm fuzz: writing the seed corpora")
add_custom_target(abcm_fuzz_seeds ALL DEPENDS ${_stamp})
