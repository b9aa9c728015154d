// The `tentacles` subcommands. Each registers its options on the app and returns how to run it.
#pragma once

#include <CLI/CLI.hpp>
#include <functional>

#include "tentacles/fan.hpp"

namespace tentacles::cli {

struct Subcommand {
  CLI::App* app;
  std::function<int()> run;
};

Subcommand add_fan(CLI::App& app);
Subcommand add_study(CLI::App& app);
Subcommand add_plan(CLI::App& app);

// One flag per fan parameter (e.g. --wheelbase, --lateral-accel-max), shared by every command
// that builds fans.
void add_fan_param_options(CLI::App& cmd, FanParams& p);

}  // namespace tentacles::cli
