// SPDX-License-Identifier: BSD-3-Clause
/// @file fuzz_png.cpp
/// @brief libFuzzer target of the PNG reader: 8-bit natural, 16-bit gray, depth in metres.
#include <abcm/io/png.hpp>
#include <cmath>

#include "fuzz_common.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  abcm::fuzz::run([&] {
    const auto img = abcm::io::decode_png8(data, size, "fuzz.png");
    if (img.data.size() != std::size_t(img.width * img.height * img.channels))
      abcm::fuzz::finding("image buffer size");
  });
  abcm::fuzz::run([&] { (void)abcm::io::decode_png16(data, size, "fuzz.png", 1); });
  return abcm::fuzz::run([&] {
    const auto depth = abcm::io::decode_depth_png<float>(data, size, "fuzz.png");
    for (abcm::Index i = 0; i < depth.size(); ++i)
      if (std::isinf(depth.data()[i])) abcm::fuzz::finding("infinite depth");
  });
}
