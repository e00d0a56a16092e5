// SPDX-License-Identifier: BSD-3-Clause
/// @file json.hpp
/// @brief A small, dependency-free JSON value type with a strict parser and a writer.
///
/// - RFC 8259 JSON; numbers are `double`; objects keep their insertion order.
/// - Every parsed value remembers its source name, line and column, so a reader
///   of a higher-level format (a garment template, a camera file) can report a
///   semantic problem where it is: `value.error("negative width")` gives
///   `abcm::io: pants.json:12:7: negative width`.
/// - Parse errors throw JsonError naming the source, line, column and problem.
/// - Output is compact (`dump()`) or pretty (`dump(2)`); in pretty output an
///   array holding only scalars stays on one line, so 3 x N matrices stay readable.
#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <initializer_list>
#include <memory>
#include <string>
#include <string_view>
#include <system_error>
#include <type_traits>
#include <utility>
#include <variant>
#include <vector>

#include "../core/config.hpp"
#include "detail/text.hpp"
#include "error.hpp"
#include "limits.hpp"

namespace abcm {
namespace io {

/// @brief A JSON parse error or a semantic error at a position of a JSON document.
///
/// what() is `abcm::io: SOURCE:LINE:COLUMN: PROBLEM` (LINE and COLUMN are 1-based;
/// both 0 when the position is unknown, and then omitted).
class JsonError : public IoError {
 public:
  /// @param source source name (file); @param line 1-based line (0 = unknown);
  /// @param column 1-based column in bytes (0 = unknown); @param problem what is wrong.
  JsonError(const std::string& source, int line, int column, const std::string& problem)
      : IoError(format(source, line, column, problem), source, problem),
        line_(line),
        column_(column) {}

  /// 1-based line of the problem (0 if unknown).
  int line() const noexcept { return line_; }
  /// 1-based column (byte) of the problem (0 if unknown).
  int column() const noexcept { return column_; }

 private:
  static std::string format(const std::string& source, int line, int column,
                            const std::string& problem) {
    std::string w = "abcm::io: " + source;
    if (line > 0) w += ":" + std::to_string(line) + ":" + std::to_string(column);
    return w + ": " + problem;
  }
  int line_;
  int column_;
};

/// @brief A JSON value: null, boolean, number (double), string, array or object.
///
/// Objects keep their members in insertion order. Accessors of the wrong type
/// and missing keys throw JsonError at the value's source position.
class Json {
 public:
  /// The kind of a value.
  enum class Type { null, boolean, number, string, array, object };
  /// Array storage.
  using Array = std::vector<Json>;
  /// Object storage: members in insertion order.
  using Object = std::vector<std::pair<std::string, Json>>;

  /// null.
  Json() = default;
  /// null.
  Json(std::nullptr_t) {}
  /// A boolean.
  Json(bool b) : value_(b) {}
  /// A number from any arithmetic type (stored as double).
  template <class T, std::enable_if_t<std::is_arithmetic_v<T> && !std::is_same_v<T, bool>, int> = 0>
  Json(T number) : value_(static_cast<double>(number)) {}
  /// A string.
  Json(const char* s) : value_(std::string(s)) {}
  /// A string.
  Json(std::string s) : value_(std::move(s)) {}
  /// A string.
  Json(std::string_view s) : value_(std::string(s)) {}
  /// An array.
  Json(Array a) : value_(std::move(a)) {}
  /// An object.
  Json(Object o) : value_(std::move(o)) {}

  /// @brief An array of the given items, e.g. `Json::array({1, 2, "x"})`.
  static Json array(std::initializer_list<Json> items = {}) { return Json(Array(items)); }
  /// @brief An object of the given members, e.g. `Json::object({{"a", 1}, {"b", "x"}})`.
  static Json object(std::initializer_list<std::pair<std::string, Json>> members = {}) {
    Json j{Object{}};
    for (const auto& m : members)
      j.set(m.first, m.second);
    return j;
  }

