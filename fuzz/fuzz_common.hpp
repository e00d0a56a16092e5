// SPDX-License-Identifier: BSD-3-Clause
/// @file fuzz_common.hpp
/// @brief What every abcm fuzz target shares: a reader may throw abcm::io errors (an expected
/// rejection), anything else escapes to libFuzzer as a finding; results must be finite.
#pragma once

#include <abcm/io/error.hpp>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>

namespace abcm::fuzz {

/// @brief Runs `read` on the input; an abcm::io::IoError is a clean rejection, every other
/// exception propagates (libFuzzer reports it and the input that caused it).
template <class Read>
int run(Read&& read) {
  try {
    read();
  } catch (const abcm::io::IoError&) {
  }
  return 0;
}

/// @brief A finding: prints what is wrong and aborts (libFuzzer saves the input).
[[noreturn]] inline void finding(const char* what) {
  std::fprintf(stderr, "abcm fuzz finding: %s\n", what);
  std::abort();
}

/// @brief Runs a consistency check of a reader's result: an error from it is a finding.
template <class Check>
void expect_valid(Check&& check) {
  try {
    check();
  } catch (const abcm::io::IoError& e) {
    std::fprintf(stderr, "abcm fuzz finding: %s\n", e.what());
    std::abort();
  }
}

}  // namespace abcm::fuzz
