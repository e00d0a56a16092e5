// SPDX-License-Identifier: BSD-3-Clause
/// @file yaml.hpp
/// @brief A reader for the simple subset of YAML that annotation files use (e.g. the
/// CloPeMa `cloA*.yaml` garment annotations), into a Json value.
///
/// Supported: block mappings (`key: value`, nested by indentation), block
/// sequences (`- item`, also `- key: value` items and sequences at the same
/// indentation as their key), flow sequences and mappings on one line
/// (`[1, 2, [3]]`, `{a: 1}`), plain, single- and double-quoted scalars, comments,
/// and a leading `---`. Plain scalars are typed as in YAML 1.2's core schema: null
/// (`~`, `null`, empty), booleans (`true`, `false`), integers and floats (also
/// `.inf`, `.nan`), otherwise strings. Not supported (and reported as such):
/// anchors and aliases, tags, block scalars (`|`, `>`), multi-line flow
/// collections and plain scalars, several documents, tabs in indentation.
/// Values carry their line and column like parsed JSON, so `value.error(...)` works.
#pragma once

#include <charconv>
#include <cmath>
#include <cstdint>
#include <limits>
#include <memory>
#include <string>
#include <string_view>
#include <system_error>
#include <vector>

#include "detail/text.hpp"
#include "error.hpp"
#include "json.hpp"
#include "limits.hpp"

namespace abcm {
namespace io {

/// @brief The parser behind parse_yaml (see the file comment for the supported subset).
class YamlParser {
 public:
  /// @param text the document; @param source its name for messages;
  /// @param limits nesting depth and number of values accepted (max_depth, max_values).
  YamlParser(std::string_view text, std::string source, const ReadLimits& limits = {})
      : source_(std::make_shared<const std::string>(std::move(source))), limits_(limits) {
    split_lines(text);
  }

  /// @brief Parses the document. @throws JsonError naming source, line, column and problem.
  Json parse() {
    if (lines_.empty()) return Json();
    Json v = parse_block(lines_[0].indent, 1);
    if (cur_ < lines_.size()) {
      const Line& l = lines_[cur_];
      if (l.indent == lines_[0].indent && v.is_array())
        fail(l.number, l.indent + 1, "expected a sequence item ('- ...')");
      fail(l.number, l.indent + 1, "unexpected indentation");
    }
    return v;
  }

 private:
  struct Line {
    int number;           // 1-based
    int indent;           // leading spaces, then the column - 1 where the unparsed rest starts
    std::string content;  // without indentation and comment, right-trimmed
    std::size_t start;    // first unparsed byte of content (after "- " items of this line)
    std::string_view rest() const { return std::string_view(content).substr(start); }
  };

  [[noreturn]] void fail(int line, int column, const std::string& problem) const {
    throw JsonError(*source_, line, column, problem);
  }

  Json at(Json v, int line, int column) {
    if (++values_ > limits_.max_values)
      fail(line, column,
           "more than " + std::to_string(limits_.max_values) + " values (ReadLimits::max_values)");
    v.source_ = source_;
    v.line_ = line;
    v.column_ = column;
    return v;
  }

  void split_lines(std::string_view text) {
    int number = 0;
    std::size_t pos = 0;
    bool started = false;
    while (pos <= text.size()) {
      std::size_t end = text.find('\n', pos);
      if (end == std::string_view::npos) end = text.size();
      std::string_view raw = text.substr(pos, end - pos);
      pos = end + 1;
      ++number;
      if (!raw.empty() && raw.back() == '\r') raw.remove_suffix(1);
      int indent = 0;
      while (std::size_t(indent) < raw.size() && raw[std::size_t(indent)] == ' ')
        ++indent;
      std::string_view rest = raw.substr(std::size_t(indent));
      if (!rest.empty() && rest.front() == '\t') fail(number, indent + 1, "tab in indentation");
      for (const char c : rest)
        if ((static_cast<unsigned char>(c) < 0x20 && c != '\t') || c == 0x7f)
          fail(number, indent + 1, "control character in a YAML document (not a text file?)");
      const std::string content = strip_comment(rest);
      if (content.empty()) continue;
      if (content == "---" || content.rfind("--- ", 0) == 0) {
        if (started) fail(number, 1, "several YAML documents are not supported");
        if (content != "---") fail(number, 5, "content after '---' is not supported");
        started = true;
        continue;
      }
      if (content == "...") break;
      if (content[0] == '%') fail(number, indent + 1, "YAML directives are not supported");
      started = true;
      lines_.push_back(Line{number, indent, content, 0});
      if (end == text.size()) break;
    }
  }

