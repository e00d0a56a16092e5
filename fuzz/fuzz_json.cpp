// SPDX-License-Identifier: BSD-3-Clause
/// @file fuzz_json.cpp
/// @brief libFuzzer target of abcm::io::parse_json (and dump() of what it parsed).
#include <abcm/io/json.hpp>
#include <string_view>

#include "fuzz_common.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return abcm::fuzz::run([&] {
    const std::string_view text(reinterpret_cast<const char*>(data), size);
    const abcm::io::Json v = abcm::io::parse_json(text, "fuzz.json");
    // Every parsed number is finite, so the value writes and reads back equal.
    if (abcm::io::parse_json(v.dump(), "dump.json") != v) abcm::fuzz::finding("dump round trip");
  });
}
