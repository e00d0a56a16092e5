// SPDX-License-Identifier: BSD-3-Clause
/// @file lzf.hpp
/// @brief LZF compression (the format of liblzf by Marc Lehmann), as used by PCD
/// `binary_compressed` files.
///
/// Stream format: a control byte `c`; `c < 32`: `c + 1` literal bytes follow;
/// otherwise a back reference of length `(c >> 5) + 2` (if `c >> 5 == 7` the next
/// byte is added to the length) at distance `((c & 31) << 8 | next byte) + 1`.
#pragma once

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

namespace abcm {
namespace io {
namespace detail {

/// @brief Decompresses an LZF stream into exactly `out_size` bytes at `out`.
/// @return an empty string on success, otherwise the problem (corrupt or truncated
/// stream, output overflow, reference before the start, wrong total size).
inline std::string lzf_decompress(const std::uint8_t* in, std::size_t in_size, std::uint8_t* out,
                                  std::size_t out_size) {
  std::size_t ip = 0, op = 0;
  while (ip < in_size) {
    const unsigned ctrl = in[ip++];
    if (ctrl < 32) {
      const std::size_t n = ctrl + 1;
      if (ip + n > in_size) return "truncated literal run at compressed byte " + std::to_string(ip);
      if (op + n > out_size)
        return "decompressed data longer than " + std::to_string(out_size) + " bytes";
      std::copy(in + ip, in + ip + n, out + op);
      ip += n;
      op += n;
    } else {
      std::size_t len = ctrl >> 5;
      if (len == 7) {
        if (ip >= in_size) return "truncated back reference";
        len += in[ip++];
      }
      if (ip >= in_size) return "truncated back reference";
      const std::size_t dist = ((std::size_t(ctrl & 31) << 8) | in[ip++]) + 1;
      len += 2;
      if (dist > op) return "back reference before the start of the data";
      if (op + len > out_size)
        return "decompressed data longer than " + std::to_string(out_size) + " bytes";
      std::size_t ref = op - dist;
      for (std::size_t k = 0; k < len; ++k)
        out[op++] = out[ref++];  // may overlap
    }
  }
  if (op != out_size)
    return "decompressed data has " + std::to_string(op) + " bytes, expected " +
           std::to_string(out_size);
  return "";
}

/// @brief Compresses `in` to an LZF stream (greedy matching with a hash of 3 bytes).
inline std::vector<std::uint8_t> lzf_compress(const std::uint8_t* in, std::size_t n) {
  constexpr unsigned hash_bits = 14;
  constexpr std::size_t max_dist = 8192, max_len = 264;
  std::vector<std::uint32_t> table(std::size_t(1) << hash_bits, 0);  // position + 1
  std::vector<std::uint8_t> out;
  out.reserve(n + n / 32 + 16);
  std::size_t lit_start = 0, ip = 0;
  auto flush_literals = [&](std::size_t end) {
    while (lit_start < end) {
      const std::size_t k = std::min<std::size_t>(32, end - lit_start);
      out.push_back(std::uint8_t(k - 1));
      out.insert(out.end(), in + lit_start, in + lit_start + k);
      lit_start += k;
    }
  };
  auto hash = [&](std::size_t p) {
    const std::uint32_t v =
        (std::uint32_t(in[p]) << 16) | (std::uint32_t(in[p + 1]) << 8) | in[p + 2];
    return (v * 2654435761u) >> (32 - hash_bits);
  };
  while (ip + 2 < n) {
    const std::uint32_t h = hash(ip);
    const std::size_t ref1 = table[h];
    table[h] = std::uint32_t(ip + 1);
    if (ref1 > 0) {
      const std::size_t ref = ref1 - 1;
      if (ref < ip && ip - ref <= max_dist && in[ref] == in[ip] && in[ref + 1] == in[ip + 1] &&
          in[ref + 2] == in[ip + 2]) {
        const std::size_t limit = std::min(max_len, n - ip);
        std::size_t len = 3;
        while (len < limit && in[ref + len] == in[ip + len])
          ++len;
        flush_literals(ip);
        const std::size_t dist = ip - ref - 1;
        const std::size_t l = len - 2;
        if (l < 7) {
          out.push_back(std::uint8_t((l << 5) | (dist >> 8)));
        } else {
          out.push_back(std::uint8_t((7 << 5) | (dist >> 8)));
          out.push_back(std::uint8_t(l - 7));
        }
        out.push_back(std::uint8_t(dist & 255));
        // Index the positions inside the match (sparsely) so later data can refer to them.
        for (std::size_t k = ip + 1; k + 2 < n && k < ip + len; k += 2)
          table[hash(k)] = std::uint32_t(k + 1);
        ip += len;
        lit_start = ip;
        continue;
      }
    }
    ++ip;
  }
  flush_literals(n);
  return out;
}

}  // namespace detail
}  // namespace io
}  // namespace abcm
