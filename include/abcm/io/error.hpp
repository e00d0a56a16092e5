// SPDX-License-Identifier: BSD-3-Clause
/// @file error.hpp
/// @brief The exception every abcm::io reader and writer throws, and file helpers.
#pragma once

#include <cstddef>
#include <cstdint>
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

/// Files larger than this are refused by the readers (a guard against garbage sizes).
constexpr std::uint64_t max_file_bytes() {
  return std::uint64_t(1) << 32;
}

/// @brief Reads a whole file into a byte container (std::vector<std::uint8_t> or std::string).
/// @throws IoError if it cannot be opened or read, or is larger than max_file_bytes().
template <class Bytes>
Bytes read_file_as(const std::string& path) {
  std::ifstream in(path, std::ios::binary | std::ios::ate);
  if (!in) throw IoError(path, "cannot open the file for reading");
  const std::streamoff size = in.tellg();
  if (size < 0) throw IoError(path, "cannot determine the file size");
  if (static_cast<std::uint64_t>(size) > max_file_bytes())
    throw IoError(path, "file too large (" + std::to_string(size) + " bytes)");
  Bytes bytes(static_cast<std::size_t>(size), 0);
  in.seekg(0);
  if (size > 0 && !in.read(reinterpret_cast<char*>(bytes.data()), size))
    throw IoError(path, "read error");
  return bytes;
}

/// @brief Reads a whole file into memory.
/// @throws IoError if it cannot be opened or read, or is larger than max_file_bytes().
inline std::vector<std::uint8_t> read_file_bytes(const std::string& path) {
  return read_file_as<std::vector<std::uint8_t>>(path);
}

/// @brief Reads a whole text file (JSON, YAML) into memory.
/// @throws IoError if it cannot be opened or read, or is larger than max_file_bytes().
inline std::string read_file_text(const std::string& path) {
  return read_file_as<std::string>(path);
}

/// @brief Writes bytes to a file, replacing it.
/// @throws IoError if the file cannot be opened or written.
inline void write_file_bytes(const std::string& path, const void* data, std::size_t size) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  if (!out) throw IoError(path, "cannot open the file for writing");
  if (size > 0) out.write(static_cast<const char*>(data), static_cast<std::streamsize>(size));
  out.flush();
  if (!out) throw IoError(path, "write error");
}

}  // namespace detail
}  // namespace io
}  // namespace abcm
