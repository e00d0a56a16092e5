// SPDX-License-Identifier: BSD-3-Clause
/// @file args.hpp
/// @brief The option parser shared by the subcommands of the `abcm` tool.
///
/// A subcommand declares its options, then parses its arguments in order:
/// @code
///   abcm::cli::ArgParser p("abcm sim", kUsage);
///   p.value("--frames", frames).value("--out", out).flag("--no-noise", noise, false);
///   if (!p.parse(args)) return 0;  // --help: the usage was printed
/// @endcode
/// `--help` (or `-h`) prints the usage to stdout. An unknown option, a missing value or a
/// malformed number throws UsageError naming the option; main() prints it and exits with 2.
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

/// @brief The options of one subcommand, declared once and parsed in order.
class ArgParser {
 public:
  /// Called with the value of an option.
  using Handler = std::function<void(const std::string& value)>;

  /// @param command the command for messages, e.g. `abcm sim`.
  /// @param usage the text `--help` prints.
  ArgParser(std::string command, std::string usage)
      : command_(std::move(command)), usage_(std::move(usage)) {}

  /// @brief `name VALUE`, stored in `target`: a std::string as given, a number checked with
  /// parse_number(), a std::vector<double> with parse_number_list().
  template <class T, class = std::enable_if_t<!std::is_invocable_v<T&, const std::string&>>>
  ArgParser& value(const std::string& name, T& target) {
    return value(name, [&target, name](const std::string& text) {
      if constexpr (std::is_same_v<T, std::string>)
        target = text;
      else if constexpr (std::is_same_v<T, std::vector<double>>)
        target = parse_number_list(name, text);
      else
        target = parse_number<T>(name, text);
    });
  }

  /// `name VALUE`, handed to `handler` (which may throw for a bad value).
  ArgParser& value(const std::string& name, Handler handler) {
    options_.push_back({name, true, std::move(handler)});
    return *this;
  }

  /// `name` without a value: sets `target` to `set`.
  template <class T>
  ArgParser& flag(const std::string& name, T& target, T set) {
    options_.push_back({name, false, [&target, set](const std::string&) { target = set; }});
    return *this;
  }

  /// Collects the arguments that do not start with `-` (otherwise they are an error).
  ArgParser& positional(std::vector<std::string>& out) {
    positional_ = &out;
    return *this;
  }

  /// @brief Applies the arguments in order.
  /// @return false if `--help` or `-h` came first (the usage is then printed to stdout).
  /// @throws UsageError for an unknown option or a missing or malformed value.
  bool parse(const std::vector<std::string>& args) {
    for (std::size_t i = 0; i < args.size(); ++i) {
      const std::string& a = args[i];
      if (a == "--help" || a == "-h") {
        std::fputs(usage_.c_str(), stdout);
        return false;
      }
      const Option* o = find(a);
      if (o && o->takes_value) {
        if (i + 1 >= args.size()) throw UsageError(a + " needs a value");
        o->apply(args[++i]);
      } else if (o) {
        o->apply(std::string());
      } else if (positional_ && !a.empty() && a[0] != '-') {
        positional_->push_back(a);
        continue;
      } else {
        throw UsageError("unknown option '" + a + "' (see " + command_ + " --help)");
      }
      given_.push_back(a);
    }
    return true;
  }

  /// Whether the option `name` was on the command line.
  bool given(const std::string& name) const {
    for (const auto& g : given_)
      if (g == name) return true;
    return false;
  }

 private:
  struct Option {
    std::string name;
    bool takes_value;
    Handler apply;
  };

  const Option* find(const std::string& name) const {
    for (const auto& o : options_)
      if (o.name == name) return &o;
    return nullptr;
  }

  std::string command_, usage_;
  std::vector<Option> options_;
  std::vector<std::string>* positional_ = nullptr;
  std::vector<std::string> given_;
};

}  // namespace abcm::cli
