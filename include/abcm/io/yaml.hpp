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

namespace abcm {
namespace io {

/// @brief The parser behind parse_yaml (see the file comment for the supported subset).
class YamlParser {
 public:
  /// @param text the document; @param source its name for messages.
  YamlParser(std::string_view text, std::string source)
      : source_(std::make_shared<const std::string>(std::move(source))) {
    split_lines(text);
  }

  /// @brief Parses the document. @throws JsonError naming source, line, column and problem.
  Json parse() {
    if (lines_.empty()) return Json();
    Json v = parse_block(lines_[0].indent);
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
    int indent;           // leading spaces
    std::string content;  // without indentation and comment, right-trimmed
  };

  [[noreturn]] void fail(int line, int column, const std::string& problem) const {
    throw JsonError(*source_, line, column, problem);
  }

  Json at(Json v, int line, int column) const {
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
      lines_.push_back(Line{number, indent, content});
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

  static bool is_seq_item(const std::string& c) { return c == "-" || c.rfind("- ", 0) == 0; }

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

  Json parse_block(int indent) {
    const Line& l = lines_[cur_];
    if (l.indent != indent) fail(l.number, l.indent + 1, "unexpected indentation");
    return is_seq_item(l.content) ? parse_sequence(indent) : parse_mapping(indent);
  }

  // The value after "key:" or "-" when nothing follows on the line: a nested block, a
  // sequence at the parent's indentation (only after a key), or null.
  Json nested_value(int parent_indent, bool after_key, int line, int column) {
    if (cur_ < lines_.size()) {
      const Line& n = lines_[cur_];
      if (n.indent > parent_indent) return parse_block(n.indent);
      if (after_key && n.indent == parent_indent && is_seq_item(n.content))
        return parse_sequence(n.indent);
    }
    return at(Json(), line, column);
  }

  Json parse_sequence(int indent) {
    const int line0 = lines_[cur_].number;
    Json::Array items;
    while (cur_ < lines_.size() && lines_[cur_].indent == indent &&
           is_seq_item(lines_[cur_].content)) {
      Line& l = lines_[cur_];
      const std::string rest = l.content.size() > 1 ? l.content.substr(2) : std::string();
      std::size_t skip = 0;
      while (skip < rest.size() && rest[skip] == ' ')
        ++skip;
      const int col = indent + 3 + int(skip);
      const std::string item = rest.substr(skip);
      if (item.empty()) {
        ++cur_;
        items.push_back(nested_value(indent, false, l.number, indent + 1));
      } else if (key_colon(item) != std::string_view::npos && !is_seq_item(item)) {
        // "- key: value": a mapping whose keys are indented like this first key.
        l.indent = col - 1;
        l.content = item;
        items.push_back(parse_mapping(col - 1));
      } else if (is_seq_item(item)) {
        l.indent = col - 1;
        l.content = item;
        items.push_back(parse_sequence(col - 1));
      } else {
        ++cur_;
        items.push_back(parse_inline(item, l.number, col));
      }
    }
    if (cur_ < lines_.size() && lines_[cur_].indent > indent)
      fail(lines_[cur_].number, lines_[cur_].indent + 1, "unexpected indentation in a sequence");
    return at(Json(std::move(items)), line0, indent + 1);
  }

  Json parse_mapping(int indent) {
    const int line0 = lines_[cur_].number;
    Json::Object members;
    while (cur_ < lines_.size() && lines_[cur_].indent == indent) {
      const Line& l = lines_[cur_];
      if (is_seq_item(l.content))
        fail(l.number, indent + 1, "a sequence item where a mapping key was expected");
      const std::size_t colon = key_colon(l.content);
      if (colon == std::string_view::npos) fail(l.number, indent + 1, "expected 'key: value'");
      std::string key_text = l.content.substr(0, colon);
      while (!key_text.empty() && key_text.back() == ' ')
        key_text.pop_back();
      const Json key = parse_inline(key_text, l.number, indent + 1);
      if (!key.is_string() && !key.is_number() && !key.is_bool())
        fail(l.number, indent + 1, "mapping keys must be scalars");
      const std::string name = key.is_string() ? key.as_string() : key_text;
      for (const auto& m : members)
        if (m.first == name) fail(l.number, indent + 1, "duplicate key \"" + name + "\"");
      std::size_t v = colon + 1;
      while (v < l.content.size() && l.content[v] == ' ')
        ++v;
      const int line = l.number;
      const int col = indent + 1 + int(v);
      const std::string value = l.content.substr(v);
      ++cur_;
      if (value.empty()) {
        members.emplace_back(name, nested_value(indent, true, line, col));
      } else {
        members.emplace_back(name, parse_inline(value, line, col));
        if (cur_ < lines_.size() && lines_[cur_].indent > indent)
          fail(lines_[cur_].number, lines_[cur_].indent + 1,
               "unexpected indentation (multi-line plain scalars are not supported)");
      }
    }
    if (cur_ < lines_.size() && lines_[cur_].indent > indent)
      fail(lines_[cur_].number, lines_[cur_].indent + 1, "unexpected indentation in a mapping");
    return at(Json(std::move(members)), line0, indent + 1);
  }

  // A scalar or a one-line flow collection that must use all of s.
  Json parse_inline(const std::string& s, int line, int col) {
    std::size_t pos = 0;
    Json v = parse_flow_value(s, pos, line, col, 0, false);
    while (pos < s.size() && s[pos] == ' ')
      ++pos;
    if (pos < s.size()) fail(line, col + int(pos), "unexpected text after the value");
    return v;
  }

  Json parse_flow_value(const std::string& s, std::size_t& pos, int line, int col, int depth,
                        bool in_flow) {
    if (depth > 256) fail(line, col + int(pos), "nesting too deep");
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
      const char close = c == '[' ? ']' : '}';
      ++pos;
      Json::Array items;
      Json::Object members;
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
          const int kc = col + int(pos);
          Json key = parse_flow_value(s, pos, line, col, depth + 1, true);
          while (pos < s.size() && s[pos] == ' ')
            ++pos;
          if (pos >= s.size() || s[pos] != ':')
            fail(line, col + int(pos), "expected ':' in a flow mapping");
          ++pos;
          Json value = parse_flow_value(s, pos, line, col, depth + 1, true);
          const std::string name = key.is_string() ? key.as_string() : key.dump();
          for (const auto& m : members)
            if (m.first == name) fail(line, kc, "duplicate key \"" + name + "\"");
          members.emplace_back(name, std::move(value));
        }
        skip_to_next();
        if (s[pos] == ',') {
          ++pos;
        } else if (s[pos] != close) {
          fail(line, col + int(pos), std::string("expected ',' or '") + close + "'");
        }
      }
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

