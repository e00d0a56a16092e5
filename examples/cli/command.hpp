// SPDX-License-Identifier: BSD-3-Clause
/// @file command.hpp
/// @brief Subcommand registry of the `abcm` command-line tool.
///
/// Every `cmd_<name>.cpp` in this folder defines one subcommand and registers
/// it with a static `abcm::cli::Registration`, so adding a subcommand never
/// touches another file.
#pragma once

#include <functional>
#include <map>
#include <string>
#include <vector>

namespace abcm::cli {

/// A subcommand: receives the arguments after its name, returns the exit code.
using CommandFn = std::function<int(const std::vector<std::string>& args)>;

/// One registered subcommand.
struct Command {
  std::string summary;  ///< One line for `abcm --help`.
  CommandFn run;        ///< Entry point.
};

/// The table of subcommands, ordered by name.
inline std::map<std::string, Command>& commands() {
  static std::map<std::string, Command> table;
  return table;
}

/// Registers a subcommand at static-initialisation time.
struct Registration {
  Registration(const std::string& name, std::string summary, CommandFn run) {
    commands()[name] = Command{std::move(summary), std::move(run)};
  }
};

}  // namespace abcm::cli