  // Removes a comment ('#' at the start or after a space, outside quotes) and trailing spaces.
  static std::string strip_comment(std::string_view s) {
    char quote = 0;
    std::size_t end = s.size();
    for (std::size_t i = 0; i < s.size(); ++i) {
      const char c = s[i];
      if (quote) {
        if (c == quote) {
          if (quote == '\'' && i + 1 < s.size() && s[i + 1] == '\'') {
            ++i;
          } else {
            quote = 0;
          }
        } else if (quote == '"' && c == '\\') {
          ++i;
        }
      } else if ((c == '"' || c == '\'') &&
                 (i == 0 || s[i - 1] == ' ' || s[i - 1] == '[' || s[i - 1] == '{' ||
                  s[i - 1] == ',' || s[i - 1] == ':')) {
        quote = c;
      } else if (c == '#' && (i == 0 || s[i - 1] == ' ' || s[i - 1] == '\t')) {
        end = i;
        break;
      }
    }
    while (end > 0 && (s[end - 1] == ' ' || s[end - 1] == '\t'))
      --end;
    return std::string(s.substr(0, end));
  }

  static bool is_seq_item(std::string_view c) {
    return c == "-" || (c.size() >= 2 && c[0] == '-' && c[1] == ' ');
  }

  void check_depth(int depth, int line, int column) const {
    if (depth > limits_.max_depth)
      fail(line, column,
           "nesting deeper than " + std::to_string(limits_.max_depth) + " (ReadLimits::max_depth)");
  }

  // Position of the ':' ending a mapping key in s (outside quotes and brackets), or npos.
  static std::size_t key_colon(std::string_view s) {
    char quote = 0;
    int depth = 0;
    for (std::size_t i = 0; i < s.size(); ++i) {
      const char c = s[i];
      if (quote) {
        if (c == quote) quote = 0;
        if (quote == '"' && c == '\\') ++i;
        continue;
      }
      if ((c == '"' || c == '\'') && i == 0) {
        quote = c;
      } else if (c == '[' || c == '{') {
        if (i == 0) return std::string_view::npos;  // a flow value, not a key
        ++depth;
      } else if (c == ']' || c == '}') {
        --depth;
      } else if (c == ':' && depth == 0 && (i + 1 == s.size() || s[i + 1] == ' ')) {
        return i;
      }
    }
    return std::string_view::npos;
  }

  Json parse_block(int indent, int depth) {
    const Line& l = lines_[cur_];
    if (l.indent != indent) fail(l.number, l.indent + 1, "unexpected indentation");
    return is_seq_item(l.rest()) ? parse_sequence(indent, depth) : parse_mapping(indent, depth);
  }

  // The value after "key:" or "-" when nothing follows on the line: a nested block, a
  // sequence at the parent's indentation (only after a key), or null.
  Json nested_value(int parent_indent, bool after_key, int line, int column, int depth) {
    if (cur_ < lines_.size()) {
      const Line& n = lines_[cur_];
      if (n.indent > parent_indent) return parse_block(n.indent, depth);
      if (after_key && n.indent == parent_indent && is_seq_item(n.rest()))
        return parse_sequence(n.indent, depth);
    }
    return at(Json(), line, column);
  }

