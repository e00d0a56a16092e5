// SPDX-License-Identifier: BSD-3-Clause
/// @file options.cpp
/// @brief The CLI11 side of abcm::cli::Options (args.hpp): the one place besides main.cpp that
/// compiles CLI11's header, so that the subcommands' files do not.
#include <CLI/CLI.hpp>
#include <string>
#include <utility>
#include <vector>

#include "args.hpp"

namespace abcm::cli {

Options& Options::positional(const std::string& name, std::vector<std::string>& out,
                             const std::string& help) {
  app_->add_option(name, out, help);
  return *this;
}

bool Options::given(const std::string& name) const {
  return app_->count(name) > 0;
}

Options& Options::group(const std::string& name, const std::string& group) {
  app_->get_option(name)->group(group);
  return *this;
}

Options& Options::shown_default(const std::string& name, const std::string& text) {
  app_->get_option(name)->default_str(text);
  return *this;
}

Options& Options::footer(const std::string& text) {
  app_->footer(text);
  return *this;
}

Options& Options::pass_unknown_to_main() {
  app_->fallthrough();
  return *this;
}

std::string Options::help(const std::string& prefix) const {
  return app_->help(prefix);
}

void Options::add(const std::string& name, Handler handler, const std::string& help,
                  const std::string& type, const std::string& shown) {
  CLI::Option* o = app_->add_option_function<std::string>(name, std::move(handler), help);
  o->type_name(type);
  if (!shown.empty()) o->default_str(shown);
}

void Options::add_flag(const std::string& name, std::function<void()> set,
                       const std::string& help) {
  app_->add_flag_callback(name, std::move(set), help);
}

}  // namespace abcm::cli