  std::string parse_quoted(const std::string& s, std::size_t& pos, int line, int col) {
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
            out += parse_json("\"\\u" + s.substr(pos, 4) + "\"", *source_).as_string();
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

  static Json typed(const std::string& t) {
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
      const std::string_view text(t);
      double v = 0;
      if (detail::parse_decimal(text, v) == detail::DecimalParse::ok ||
          (text.back() == '.' &&  // "1."
           detail::parse_decimal(text.substr(0, text.size() - 1), v) == detail::DecimalParse::ok))
        return Json(v);
    }
    return Json(t);
  }

  std::shared_ptr<const std::string> source_;
  std::vector<Line> lines_;
  std::size_t cur_ = 0;
};

/// @brief Parses a YAML document of the supported subset (see yaml.hpp) into a Json value.
/// @param source a name for messages, e.g. the file it came from.
/// @throws JsonError naming source, line, column and the problem (also for unsupported features).
inline Json parse_yaml(std::string_view text, const std::string& source = "<yaml>") {
  return YamlParser(text, source).parse();
}

/// @brief Reads a YAML file of the supported subset. @throws IoError / JsonError naming the file.
inline Json read_yaml(const std::string& path) {
  return parse_yaml(detail::read_file_text(path), path);
}

}  // namespace io
}  // namespace abcm