  Json parse_sequence(int indent, int depth) {
    const int line0 = lines_[cur_].number;
    check_depth(depth, line0, indent + 1);
    Json::Array items;
    while (cur_ < lines_.size() && lines_[cur_].indent == indent &&
           is_seq_item(lines_[cur_].rest())) {
      Line& l = lines_[cur_];
      // Skip "-" and the spaces after it without copying the rest of the line.
      std::size_t skip = 1;
      while (skip < l.rest().size() && l.rest()[skip] == ' ')
        ++skip;
      const int col = indent + 1 + int(skip);
      const std::string_view item = l.rest().substr(skip);
      if (item.empty()) {
        ++cur_;
        items.push_back(nested_value(indent, false, l.number, indent + 1, depth + 1));
      } else if (key_colon(item) != std::string_view::npos && !is_seq_item(item)) {
        // "- key: value": a mapping whose keys are indented like this first key.
        l.indent = col - 1;
        l.start += skip;
        items.push_back(parse_mapping(col - 1, depth + 1));
      } else if (is_seq_item(item)) {
        l.indent = col - 1;
        l.start += skip;
        items.push_back(parse_sequence(col - 1, depth + 1));
      } else {
        ++cur_;
        items.push_back(parse_inline(item, l.number, col, depth + 1));
      }
    }
    if (cur_ < lines_.size() && lines_[cur_].indent > indent)
      fail(lines_[cur_].number, lines_[cur_].indent + 1, "unexpected indentation in a sequence");
    return at(Json(std::move(items)), line0, indent + 1);
  }

  Json parse_mapping(int indent, int depth) {
    const int line0 = lines_[cur_].number;
    check_depth(depth, line0, indent + 1);
    Json::Object members;
    std::vector<int> key_lines;
    while (cur_ < lines_.size() && lines_[cur_].indent == indent) {
      const Line& l = lines_[cur_];
      const std::string_view content = l.rest();
      if (is_seq_item(content))
        fail(l.number, indent + 1, "a sequence item where a mapping key was expected");
      const std::size_t colon = key_colon(content);
      if (colon == std::string_view::npos) fail(l.number, indent + 1, "expected 'key: value'");
      std::string_view key_text = content.substr(0, colon);
      while (!key_text.empty() && key_text.back() == ' ')
        key_text.remove_suffix(1);
      members.emplace_back(key_name(parse_inline(key_text, l.number, indent + 1, depth + 1),
                                    key_text, l.number, indent + 1),
                           Json());
      key_lines.push_back(l.number);
      std::size_t v = colon + 1;
      while (v < content.size() && content[v] == ' ')
        ++v;
      const int line = l.number;
      const int col = indent + 1 + int(v);
      const std::string_view value = content.substr(v);
      ++cur_;
      if (value.empty()) {
        members.back().second = nested_value(indent, true, line, col, depth + 1);
      } else {
        members.back().second = parse_inline(value, line, col, depth + 1);
        if (cur_ < lines_.size() && lines_[cur_].indent > indent)
          fail(lines_[cur_].number, lines_[cur_].indent + 1,
               "unexpected indentation (multi-line plain scalars are not supported)");
      }
    }
    if (cur_ < lines_.size() && lines_[cur_].indent > indent)
      fail(lines_[cur_].number, lines_[cur_].indent + 1, "unexpected indentation in a mapping");
    const long dup = detail::first_duplicate_key(members);
    if (dup >= 0)
      fail(key_lines[std::size_t(dup)], indent + 1,
           "duplicate key \"" + members[std::size_t(dup)].first + "\"");
    return at(Json(std::move(members)), line0, indent + 1);
  }

  // The member name of a mapping key: a string as parsed, a number or boolean as written
  // (`.inf: 1` is the key ".inf"); null and collections are not keys.
  std::string key_name(const Json& key, std::string_view text, int line, int column) const {
    if (key.is_string()) return key.as_string();
    if (!key.is_number() && !key.is_bool()) fail(line, column, "mapping keys must be scalars");
    return std::string(text);
  }

  // A scalar or a one-line flow collection that must use all of s.
  Json parse_inline(std::string_view s, int line, int col, int depth) {
    std::size_t pos = 0;
    Json v = parse_flow_value(s, pos, line, col, depth, false);
    while (pos < s.size() && s[pos] == ' ')
      ++pos;
    if (pos < s.size()) fail(line, col + int(pos), "unexpected text after the value");
    return v;
  }

