// The `tentacles` command line as a library: the executable (main.cpp) and the Python module's
// compare() and tune() parse and run the same subcommands, so that both write the same files.
#pragma once

#include <CLI/CLI.hpp>
#include <string>
#include <vector>

#include "commands.hpp"

namespace tentacles::cli {

struct CommandLine {
  CommandLine();  // registers every subcommand
  CLI::App app;
  std::vector<Subcommand> commands;

  // Runs the subcommand parsed: its exit code; bad input throws InputError.
  int run() const;
};

// Parses and runs `args` (the subcommand and its options, no program name) in-process. Bad
// arguments and bad input throw InputError with the message the executable prints.
int run_command(const std::vector<std::string>& args);

}  // namespace tentacles::cli
