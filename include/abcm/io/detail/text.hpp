// SPDX-License-Identifier: BSD-3-Clause
/// @file text.hpp
/// @brief Text helpers shared by the readers: lines, tokens and numbers of PCD and PLY
/// headers and ascii data, numbers of JSON and YAML documents.
#pragma once

#include <algorithm>
#include <charconv>
#include <cstddef>
#include <string_view>
#include <system_error>
#include <vector>

namespace abcm {
namespace io {
namespace detail {

/// @brief Walks the `\n`-separated lines of a text; a last line without `\n` counts too.
class TextLines {
 public:
  /// @param text the text (not copied: it must outlive the walker).
  explicit TextLines(std::string_view text) : text_(text) {}

  /// Moves to the next line; false once the text is used up.
  bool next() {
    if (pos_ >= text_.size()) return false;
    const std::size_t end = std::min(text_.find('\n', pos_), text_.size());
    line_ = text_.substr(pos_, end - pos_);
    pos_ = end + 1;
    ++number_;
    return true;
  }
  /// The current line, without its `\n` (a `\r` before it is kept).
  std::string_view line() const { return line_; }
  /// The 1-based number of the current line (0 before the first next()).
  int number() const { return number_; }
  /// The first byte after the current line and its `\n` (at most the text's size).
  std::size_t offset() const { return std::min(pos_, text_.size()); }

 private:
  std::string_view text_, line_;
  std::size_t pos_ = 0;
  int number_ = 0;
};

/// @brief True if `line` holds a control byte other than tab and carriage return (and,
/// with `reject_high`, a byte >= 0x7f): binary data where text is expected.
inline bool has_control_bytes(std::string_view line, bool reject_high) {
  for (const char c : line) {
    const auto u = static_cast<unsigned char>(c);
    if ((u < 0x20 && c != '\t' && c != '\r') || (reject_high && u >= 0x7f)) return true;
  }
  return false;
}

/// The tokens of a line separated by spaces, tabs and carriage returns.
inline std::vector<std::string_view> split_tokens(std::string_view line) {
  std::vector<std::string_view> t;
  auto space = [&](std::size_t i) { return line[i] == ' ' || line[i] == '\t' || line[i] == '\r'; };
  std::size_t i = 0;
  while (i < line.size()) {
    while (i < line.size() && space(i))
      ++i;
    const std::size_t s = i;
    while (i < line.size() && !space(i))
      ++i;
    if (i > s) t.push_back(line.substr(s, i - s));
  }
  return t;
}

/// Parses the whole of `s` as a decimal integer (an optional `-`, no `+`); false otherwise.
inline bool parse_integer(std::string_view s, long long& v) {
  const auto r = std::from_chars(s.data(), s.data() + s.size(), v);
  return r.ec == std::errc() && r.ptr == s.data() + s.size();
}

/// Outcome of parse_decimal().
enum class DecimalParse {
  ok,         ///< a representable number (also `inf` and `nan`, as std::from_chars reads them)
  underflow,  ///< too small for a double: the value is set to 0
  overflow,   ///< too large for a double: the value is set to 0
  invalid     ///< not a number, or characters after it: the value is unchanged
};

/// @brief Parses the whole of `s` as a floating-point number (std::from_chars general
/// format, after an optional leading `+`).
///
/// A number out of range is an underflow if its mantissa has no non-zero digit or its
/// exponent is negative, an overflow otherwise.
inline DecimalParse parse_decimal(std::string_view s, double& v) {
  if (!s.empty() && s.front() == '+') s.remove_prefix(1);
  const char* end = s.data() + s.size();
  const auto r = std::from_chars(s.data(), end, v);
  if (r.ec == std::errc::result_out_of_range && r.ptr == end) {
    v = 0.0;
    const std::size_t e = s.find_first_of("eE");
    const std::string_view mantissa = s.substr(0, e);
    const bool nonzero_mantissa = mantissa.find_first_of("123456789") != std::string_view::npos;
    const bool negative_exp = e != std::string_view::npos && e + 1 < s.size() && s[e + 1] == '-';
    return !nonzero_mantissa || negative_exp ? DecimalParse::underflow : DecimalParse::overflow;
  }
  return r.ec == std::errc() && r.ptr == end ? DecimalParse::ok : DecimalParse::invalid;
}

}  // namespace detail
}  // namespace io
}  // namespace abcm