  Json parse_flow_value(std::string_view s, std::size_t& pos, int line, int col, int depth,
                        bool in_flow) {
    while (pos < s.size() && s[pos] == ' ')
      ++pos;
    const int c0 = col + int(pos);
    if (pos >= s.size()) return at(Json(), line, c0);
    const char c = s[pos];
    if (c == '&' || c == '*') fail(line, c0, "YAML anchors and aliases are not supported");
    if (c == '!') fail(line, c0, "YAML tags are not supported");
    if ((c == '|' || c == '>') && !in_flow)
      fail(line, c0, "YAML block scalars ('|', '>') are not supported");
    if (c == '[' || c == '{') {
      check_depth(depth, line, c0);
      const char close = c == '[' ? ']' : '}';
      ++pos;
      Json::Array items;
      Json::Object members;
      std::vector<int> key_columns;
      auto skip_to_next = [&] {  // the next item, ',' or the closing bracket on this line
        while (pos < s.size() && s[pos] == ' ')
          ++pos;
        if (pos >= s.size())
          fail(line, c0,
               std::string("unterminated flow ") + (c == '[' ? "sequence" : "mapping") +
                   " (multi-line flow collections are not supported)");
      };
      for (;;) {
        skip_to_next();
        if (s[pos] == close) {
          ++pos;
          break;
        }
        if (c == '[') {
          items.push_back(parse_flow_value(s, pos, line, col, depth + 1, true));
        } else {
          while (pos < s.size() && s[pos] == ' ')
            ++pos;
          const std::size_t key_start = pos;
          const int kc = col + int(pos);
          Json key = parse_flow_value(s, pos, line, col, depth + 1, true);
          std::string_view key_text = s.substr(key_start, pos - key_start);
          while (!key_text.empty() && key_text.back() == ' ')
            key_text.remove_suffix(1);
          std::string name = key_name(key, key_text, line, kc);
          while (pos < s.size() && s[pos] == ' ')
            ++pos;
          if (pos >= s.size() || s[pos] != ':')
            fail(line, col + int(pos), "expected ':' in a flow mapping");
          ++pos;
          Json value = parse_flow_value(s, pos, line, col, depth + 1, true);
          members.emplace_back(std::move(name), std::move(value));
          key_columns.push_back(kc);
        }
        skip_to_next();
        if (s[pos] == ',') {
          ++pos;
        } else if (s[pos] != close) {
          fail(line, col + int(pos), std::string("expected ',' or '") + close + "'");
        }
      }
      const long dup = detail::first_duplicate_key(members);
      if (dup >= 0)
        fail(line, key_columns[std::size_t(dup)],
             "duplicate key \"" + members[std::size_t(dup)].first + "\"");
      return c == '[' ? at(Json(std::move(items)), line, c0)
                      : at(Json(std::move(members)), line, c0);
    }
    if (c == '"' || c == '\'') return at(Json(parse_quoted(s, pos, line, col)), line, c0);
    // Plain scalar: up to the end, or (in flow) up to ',', ']', '}' or ": ".
    const std::size_t start = pos;
    while (pos < s.size()) {
      const char d = s[pos];
      if (in_flow && (d == ',' || d == ']' || d == '}' || d == '[' || d == '{')) break;
      if (in_flow && d == ':' && (pos + 1 == s.size() || s[pos + 1] == ' ' || s[pos + 1] == ','))
        break;
      ++pos;
    }
    std::size_t end = pos;
    while (end > start && s[end - 1] == ' ')
      --end;
    return at(typed(s.substr(start, end - start)), line, c0);
  }