  /// The kind of this value.
  Type type() const noexcept { return static_cast<Type>(value_.index()); }
  /// Is null.
  bool is_null() const noexcept { return type() == Type::null; }
  /// Is a boolean.
  bool is_bool() const noexcept { return type() == Type::boolean; }
  /// Is a number.
  bool is_number() const noexcept { return type() == Type::number; }
  /// Is a string.
  bool is_string() const noexcept { return type() == Type::string; }
  /// Is an array.
  bool is_array() const noexcept { return type() == Type::array; }
  /// Is an object.
  bool is_object() const noexcept { return type() == Type::object; }

  /// @brief The boolean. @throws JsonError if not a boolean.
  bool as_bool() const { return get<bool>(Type::boolean); }
  /// @brief The number. @throws JsonError if not a number.
  double as_number() const { return get<double>(Type::number); }
  /// @brief The number as an integer. @throws JsonError if not an integral number in range.
  std::int64_t as_int() const {
    const double d = as_number();
    if (!(d >= -9007199254740992.0 && d <= 9007199254740992.0) || std::floor(d) != d)
      throw error("expected an integer, got " + number_to_string(d));
    return static_cast<std::int64_t>(d);
  }
  /// @brief The string. @throws JsonError if not a string.
  const std::string& as_string() const { return get<std::string>(Type::string); }
  /// @brief The items. @throws JsonError if not an array.
  const Array& as_array() const { return get<Array>(Type::array); }
  /// @brief The items. @throws JsonError if not an array.
  Array& as_array() { return const_cast<Array&>(std::as_const(*this).as_array()); }
  /// @brief The members in insertion order. @throws JsonError if not an object.
  const Object& as_object() const { return get<Object>(Type::object); }
  /// @brief The members in insertion order. @throws JsonError if not an object.
  Object& as_object() { return const_cast<Object&>(std::as_const(*this).as_object()); }

  /// Number of items (array), members (object), 0 otherwise.
  std::size_t size() const noexcept {
    if (const auto* a = std::get_if<Array>(&value_)) return a->size();
    if (const auto* o = std::get_if<Object>(&value_)) return o->size();
    return 0;
  }

  /// @brief Item i of an array. @throws JsonError if not an array or i is out of range.
  const Json& at(std::size_t i) const {
    const Array& a = as_array();
    if (i >= a.size())
      throw error("index " + std::to_string(i) + " out of range (array of " +
                  std::to_string(a.size()) + ")");
    return a[i];
  }
  /// @brief Item i of an array. @throws JsonError if not an array or i is out of range.
  Json& at(std::size_t i) { return const_cast<Json&>(std::as_const(*this).at(i)); }

  /// @brief The member named key, or nullptr. @throws JsonError if not an object.
  const Json* find(std::string_view key) const {
    for (const auto& m : as_object())
      if (m.first == key) return &m.second;
    return nullptr;
  }
  /// @brief The member named key, or nullptr. @throws JsonError if not an object.
  Json* find(std::string_view key) { return const_cast<Json*>(std::as_const(*this).find(key)); }
  /// @brief Whether an object has the member key (false for non-objects).
  bool contains(std::string_view key) const { return is_object() && find(key) != nullptr; }
  /// @brief The member named key. @throws JsonError if not an object or the key is missing.
  const Json& at(std::string_view key) const {
    if (const Json* j = find(key)) return *j;
    throw error("missing key \"" + std::string(key) + "\"");
  }
  /// @brief The member named key. @throws JsonError if not an object or the key is missing.
  Json& at(std::string_view key) { return const_cast<Json&>(std::as_const(*this).at(key)); }
  /// @brief The member named key, appended as null if missing; a null value becomes an
  /// empty object first. @throws JsonError if neither null nor an object.
  Json& operator[](std::string_view key) {
    if (is_null()) value_ = Object{};
    if (Json* j = find(key)) return *j;
    as_object().emplace_back(std::string(key), Json());
    return as_object().back().second;
  }
  /// @brief Sets member key (replacing its value in place, or appending it); a null value
  /// becomes an empty object first. @return *this. @throws JsonError if not an object.
  Json& set(std::string_view key, Json value) {
    (*this)[key] = std::move(value);
    return *this;
  }
  /// @brief Appends an item; a null value becomes an empty array first.
  /// @throws JsonError if neither null nor an array.
  Json& push_back(Json item) {
    if (is_null()) value_ = Array{};
    as_array().push_back(std::move(item));
    return as_array().back();
  }

