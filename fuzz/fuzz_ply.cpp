// SPDX-License-Identifier: BSD-3-Clause
/// @file fuzz_ply.cpp
/// @brief libFuzzer target of the PLY reader (float and double meshes).
#include <abcm/io/ply.hpp>

#include "fuzz_common.hpp"

namespace {
template <class Scalar>
void read(const std::uint8_t* data, std::size_t size) {
  const auto mesh = abcm::io::decode_ply<Scalar>(data, size, "fuzz.ply");
  // Colour, normals and triangle indices match the vertices.
  abcm::fuzz::expect_valid([&] { mesh.check("fuzz.ply"); });
  if (!mesh.vertices.allFinite() || !mesh.normals.allFinite())
    abcm::fuzz::finding("non-finite vertex or normal");
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  abcm::fuzz::run([&] { read<float>(data, size); });
  return abcm::fuzz::run([&] { read<double>(data, size); });
}