  std::string parse_quoted(std::string_view s, std::size_t& pos, int line, int col) {
    const char q = s[pos++];
    std::string out;
    for (;;) {
      if (pos >= s.size())
        fail(line, col + int(pos),
             "unterminated quoted string (multi-line strings are not supported)");
      const char c = s[pos++];
      if (c == q) {
        if (q == '\'' && pos < s.size() && s[pos] == '\'') {
          out += '\'';
          ++pos;
          continue;
        }
        return out;
      }
      if (q == '"' && c == '\\') {
        if (pos >= s.size()) fail(line, col + int(pos), "unterminated escape");
        const char e = s[pos++];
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
          case 'n':
            out += '\n';
            break;
          case 't':
            out += '\t';
            break;
          case 'r':
            out += '\r';
            break;
          case '0':
            out += '\0';
            break;
          case ' ':
            out += ' ';
            break;
          case 'u': {
            // Reuse the JSON parser for the \uXXXX escape (and its validation).
            if (pos + 4 > s.size()) fail(line, col + int(pos), "truncated \\u escape");
            try {
              out +=
                  parse_json("\"\\u" + std::string(s.substr(pos, 4)) + "\"", *source_).as_string();
            } catch (const JsonError& e) {
              fail(line, col + int(pos) - 2, e.problem());
            }
            pos += 4;
            break;
          }
          default:
            fail(line, col + int(pos) - 2, std::string("unsupported escape '\\") + e + "'");
        }
        continue;
      }
      out += c;
    }
  }

  static Json typed(std::string_view t) {
    if (t.empty() || t == "~" || t == "null" || t == "Null" || t == "NULL") return Json();
    if (t == "true" || t == "True" || t == "TRUE") return Json(true);
    if (t == "false" || t == "False" || t == "FALSE") return Json(false);
    if (t == ".inf" || t == ".Inf" || t == ".INF" || t == "+.inf")
      return Json(std::numeric_limits<double>::infinity());
    if (t == "-.inf" || t == "-.Inf" || t == "-.INF")
      return Json(-std::numeric_limits<double>::infinity());
    if (t == ".nan" || t == ".NaN" || t == ".NAN")
      return Json(std::numeric_limits<double>::quiet_NaN());
    // [-+]? ( digits [. digits*]? | . digits ) ([eE][-+]?digits)?
    std::size_t i = 0;
    if (t[i] == '-' || t[i] == '+') ++i;
    std::size_t digits = 0;
    while (i < t.size() && t[i] >= '0' && t[i] <= '9')
      ++i, ++digits;
    if (i < t.size() && t[i] == '.') {
      ++i;
      while (i < t.size() && t[i] >= '0' && t[i] <= '9')
        ++i, ++digits;
    }
    bool number = digits > 0;
    if (number && i < t.size() && (t[i] == 'e' || t[i] == 'E')) {
      ++i;
      if (i < t.size() && (t[i] == '-' || t[i] == '+')) ++i;
      std::size_t exp = 0;
      while (i < t.size() && t[i] >= '0' && t[i] <= '9')
        ++i, ++exp;
      number = exp > 0;
    }
    if (number && i == t.size()) {
      const std::string_view text = t;
      double v = 0;
      if (detail::parse_decimal(text, v) == detail::DecimalParse::ok ||
          (text.back() == '.' &&  // "1."
           detail::parse_decimal(text.substr(0, text.size() - 1), v) == detail::DecimalParse::ok))
        return Json(v);
    }
    return Json(t);
  }

  std::shared_ptr<const std::string> source_;
  ReadLimits limits_;
  std::uint64_t values_ = 0;
  std::vector<Line> lines_;
  std::size_t cur_ = 0;
};

/// @brief Parses a YAML document of the supported subset (see yaml.hpp) into a Json value.
/// @param source a name for messages, e.g. the file it came from.
/// @param limits nesting depth, number of values and (for read_yaml) file size accepted.
/// @throws JsonError naming source, line, column and the problem (also for unsupported features).
inline Json parse_yaml(std::string_view text, const std::string& source = "<yaml>",
                       const ReadLimits& limits = {}) {
  return YamlParser(text, source, limits).parse();
}

/// @brief Reads a YAML file of the supported subset. @throws IoError / JsonError naming the file.
inline Json read_yaml(const std::string& path, const ReadLimits& limits = {}) {
  return parse_yaml(detail::read_file_text(path, limits.max_bytes), path, limits);
}

}  // namespace io
}  // namespace abcm