  /// @brief Value equality (numbers compare as doubles, objects ignore member order;
  /// source positions are ignored).
  friend bool operator==(const Json& a, const Json& b) {
    if (a.type() != b.type()) return false;
    if (a.is_object()) {
      const Object& oa = a.as_object();
      if (oa.size() != b.size()) return false;
      for (const auto& m : oa) {
        const Json* other = b.find(m.first);
        if (!other || !(*other == m.second)) return false;
      }
      return true;
    }
    if (a.is_array()) return a.as_array() == b.as_array();
    return a.value_ == b.value_;
  }
  /// Value inequality.
  friend bool operator!=(const Json& a, const Json& b) { return !(a == b); }

  /// @brief Serialises the value.
  /// @param indent < 0: compact, one line; >= 0: pretty, with this many spaces per level.
  /// @throws std::invalid_argument for a non-finite number (JSON cannot represent it).
  std::string dump(int indent = -1) const {
    std::string out;
    dump_to(out, indent, 0);
    return out;
  }

  /// Source name of a parsed value ("" for a constructed one).
  const std::string& source() const noexcept {
    static const std::string none;
    return source_ ? *source_ : none;
  }
  /// 1-based line where a parsed value starts (0 for a constructed one).
  int line() const noexcept { return line_; }
  /// 1-based column (byte) where a parsed value starts (0 for a constructed one).
  int column() const noexcept { return column_; }

  /// @brief An error at this value's position, to throw from a higher-level reader:
  /// `throw value.error("negative width")`.
  JsonError error(const std::string& problem) const {
    return JsonError(source_ ? *source_ : std::string("<json>"), line_, column_, problem);
  }

  /// Name of a type, for messages.
  static const char* type_name(Type t) {
    switch (t) {
      case Type::null:
        return "null";
      case Type::boolean:
        return "a boolean";
      case Type::number:
        return "a number";
      case Type::string:
        return "a string";
      case Type::array:
        return "an array";
      case Type::object:
        return "an object";
    }
    return "?";
  }

  /// @brief Shortest decimal text that reads back as exactly d (locale-independent).
  /// @throws std::invalid_argument if d is not finite.
  static std::string number_to_string(double d) {
    if (!std::isfinite(d)) throw std::invalid_argument("abcm::io::Json: non-finite number");
    char buf[64];
    const auto r = std::to_chars(buf, buf + sizeof(buf), d);
    return std::string(buf, r.ptr);
  }

 private:
  friend class JsonParser;
  friend class YamlParser;

  template <class T>
  const T& get(Type t) const {
    if (const T* v = std::get_if<T>(&value_)) return *v;
    throw error(std::string("expected ") + type_name(t) + ", got " + type_name(type()));
  }

  static void dump_string(std::string& out, const std::string& s) {
    static const char* hex = "0123456789abcdef";
    out += '"';
    for (const char ch : s) {
      const auto c = static_cast<unsigned char>(ch);
      switch (c) {
        case '"':
          out += "\\\"";
          break;
        case '\\':
          out += "\\\\";
          break;
        case '\b':
          out += "\\b";
          break;
        case '\f':
          out += "\\f";
          break;
        case '\n':
          out += "\\n";
          break;
        case '\r':
          out += "\\r";
          break;
        case '\t':
          out += "\\t";
          break;
        default:
          if (c < 0x20) {
            out += "\\u00";
            out += hex[c >> 4];
            out += hex[c & 15];
          } else {
            out += ch;
          }
      }
    }
    out += '"';
  }

