// SPDX-License-Identifier: BSD-3-Clause
/// @file command.hpp
/// @brief Subcommand registry of the `abcm` command-line tool.
///
/// Every `cmd_<name>.cpp` in this folder defines one subcommand and registers
/// it with a static `abcm::cli::Registration`, so adding a subcommand never
/// touches another file. main() makes a CLI11 subcommand of each, lets the
/// command declare its options on it (args.hpp), parses the command line and
/// runs the command that was chosen.
#pragma once

#include <functional>
#include <map>
#include <string>

namespace CLI {
class App;
}  // namespace CLI

namespace abcm::cli {

/// What runs a subcommand once its options are parsed; returns the exit code.
using RunFn = std::function<int()>;

/// Declares a subcommand's options on its CLI11 app and returns what runs it. The variables
/// the options write to must live as long as the returned function (capture them in it).
using SetupFn = std::function<RunFn(CLI::App& app)>;

/// One registered subcommand.
struct Command {
  std::string summary;  ///< One line for `abcm --help`.
  SetupFn setup;        ///< Declares the options, returns the entry point.
};

/// The table of subcommands, ordered by name.
inline std::map<std::string, Command>& commands() {
  static std::map<std::string, Command> table;
  return table;
}

/// Registers a subcommand at static-initialisation time.
struct Registration {
  /// Adds the subcommand `name` to commands().
  Registration(const std::string& name, std::string summary, SetupFn setup) {
    commands()[name] = Command{std::move(summary), std::move(setup)};
  }
};

}  // namespace abcm::cli
