// SPDX-License-Identifier: BSD-3-Clause
/// @file main.cpp
/// @brief Entry point of the `abcm` tool: dispatches to the registered subcommands.
#include <exception>
#include <iostream>

#include "args.hpp"
#include "command.hpp"

int main(int argc, char** argv) {
  const auto& table = abcm::cli::commands();
  auto usage = [&](std::ostream& os) {
    os << "usage: abcm <command> [options]\n\ncommands:\n";
    for (const auto& [name, cmd] : table)
      os << "  " << name << "  " << cmd.summary << "\n";
    os << "\nabcm <command> --help shows the options of one command.\n";
  };
  if (argc < 2) {
    usage(std::cerr);
    return 2;
  }
  const std::string name = argv[1];
  if (name == "--help" || name == "-h" || name == "help") {
    usage(std::cout);
    return 0;
  }
  const auto it = table.find(name);
  if (it == table.end()) {
    std::cerr << "abcm: unknown command '" << name << "'\n";
    usage(std::cerr);
    return 2;
  }
  try {
    return it->second.run(std::vector<std::string>(argv + 2, argv + argc));
  } catch (const abcm::cli::UsageError& e) {  // the command line is wrong
    std::cerr << "abcm " << name << ": " << e.what() << " (see abcm " << name << " --help)\n";
    return 2;
  } catch (const std::exception& e) {  // the data are: inputs, outputs, computation
    std::cerr << "abcm " << name << ": error: " << e.what() << "\n";
    return 1;
  }
}