  static void newline(std::string& out, int indent, int level) {
    out += '\n';
    out.append(static_cast<std::size_t>(indent * level), ' ');
  }

  void dump_to(std::string& out, int indent, int level) const {
    switch (type()) {
      case Type::null:
        out += "null";
        break;
      case Type::boolean:
        out += std::get<bool>(value_) ? "true" : "false";
        break;
      case Type::number:
        out += number_to_string(std::get<double>(value_));
        break;
      case Type::string:
        dump_string(out, std::get<std::string>(value_));
        break;
      case Type::array: {
        const Array& a = std::get<Array>(value_);
        out += '[';
        bool flat = true;
        for (const Json& j : a)
          flat = flat && !j.is_array() && !j.is_object();
        for (std::size_t i = 0; i < a.size(); ++i) {
          if (i > 0) out += (indent >= 0 && flat) ? ", " : ",";
          if (indent >= 0 && !flat) newline(out, indent, level + 1);
          a[i].dump_to(out, indent, level + 1);
        }
        if (indent >= 0 && !flat && !a.empty()) newline(out, indent, level);
        out += ']';
        break;
      }
      case Type::object: {
        const Object& o = std::get<Object>(value_);
        out += '{';
        for (std::size_t i = 0; i < o.size(); ++i) {
          if (i > 0) out += ',';
          if (indent >= 0) newline(out, indent, level + 1);
          dump_string(out, o[i].first);
          out += indent >= 0 ? ": " : ":";
          o[i].second.dump_to(out, indent, level + 1);
        }
        if (indent >= 0 && !o.empty()) newline(out, indent, level);
        out += '}';
        break;
      }
    }
  }

  std::variant<std::nullptr_t, bool, double, std::string, Array, Object> value_{nullptr};
  std::shared_ptr<const std::string> source_;
  int line_ = 0;
  int column_ = 0;
};

namespace detail {

/// @brief Index of the first member (in document order) whose key an earlier member already
/// has, or -1: O(n log n) by sorting the member indices by key (a scan per member would be
/// quadratic in the number of members).
inline long first_duplicate_key(const Json::Object& members) {
  if (members.size() < 2) return -1;
  if (members.size() <= 8) {  // small objects: the scan is cheaper than the sort
    for (std::size_t i = 1; i < members.size(); ++i)
      for (std::size_t j = 0; j < i; ++j)
        if (members[j].first == members[i].first) return long(i);
    return -1;
  }
  std::vector<std::size_t> order(members.size());
  for (std::size_t i = 0; i < order.size(); ++i)
    order[i] = i;
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    const int c = members[a].first.compare(members[b].first);
    return c < 0 || (c == 0 && a < b);
  });
  long first = -1;
  for (std::size_t k = 1; k < order.size(); ++k)
    if (members[order[k]].first == members[order[k - 1]].first &&
        (first < 0 || long(order[k]) < first))
      first = long(order[k]);
  return first;
}

}  // namespace detail

/// @brief The recursive-descent parser behind parse_json (strict RFC 8259).
class JsonParser {
 public:
  /// Default deepest nesting of arrays and objects (ReadLimits::max_depth).
  static constexpr int max_depth = 512;

  /// @param text the document; @param source its name for messages and Json::source();
  /// @param limits nesting depth and number of values accepted (max_depth, max_values).
  JsonParser(std::string_view text, std::string source, const ReadLimits& limits = {})
      : text_(text),
        source_(std::make_shared<const std::string>(std::move(source))),
        limits_(limits) {}

  /// @brief Parses the whole document (one value, surrounded by optional whitespace).
  /// @throws JsonError on any syntax error.
  Json parse() {
    skip_ws();
    if (pos_ >= text_.size()) fail("empty document, expected a JSON value");
    Json v = parse_value(0);
    skip_ws();
    if (pos_ < text_.size()) fail("unexpected " + describe_here() + " after the JSON value");
    return v;
  }

