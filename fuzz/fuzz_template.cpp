// SPDX-License-Identifier: BSD-3-Clause
/// @file fuzz_template.cpp
/// @brief libFuzzer target of the garment template reader (JSON, then
/// abcm::sim::template_from_json in double and float).
#include <abcm/sim/template_io.hpp>
#include <string_view>

#include "fuzz_common.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return abcm::fuzz::run([&] {
    const std::string_view text(reinterpret_cast<const char*>(data), size);
    const abcm::io::Json j = abcm::io::parse_json(text, "fuzz_template.json");
    const auto t = abcm::sim::template_from_json<double>(j);
    const auto f = abcm::sim::template_from_json<float>(j);
    if (!t.outline.allFinite() || !f.outline.allFinite() || !f.skeleton_center.allFinite())
      abcm::fuzz::finding("non-finite template");
    if (!abcm::sim::template_problem(f).empty()) abcm::fuzz::finding("invalid float template");
  });
}
