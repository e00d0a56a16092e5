// SPDX-License-Identifier: BSD-3-Clause
/// @file png_chunks.hpp
/// @brief Test-only PNG pieces, independent of abcm::io's encoder: big-endian words,
/// chunks with correct (or deliberately wrong) CRCs, IHDR bodies and zlib streams.
#pragma once

#include <zlib.h>

#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

namespace abcm::test {

/// Bytes of a test file.
using Bytes = std::vector<std::uint8_t>;

/// Appends v big-endian.
inline void put32(Bytes& b, std::uint32_t v) {
  for (int s = 24; s >= 0; s -= 8)
    b.push_back(std::uint8_t(v >> s));
}

/// Appends a chunk (length, type, body, CRC; the CRC off by one bit unless good_crc).
inline void add_chunk(Bytes& png, const std::string& type, const Bytes& body,
                      bool good_crc = true) {
  put32(png, std::uint32_t(body.size()));
  Bytes tb(type.begin(), type.end());
  tb.insert(tb.end(), body.begin(), body.end());
  png.insert(png.end(), tb.begin(), tb.end());
  std::uint32_t crc = std::uint32_t(crc32(0, tb.data(), uInt(tb.size())));
  put32(png, good_crc ? crc : crc ^ 1u);
}

/// The 13 bytes of an IHDR chunk.
inline Bytes ihdr_body(std::uint32_t w, std::uint32_t h, int bit_depth, int color_type,
                       int interlace) {
  Bytes b;
  put32(b, w);
  put32(b, h);
  b.push_back(std::uint8_t(bit_depth));
  b.push_back(std::uint8_t(color_type));
  b.push_back(0);
  b.push_back(0);
  b.push_back(std::uint8_t(interlace));
  return b;
}

/// A zlib stream of raw. @throws std::runtime_error if zlib fails.
inline Bytes zlib_compress(const Bytes& raw) {
  uLongf n = compressBound(uLong(raw.size()));
  Bytes z(n);
  if (compress(z.data(), &n, raw.data(), uLong(raw.size())) != Z_OK)
    throw std::runtime_error("zlib compress failed");
  z.resize(n);
  return z;
}

/// The 8-byte PNG signature followed by the given chunks.
inline Bytes png_of_chunks(const std::vector<std::pair<std::string, Bytes>>& chunks) {
  Bytes b = {137, 80, 78, 71, 13, 10, 26, 10};
  for (const auto& c : chunks)
    add_chunk(b, c.first, c.second);
  return b;
}

}  // namespace abcm::test