 private:
  [[noreturn]] void fail(const std::string& problem) const { fail_at(pos_, problem); }
  [[noreturn]] void fail_at(std::size_t pos, const std::string& problem) const {
    int line = 1;
    std::size_t line_start = 0;
    for (std::size_t i = 0; i < pos && i < text_.size(); ++i)
      if (text_[i] == '\n') {
        ++line;
        line_start = i + 1;
      }
    throw JsonError(*source_, line, static_cast<int>(pos - line_start) + 1, problem);
  }

  std::string describe_here() const {
    if (pos_ >= text_.size()) return "end of input";
    const auto c = static_cast<unsigned char>(text_[pos_]);
    if (c >= 0x20 && c < 0x7f) return std::string("character '") + char(c) + "'";
    char buf[16];
    std::snprintf(buf, sizeof(buf), "byte 0x%02x", c);
    return buf;
  }

  void skip_ws() {
    while (pos_ < text_.size()) {
      const char c = text_[pos_];
      if (c == ' ' || c == '\t' || c == '\r') {
        ++pos_;
      } else if (c == '\n') {
        ++pos_;
        ++line_;
        line_start_ = pos_;
      } else {
        break;
      }
    }
  }

  Json positioned(Json v, std::size_t start, int line, std::size_t line_start) const {
    v.source_ = source_;
    v.line_ = line;
    v.column_ = static_cast<int>(start - line_start) + 1;
    return v;
  }

  bool consume_literal(std::string_view word) {
    if (text_.substr(pos_, word.size()) != word) return false;
    pos_ += word.size();
    return true;
  }

  Json parse_value(int depth) {
    const std::size_t start = pos_;
    const int line = line_;
    const std::size_t line_start = line_start_;
    if (pos_ >= text_.size()) fail("unexpected end of input, expected a JSON value");
    if (++values_ > limits_.max_values)
      fail("more than " + std::to_string(limits_.max_values) + " values (ReadLimits::max_values)");
    const char c = text_[pos_];
    Json v;
    if (c == '{') {
      v = parse_object(depth + 1);
    } else if (c == '[') {
      v = parse_array(depth + 1);
    } else if (c == '"') {
      v = Json(parse_string());
    } else if (c == '-' || (c >= '0' && c <= '9')) {
      v = Json(parse_number());
    } else if (consume_literal("true")) {
      v = Json(true);
    } else if (consume_literal("false")) {
      v = Json(false);
    } else if (consume_literal("null")) {
      v = Json();
    } else {
      fail("unexpected " + describe_here() + ", expected a JSON value");
    }
    return positioned(std::move(v), start, line, line_start);
  }

  Json parse_object(int depth) {
    if (depth > limits_.max_depth) fail("nesting deeper than " + std::to_string(limits_.max_depth));
    ++pos_;  // '{'
    Json::Object members;
    std::vector<std::size_t> key_positions;
    skip_ws();
    if (pos_ < text_.size() && text_[pos_] == '}') {
      ++pos_;
      return Json(std::move(members));
    }
    for (;;) {
      skip_ws();
      if (pos_ >= text_.size() || text_[pos_] != '"')
        fail("unexpected " + describe_here() + ", expected a member name in double quotes");
      const std::size_t key_pos = pos_;
      std::string key = parse_string();
      key_positions.push_back(key_pos);
      skip_ws();
      if (pos_ >= text_.size() || text_[pos_] != ':')
        fail("unexpected " + describe_here() + ", expected ':' after member name");
      ++pos_;
      skip_ws();
      Json value = parse_value(depth);
      members.emplace_back(std::move(key), std::move(value));
      skip_ws();
      if (pos_ < text_.size() && text_[pos_] == ',') {
        ++pos_;
        continue;
      }
      if (pos_ < text_.size() && text_[pos_] == '}') {
        ++pos_;
        const long dup = detail::first_duplicate_key(members);
        if (dup >= 0)
          fail_at(key_positions[std::size_t(dup)],
                  "duplicate key \"" + members[std::size_t(dup)].first + "\"");
        return Json(std::move(members));
      }
      fail("unexpected " + describe_here() + ", expected ',' or '}' in an object");
    }
  }

