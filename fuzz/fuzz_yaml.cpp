// SPDX-License-Identifier: BSD-3-Clause
/// @file fuzz_yaml.cpp
/// @brief libFuzzer target of abcm::io::parse_yaml.
#include <abcm/io/yaml.hpp>
#include <string_view>

#include "fuzz_common.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return abcm::fuzz::run([&] {
    const std::string_view text(reinterpret_cast<const char*>(data), size);
    (void)abcm::io::parse_yaml(text, "fuzz.yaml");
  });
}
