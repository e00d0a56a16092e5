// SPDX-License-Identifier: BSD-3-Clause
/// @file main.cpp
/// @brief Entry point of the `abcm` tool: one CLI11 subcommand per registered command.
#include <exception>
#include <iostream>
#include <map>
#include <memory>

#include "args.hpp"
#include "command.hpp"
#include "settings_file.hpp"

int main(int argc, char** argv) {
  const auto& table = abcm::cli::commands();
  CLI::App app(
      "abcm: Active Boundary Component Models of garment openings: simulate, "
      "initialise, track, dress.",
      "abcm");
  app.get_formatter()->label("Usage", "usage");
  app.get_formatter()->column_width(32);
  app.footer("abcm <command> --help shows the options of one command.");
  app.require_subcommand(1);
  app.allow_extras();
  abcm::cli::declare_settings_file(app);  // abcm track --config-file FILE
  std::map<const CLI::App*, abcm::cli::RunFn> runs;
  for (const auto& [name, cmd] : table) {
    CLI::App* sub = app.add_subcommand(name, cmd.summary);
    sub->allow_extras();  // reported below as "unknown option", as before CLI11
    runs[sub] = cmd.setup(*sub);
  }
  if (argc < 2) {
    std::cerr << app.help();
    return 2;
  }
  const std::string name = argv[1];
  if (name == "--help" || name == "-h" || name == "help") {
    std::cout << app.help();
    return 0;
  }
  if (table.count(name) == 0) {
    std::cerr << "abcm: unknown command '" << name << "'\n" << app.help();
    return 2;
  }
  try {
    try {
      app.parse(argc, argv);
    } catch (const CLI::CallForHelp&) {  // the help of the chosen command
      std::cout << app.help();
      return 0;
    }
    const CLI::App* sub = app.get_subcommand(name);
    for (const auto& extra : {sub->remaining(), app.remaining()})
      if (!extra.empty())
        throw abcm::cli::UsageError(
            (extra.front().rfind("-", 0) == 0 ? "unknown option '" : "unexpected argument '") +
            extra.front() + "'");
    return runs.at(sub)();
  } catch (const CLI::ConfigError& e) {  // a bad --config-file
    std::cerr << "abcm " << name << ": " << abcm::cli::settings_file_message(e.what())
              << " (see abcm " << name << " --help)\n";
    return 2;
  } catch (const CLI::ParseError& e) {  // CLI11: a missing value, a missing config file, ...
    std::cerr << "abcm " << name << ": " << e.what() << " (see abcm " << name << " --help)\n";
    return 2;
  } catch (const abcm::cli::UsageError& e) {  // the command line is wrong
    std::cerr << "abcm " << name << ": " << e.what() << " (see abcm " << name << " --help)\n";
    return 2;
  } catch (const std::exception& e) {  // the data are: inputs, outputs, computation
    std::cerr << "abcm " << name << ": error: " << e.what() << "\n";
    return 1;
  }
}
