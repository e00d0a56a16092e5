// SPDX-License-Identifier: BSD-3-Clause
/// @file error.hpp
/// @brief The exception every abcm::io reader and writer throws, and file helpers.
#pragma once

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace abcm {
namespace io {

/// @brief A file could not be read or written: malformed content, a failed open,
/// an unsupported feature.
///
/// what() names the file (or the source name given for in-memory data) and the
/// problem, e.g. `abcm::io: cloud.pcd: DATA binary_compressed: truncated payload`.
class IoError : public std::runtime_error {
 public:
  /// @param source file name (or source name of in-memory data).
  /// @param problem what went wrong, without the file name.
  IoError(const std::string& source, const std::string& problem)
      : std::runtime_error("abcm::io: " + source + ": " + problem),
        source_(source),
        problem_(problem) {}

  /// The file (or source name) the error is about.
  const std::string& source() const noexcept { return source_; }
  /// The problem, without the file name.
  const std::string& problem() const noexcept { return problem_; }

 protected:
  /// For derived errors that format what() themselves.
  IoError(const std::string& what, const std::string& source, const std::string& problem)
      : std::runtime_error(what), source_(source), problem_(problem) {}

 private:
  std::string source_;
  std::string problem_;
};

namespace detail {

/// Files larger than this are refused by the readers whatever their limits say.
constexpr std::uint64_t max_file_bytes() {
  return std::uint64_t(1) << 32;
}

/// @brief Reads a whole file into a byte container (std::vector<std::uint8_t> or std::string).
/// @param max_bytes largest file accepted (ReadLimits::max_bytes), checked before allocating.
/// @throws IoError if it cannot be opened or read, or is larger than max_bytes.
template <class Bytes>
Bytes read_file_as(const std::string& path, std::uint64_t max_bytes = max_file_bytes()) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) throw IoError(path, "is a directory, not a file");
  std::ifstream in(path, std::ios::binary | std::ios::ate);
  if (!in) throw IoError(path, "cannot open the file for reading");
  const std::streamoff size = in.tellg();
  if (size < 0) throw IoError(path, "cannot determine the file size (not a regular file?)");
  const std::uint64_t limit = max_bytes < max_file_bytes() ? max_bytes : max_file_bytes();
  if (static_cast<std::uint64_t>(size) > limit)
    throw IoError(path, "file of " + std::to_string(size) + " bytes exceeds the limit " +
                            std::to_string(limit) + " (ReadLimits::max_bytes)");
  Bytes bytes(static_cast<std::size_t>(size), 0);
  in.seekg(0);
  if (size > 0 && !in.read(reinterpret_cast<char*>(bytes.data()), size))
    throw IoError(path, "read error (a directory, or the file changed while reading?)");
  return bytes;
}

/// @brief Reads a whole file into memory.
/// @throws IoError if it cannot be opened or read, or is larger than max_bytes.
inline std::vector<std::uint8_t> read_file_bytes(const std::string& path,
                                                 std::uint64_t max_bytes = max_file_bytes()) {
  return read_file_as<std::vector<std::uint8_t>>(path, max_bytes);
}

/// @brief Reads a whole text file (JSON, YAML) into memory.
/// @throws IoError if it cannot be opened or read, or is larger than max_bytes.
inline std::string read_file_text(const std::string& path,
                                  std::uint64_t max_bytes = max_file_bytes()) {
  return read_file_as<std::string>(path, max_bytes);
}

/// @brief Writes bytes to a file atomically: to `path` + `.tmp` in the same folder first,
/// renamed over `path` once complete, so a reader (or a crash) never sees half a file.
/// Every abcm::io writer goes through this. A `path` that exists and is not a regular file
/// (a device such as /dev/null, a pipe) is written directly.
/// @throws IoError if the file cannot be opened, written or renamed (the temporary is removed).
inline void write_file_bytes(const std::string& path, const void* data, std::size_t size) {
  std::error_code ec;
  const auto type = std::filesystem::status(path, ec).type();
  const bool direct =
      type != std::filesystem::file_type::regular && type != std::filesystem::file_type::not_found;
  const std::string tmp = direct ? path : path + ".tmp";
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) throw IoError(path, "cannot open the file for writing");
    if (size > 0) out.write(static_cast<const char*>(data), static_cast<std::streamsize>(size));
    out.flush();
    if (!out) {
      out.close();
      if (!direct) std::remove(tmp.c_str());
      throw IoError(path, "write error (disk full?)");
    }
  }
  if (!direct && std::rename(tmp.c_str(), path.c_str()) != 0) {
    std::remove(tmp.c_str());
    throw IoError(path, "cannot replace the file (rename of " + tmp + " failed)");
  }
}

}  // namespace detail
}  // namespace io
}  // namespace abcm
