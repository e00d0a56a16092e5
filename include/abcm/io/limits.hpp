// SPDX-License-Identifier: BSD-3-Clause
/// @file limits.hpp
/// @brief ReadLimits: the sizes a reader accepts before it allocates, so that a hostile or
/// corrupt file fails with an abcm::io error instead of exhausting memory, stack or time.
///
/// The defaults keep every reader's peak memory below about 0.6 GiB and its time linear in
/// the input (a few seconds at most); docs/reliability.md lists what each reader allocates
/// per unit of each limit.
#pragma once

#include <cstdint>
#include <string>

#include "error.hpp"

namespace abcm {
namespace io {

/// @brief Upper bounds a reader checks before it allocates (see docs/reliability.md).
///
/// Every reader takes a `const ReadLimits&` (default `ReadLimits{}`); an input beyond a limit
/// is rejected with an IoError naming the file, where the size was announced and the limit.
struct ReadLimits {
  /// Bytes of a file, and of any buffer decompressed from it (PCD LZF data, PNG scanlines).
  std::uint64_t max_bytes = std::uint64_t(256) << 20;
  /// Points of a PCD cloud; vertices and triangles of a PLY mesh.
  std::uint64_t max_points = std::uint64_t(1) << 22;
  /// Pixels (width x height) of a PNG image.
  std::uint64_t max_pixels = std::uint64_t(1) << 23;
  /// Values (numbers, strings, arrays, objects, ...) of a JSON or YAML document.
  std::uint64_t max_values = std::uint64_t(1) << 21;
  /// Deepest nesting of JSON or YAML arrays and objects (block and flow collections).
  int max_depth = 512;
};

namespace detail {

/// @brief Throws an IoError naming `source`, `what` and the limit when `value > limit`.
/// @param what e.g. "PCD header: POINTS"; @param limit_name e.g. "max_points".
inline void check_limit(const std::string& source, const std::string& what, std::uint64_t value,
                        std::uint64_t limit, const char* limit_name) {
  if (value > limit)
    throw IoError(source, what + " " + std::to_string(value) + " exceeds the limit " +
                              std::to_string(limit) + " (ReadLimits::" + limit_name + ")");
}

}  // namespace detail
}  // namespace io
}  // namespace abcm