  Json parse_array(int depth) {
    if (depth > limits_.max_depth) fail("nesting deeper than " + std::to_string(limits_.max_depth));
    ++pos_;  // '['
    Json::Array items;
    skip_ws();
    if (pos_ < text_.size() && text_[pos_] == ']') {
      ++pos_;
      return Json(std::move(items));
    }
    for (;;) {
      skip_ws();
      items.push_back(parse_value(depth));
      skip_ws();
      if (pos_ < text_.size() && text_[pos_] == ',') {
        ++pos_;
        continue;
      }
      if (pos_ < text_.size() && text_[pos_] == ']') {
        ++pos_;
        return Json(std::move(items));
      }
      fail("unexpected " + describe_here() + ", expected ',' or ']' in an array");
    }
  }

  static void append_utf8(std::string& out, std::uint32_t cp) {
    if (cp < 0x80) {
      out += static_cast<char>(cp);
    } else if (cp < 0x800) {
      out += static_cast<char>(0xc0 | (cp >> 6));
      out += static_cast<char>(0x80 | (cp & 0x3f));
    } else if (cp < 0x10000) {
      out += static_cast<char>(0xe0 | (cp >> 12));
      out += static_cast<char>(0x80 | ((cp >> 6) & 0x3f));
      out += static_cast<char>(0x80 | (cp & 0x3f));
    } else {
      out += static_cast<char>(0xf0 | (cp >> 18));
      out += static_cast<char>(0x80 | ((cp >> 12) & 0x3f));
      out += static_cast<char>(0x80 | ((cp >> 6) & 0x3f));
      out += static_cast<char>(0x80 | (cp & 0x3f));
    }
  }

  std::uint32_t parse_hex4() {
    if (pos_ + 4 > text_.size()) fail("truncated \\u escape");
    std::uint32_t v = 0;
    for (int i = 0; i < 4; ++i) {
      const char c = text_[pos_];
      v <<= 4;
      if (c >= '0' && c <= '9') {
        v |= std::uint32_t(c - '0');
      } else if (c >= 'a' && c <= 'f') {
        v |= std::uint32_t(c - 'a' + 10);
      } else if (c >= 'A' && c <= 'F') {
        v |= std::uint32_t(c - 'A' + 10);
      } else {
        fail("invalid hex digit in \\u escape: " + describe_here());
      }
      ++pos_;
    }
    return v;
  }

  // Length of a well-formed UTF-8 sequence starting at pos_, or 0.
  std::size_t utf8_length() const {
    const auto b0 = static_cast<unsigned char>(text_[pos_]);
    std::size_t n = 0;
    std::uint32_t cp = 0;
    if (b0 >= 0xc2 && b0 <= 0xdf) {
      n = 2;
      cp = b0 & 0x1f;
    } else if (b0 >= 0xe0 && b0 <= 0xef) {
      n = 3;
      cp = b0 & 0x0f;
    } else if (b0 >= 0xf0 && b0 <= 0xf4) {
      n = 4;
      cp = b0 & 0x07;
    } else {
      return 0;
    }
    if (pos_ + n > text_.size()) return 0;
    for (std::size_t i = 1; i < n; ++i) {
      const auto b = static_cast<unsigned char>(text_[pos_ + i]);
      if ((b & 0xc0) != 0x80) return 0;
      cp = (cp << 6) | (b & 0x3f);
    }
    if ((n == 3 && cp < 0x800) || (n == 4 && (cp < 0x10000 || cp > 0x10ffff)) ||
        (cp >= 0xd800 && cp <= 0xdfff))
      return 0;
    return n;
  }

