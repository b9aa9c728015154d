// The `tentacles` subcommands. Each registers its options on the app and returns how to run it.
#pragma once

#include <CLI/CLI.hpp>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "tentacles/formats/scenario_reader.hpp"
#include "tentacles/planner/fan.hpp"
#include "tentacles/sim/simulation.hpp"

namespace tentacles::cli {

struct Subcommand {
  CLI::App* app;
  std::function<int()> run;
};

Subcommand add_fan(CLI::App& app);
Subcommand add_study(CLI::App& app);
Subcommand add_plan(CLI::App& app);
Subcommand add_simulate(CLI::App& app);
Subcommand add_generate(CLI::App& app);
Subcommand add_compare(CLI::App& app);
Subcommand add_tune(CLI::App& app);
Subcommand add_sweep(CLI::App& app);
Subcommand add_check_solution(CLI::App& app);
Subcommand add_ground_eval(CLI::App& app);

// The options every closed-loop command shares (simulate, compare, tune).
struct SimOptions {
  std::string family{"clothoid"}, engine{"fast"}, off_bin{"nearest"}, sensor, traffic, controller,
      data_root;
  std::string params_file;  // --params (simulate, compare, sweep)
  int threads{1};
  bool predict_moving{false};
  std::uint64_t seed{1};
};
void add_sim_options(CLI::App& cmd, SimOptions& o);
SimConfig make_config(const SimOptions& o);
// --params FILE: a params file applied on top of each scenario's own overrides.
void add_params_option(CLI::App& cmd, std::string& file);
// The data root and the params file, read and checked.
ScenarioLoad scenario_load(const SimOptions& o);
void apply_cli_overrides(const SimOptions& o, SimConfig& c);
// The scenario files of --scenarios or of --suite NAME (exactly one of the two is given); a
// generated suite is written under OUT/suite/.
std::vector<std::filesystem::path> scenario_set(const std::string& scenarios,
                                                const std::string& suite, const SimOptions& o,
                                                const std::string& out);

// One flag per fan parameter (e.g. --wheelbase, --lateral-accel-max), shared by every command
// that builds fans.
void add_fan_param_options(CLI::App& cmd, FanParams& p);

// --mpi on compare, tune and sweep: spread the runs over the ranks of mpirun.
void add_mpi_flag(CLI::App& cmd);
bool mpi_requested();

}  // namespace tentacles::cli
