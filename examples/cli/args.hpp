// SPDX-License-Identifier: BSD-3-Clause
/// @file args.hpp
/// @brief The options of the `abcm` tool's subcommands, declared on their CLI11 apps.
///
/// A subcommand declares its options with a one-line help each (main.cpp makes the CLI11
/// subcommand, `abcm <command> --help` lists them with their defaults):
/// @code
///   abcm::cli::Options p(app);
///   p.value("--frames", frames, "number of frames").flag("--no-noise", noise, false, "exact");
/// @endcode
/// Values are checked as parse_number() / parse_number_list() do; an unknown option, a missing
/// value or a malformed number ends the command with a message naming the option, exit code 2.
/// Only options.cpp and main.cpp include CLI11 (a heavy header): the subcommands see
/// CLI::App by name only.
#pragma once

#include <cctype>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <functional>
#include <stdexcept>
#include <string>
#include <system_error>
#include <type_traits>
#include <utility>
#include <vector>

namespace CLI {
class App;
}  // namespace CLI

namespace abcm::cli {

/// @brief A bad command line: unknown option, missing or malformed value (exit code 2).
class UsageError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

namespace detail {
/// The whole of `text` as a number of type T in `v`; what is wrong with it, or nullptr.
template <class T>
const char* to_number(const std::string& text, T& v) {
  static_assert(std::is_arithmetic_v<T> && !std::is_same_v<T, bool>, "a number type");
  if constexpr (std::is_integral_v<T>) {
    const auto r = std::from_chars(text.data(), text.data() + text.size(), v);
    if (r.ec == std::errc::result_out_of_range) return "is out of range";
    if (r.ec == std::errc() && r.ptr == text.data() + text.size()) return nullptr;
    return std::is_unsigned_v<T> ? "is not a non-negative integer" : "is not an integer";
  } else {
    const char* first = text.c_str();
    char* end = nullptr;
    errno = 0;
    const double d = std::strtod(first, &end);
    if (text.empty() || end != first + text.size() ||
        std::isspace(static_cast<unsigned char>(text.front())) || std::isnan(d))
      return "is not a number";
    if (!std::isfinite(d) || (errno == ERANGE && std::abs(d) >= 1))  // underflow to 0 is fine
      return "is out of range";
    v = T(d);
    return nullptr;
  }
}
}  // namespace detail

/// @brief The exit code of an error that ends a subcommand: 2 for a UsageError (the command
/// line is wrong), 1 for anything else (the data are: a missing, unreadable or malformed
/// input, a failed write, a failed computation).
inline int exit_code(const std::exception& e) {
  return dynamic_cast<const UsageError*>(&e) ? 2 : 1;
}

/// @brief Throws UsageError(message) unless `ok`: an option value out of range.
inline void require(bool ok, const std::string& message) {
  if (!ok) throw UsageError(message);
}

/// @brief Throws UsageError naming `option` and the allowed values unless `value` is one.
inline void require_one_of(const std::string& option, const std::string& value,
                           const std::vector<std::string>& allowed) {
  std::string list;
  for (const auto& a : allowed) {
    if (a == value) return;
    list += (list.empty() ? "" : ", ") + a;
  }
  throw UsageError(option + ": unknown value '" + value + "' (" + list + ")");
}

/// @brief The value `text` of option `name` as a number of type T: the whole text must be
/// an integer (integral T, in range; no sign for unsigned T) or a finite decimal number.
/// @throws UsageError naming the option and the text otherwise.
template <class T>
T parse_number(const std::string& name, const std::string& text) {
  T v{};
  if (const char* problem = detail::to_number(text, v))
    throw UsageError(name + ": '" + text + "' " + problem);
  return v;
}

/// @brief The value `text` of option `name` as a comma-separated list of numbers
/// (e.g. `fx,fy,cx,cy`). @throws UsageError naming the option for a malformed entry.
inline std::vector<double> parse_number_list(const std::string& name, const std::string& text) {
  std::vector<double> list;
  std::size_t pos = 0;
  for (;;) {
    const std::size_t comma = text.find(',', pos);
    double v = 0;
    if (detail::to_number(text.substr(pos, comma - pos), v))
      throw UsageError(name + ": '" + text + "' is not a comma-separated list of numbers");
    list.push_back(v);
    if (comma == std::string::npos) return list;
    pos = comma + 1;
  }
}

/// @brief Declares the options of one subcommand on its CLI11 app.
class Options {
 public:
  /// Called with the text of an option's value (may throw UsageError for a bad one).
  using Handler = std::function<void(const std::string& value)>;