  std::string parse_string() {
    ++pos_;  // opening quote
    std::string out;
    for (;;) {
      if (pos_ >= text_.size()) fail("unterminated string");
      const auto c = static_cast<unsigned char>(text_[pos_]);
      if (c == '"') {
        ++pos_;
        return out;
      }
      if (c < 0x20) fail("control character (" + describe_here() + ") in a string");
      if (c == '\\') {
        ++pos_;
        if (pos_ >= text_.size()) fail("unterminated string");
        const char e = text_[pos_++];
        switch (e) {
          case '"':
            out += '"';
            break;
          case '\\':
            out += '\\';
            break;
          case '/':
            out += '/';
            break;
          case 'b':
            out += '\b';
            break;
          case 'f':
            out += '\f';
            break;
          case 'n':
            out += '\n';
            break;
          case 'r':
            out += '\r';
            break;
          case 't':
            out += '\t';
            break;
          case 'u': {
            std::uint32_t cp = parse_hex4();
            if (cp >= 0xdc00 && cp <= 0xdfff) fail("unpaired low surrogate in \\u escape");
            if (cp >= 0xd800 && cp <= 0xdbff) {
              if (!consume_literal("\\u")) fail("unpaired high surrogate in \\u escape");
              const std::uint32_t lo = parse_hex4();
              if (lo < 0xdc00 || lo > 0xdfff) fail("invalid low surrogate in \\u escape");
              cp = 0x10000 + ((cp - 0xd800) << 10) + (lo - 0xdc00);
            }
            append_utf8(out, cp);
            break;
          }
          default:
            fail_at(pos_ - 2, std::string("invalid escape sequence '\\") + e + "' in a string");
        }
        continue;
      }
      if (c < 0x80) {
        out += static_cast<char>(c);
        ++pos_;
        continue;
      }
      const std::size_t n = utf8_length();
      if (n == 0) fail("invalid UTF-8 (" + describe_here() + ") in a string");
      out.append(text_.substr(pos_, n));
      pos_ += n;
    }
  }

  double parse_number() {
    const std::size_t start = pos_;
    auto digit = [&](std::size_t p) {
      return p < text_.size() && text_[p] >= '0' && text_[p] <= '9';
    };
    if (text_[pos_] == '-') ++pos_;
    if (!digit(pos_)) fail("invalid number: expected a digit");
    if (text_[pos_] == '0') {
      ++pos_;
      if (digit(pos_)) fail("invalid number: leading zero");
    } else {
      while (digit(pos_))
        ++pos_;
    }
    if (pos_ < text_.size() && text_[pos_] == '.') {
      ++pos_;
      if (!digit(pos_)) fail("invalid number: expected a digit after '.'");
      while (digit(pos_))
        ++pos_;
    }
    if (pos_ < text_.size() && (text_[pos_] == 'e' || text_[pos_] == 'E')) {
      ++pos_;
      if (pos_ < text_.size() && (text_[pos_] == '+' || text_[pos_] == '-')) ++pos_;
      if (!digit(pos_)) fail("invalid number: expected a digit in the exponent");
      while (digit(pos_))
        ++pos_;
    }
    const std::string_view token = text_.substr(start, pos_ - start);
    double d = 0;
    const detail::DecimalParse r = detail::parse_decimal(token, d);
    if (r == detail::DecimalParse::overflow)
      fail_at(start, "number out of range: " + std::string(token));
    if (r == detail::DecimalParse::invalid) fail_at(start, "invalid number: " + std::string(token));
    return d;  // underflow to a subnormal or zero is harmless
  }

  std::string_view text_;
  std::shared_ptr<const std::string> source_;
  ReadLimits limits_;
  std::uint64_t values_ = 0;
  std::size_t pos_ = 0;
  int line_ = 1;
  std::size_t line_start_ = 0;
};

/// @brief Parses a JSON document.
/// @param text the document (UTF-8).
/// @param source a name for messages, e.g. the file it came from.
/// @param limits nesting depth, number of values and (for read_json) file size accepted.
/// @throws JsonError naming source, line, column and the problem.
inline Json parse_json(std::string_view text, const std::string& source = "<string>",
                       const ReadLimits& limits = {}) {
  return JsonParser(text, source, limits).parse();
}

