// SPDX-License-Identifier: BSD-3-Clause
/// @file fuzz_pcd.cpp
/// @brief libFuzzer target of the PCD reader (float and double clouds).
#include <abcm/io/pcd.hpp>
#include <cmath>

#include "fuzz_common.hpp"

namespace {
template <class Scalar>
void read(const std::uint8_t* data, std::size_t size) {
  const auto cloud = abcm::io::decode_pcd<Scalar>(data, size, "fuzz.pcd");
  abcm::fuzz::expect_valid([&] { cloud.check("fuzz.pcd"); });  // buffers match width x height
  for (abcm::Index i = 0; i < cloud.xyz.size(); ++i)
    if (std::isinf(cloud.xyz.data()[i])) abcm::fuzz::finding("infinite coordinate");
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  abcm::fuzz::run([&] { read<float>(data, size); });
  return abcm::fuzz::run([&] { read<double>(data, size); });
}