  /// @param app the subcommand's CLI11 app (owned by main()'s app).
  explicit Options(CLI::App& app) : app_(&app) {}

  /// @brief `name VALUE`, stored in `target`: a std::string as given, a number checked with
  /// parse_number(), a std::vector<double> with parse_number_list(). `--help` shows `help`
  /// and the value `target` has now as the default.
  template <class T, class = std::enable_if_t<!std::is_invocable_v<T&, const std::string&>>>
  Options& value(const std::string& name, T& target, const std::string& help) {
    std::string shown;
    if constexpr (std::is_same_v<T, std::string>)
      shown = target;
    else if constexpr (std::is_arithmetic_v<T>)
      shown = format_number(target);
    add(
        name,
        [&target, name](const std::string& text) {
          if constexpr (std::is_same_v<T, std::string>)
            target = text;
          else if constexpr (std::is_same_v<T, std::vector<double>>)
            target = parse_number_list(name, text);
          else
            target = parse_number<T>(name, text);
        },
        help, type_name<T>(), shown);
    return *this;
  }

  /// `name VALUE`, handed to `handler`; `type` names the value in `--help` (e.g. `LIST`).
  Options& value(const std::string& name, Handler handler, const std::string& help,
                 const std::string& type = "TEXT") {
    add(name, std::move(handler), help, type, "");
    return *this;
  }

  /// `name` without a value: sets `target` to `set`.
  template <class T>
  Options& flag(const std::string& name, T& target, T set, const std::string& help) {
    add_flag(
        name, [&target, set] { target = set; }, help);
    return *this;
  }

  /// The arguments that are not options (`name` in `--help`), collected in order.
  Options& positional(const std::string& name, std::vector<std::string>& out,
                      const std::string& help);

  /// Whether the option `name` was given (on the command line or in a config file).
  bool given(const std::string& name) const;

  /// Puts the option `name` under the heading `group` in `--help`.
  Options& group(const std::string& name, const std::string& group);

  /// The default `--help` shows for the option `name` (empty: none).
  Options& shown_default(const std::string& name, const std::string& text);

  /// Text `--help` prints after the options.
  Options& footer(const std::string& text);

  /// Options the subcommand does not know go to the main app (CLI11's fallthrough), e.g.
  /// `--config-file` (settings_file.hpp).
  Options& pass_unknown_to_main();

  /// The subcommand's `--help`, its usage line starting with `prefix` (e.g. `abcm`).
  std::string help(const std::string& prefix) const;

  /// A number as `--help` shows a default (the shortest text that reads back the same).
  template <class T>
  static std::string format_number(T v) {
    if constexpr (std::is_integral_v<T>) {
      return std::to_string(v);
    } else {
      char buf[32];
      if (std::abs(double(v)) < 1e15 && double(v) == std::floor(double(v))) {
        std::snprintf(buf, sizeof(buf), "%.0f", double(v));  // 20, not 2e+01
        return buf;
      }
      for (int digits = 1; digits <= 17; ++digits) {
        std::snprintf(buf, sizeof(buf), "%.*g", digits, double(v));
        if (std::strtod(buf, nullptr) == double(v)) break;
      }
      return buf;
    }
  }

 private:
  template <class T>
  static std::string type_name() {
    if constexpr (std::is_same_v<T, std::string>)
      return "TEXT";
    else if constexpr (std::is_same_v<T, std::vector<double>>)
      return "LIST";
    else if constexpr (std::is_integral_v<T> && std::is_unsigned_v<T>)
      return "UINT";
    else if constexpr (std::is_integral_v<T>)
      return "INT";
    else
      return "NUMBER";
  }

  void add(const std::string& name, Handler handler, const std::string& help,
           const std::string& type, const std::string& shown);
  void add_flag(const std::string& name, std::function<void()> set, const std::string& help);

  CLI::App* app_;
};

}  // namespace abcm::cli