/// @brief Reads and parses a JSON file. @throws IoError / JsonError naming the file.
inline Json read_json(const std::string& path, const ReadLimits& limits = {}) {
  return parse_json(detail::read_file_text(path, limits.max_bytes), path, limits);
}

/// @brief Writes a JSON file (pretty with `indent` spaces, compact if indent < 0), ending
/// with a newline. @throws IoError if the file cannot be written; std::invalid_argument
/// for non-finite numbers.
inline void write_json(const std::string& path, const Json& value, int indent = 2) {
  const std::string text = value.dump(indent) + "\n";
  detail::write_file_bytes(path, text.data(), text.size());
}

/// @brief A matrix as JSON: an array of rows (`[[r0...], [r1...], ...]`), or a flat array
/// for a compile-time column vector (e.g. `Eigen::Vector3d`). A 3 x N point matrix becomes
/// three rows x, y, z, also when N happens to be 1 or 0.
/// @throws std::invalid_argument for non-finite entries.
template <class Derived>
Json matrix_to_json(const Eigen::MatrixBase<Derived>& m) {
  Json::Array rows;
  if constexpr (Derived::ColsAtCompileTime == 1) {
    rows.reserve(static_cast<std::size_t>(m.rows()));
    for (Index r = 0; r < m.rows(); ++r)
      rows.emplace_back(static_cast<double>(m(r, 0)));
    return Json(std::move(rows));
  }
  rows.reserve(static_cast<std::size_t>(m.rows()));
  for (Index r = 0; r < m.rows(); ++r) {
    Json::Array row;
    row.reserve(static_cast<std::size_t>(m.cols()));
    for (Index c = 0; c < m.cols(); ++c)
      row.emplace_back(static_cast<double>(m(r, c)));
    rows.emplace_back(std::move(row));
  }
  return Json(std::move(rows));
}

/// @brief Reads a matrix written by matrix_to_json (array of equally long rows of numbers,
/// or a flat array of numbers read as a column vector).
/// @param expected_rows, expected_cols required shape (-1: any).
/// @throws JsonError at the offending value for a wrong type or shape.
template <class Scalar>
Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic> json_to_matrix(const Json& j,
                                                                     Index expected_rows = -1,
                                                                     Index expected_cols = -1) {
  const Json::Array& a = j.as_array();
  Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic> m;
  const bool flat = !a.empty() && !a.front().is_array();
  if (flat) {
    m.resize(static_cast<Index>(a.size()), 1);
    for (std::size_t i = 0; i < a.size(); ++i)
      m(static_cast<Index>(i), 0) = static_cast<Scalar>(a[i].as_number());
  } else {
    const Index rows = static_cast<Index>(a.size());
    const Index cols = rows > 0 ? static_cast<Index>(a.front().size()) : 0;
    m.resize(rows, cols);
    for (Index r = 0; r < rows; ++r) {
      const Json::Array& row = a[static_cast<std::size_t>(r)].as_array();
      if (static_cast<Index>(row.size()) != cols)
        throw a[static_cast<std::size_t>(r)].error("matrix row " + std::to_string(r) + " has " +
                                                   std::to_string(row.size()) +
                                                   " entries, expected " + std::to_string(cols));
      for (Index c = 0; c < cols; ++c)
        m(r, c) = static_cast<Scalar>(row[static_cast<std::size_t>(c)].as_number());
    }
  }
  if ((expected_rows >= 0 && m.rows() != expected_rows) ||
      (expected_cols >= 0 && m.cols() != expected_cols))
    throw j.error("expected a " +
                  (expected_rows < 0 ? std::string("N") : std::to_string(expected_rows)) + " x " +
                  (expected_cols < 0 ? std::string("N") : std::to_string(expected_cols)) +
                  " matrix, got " + std::to_string(m.rows()) + " x " + std::to_string(m.cols()));
  return m;
}

}  // namespace io
}  // namespace abcm
