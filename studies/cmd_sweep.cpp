// tentacles sweep: the objective on a 1-D or 2-D grid of parameters.
#include <iostream>
#include <memory>

#include "commands.hpp"
#include "study_compare.hpp"
#include "study_sweep.hpp"
#include "tentacles/base/error.hpp"

namespace tentacles::cli {

Subcommand add_sweep(CLI::App& app) {
  struct Options {
    std::string param, range, param2, range2, scenarios, suite, out{"results/sweep"};
    int jobs{2};
    bool no_plots{false};
    SimOptions sim;
  };
  auto o = std::make_shared<Options>();
  CLI::App* cmd = app.add_subcommand("sweep", "Sweep the objective over one or two parameters");
  cmd->add_option("--param", o->param, "a0, a1, a2, dc, Lc or speed")->required();
  cmd->add_option("--range", o->range, "LO:HI:N")->required();
  cmd->add_option("--param2", o->param2, "a second parameter (2-D sweep)");
  cmd->add_option("--range2", o->range2, "LO:HI:N of the second parameter");
  cmd->add_option("--scenarios", o->scenarios, "a folder, a .txt list or a comma-separated list");
  cmd->add_option("--suite", o->suite,
                  "a named suite instead: paper, tracks, roads, gates, commonroad");
  cmd->add_option("--jobs", o->jobs, "scenario runs in parallel")->capture_default_str();
  add_mpi_flag(*cmd);
  cmd->add_option("--out", o->out, "output folder")->capture_default_str();
  cmd->add_flag("--no-plots", o->no_plots, "skip the PNG");
  add_sim_options(*cmd, o->sim);
  add_params_option(*cmd, o->sim.params_file);
  return {
      cmd, [o] {
        std::vector<studies::SweepAxis> axes = {studies::parse_axis(o->param, o->range, "--range")};
        if (!o->param2.empty() || !o->range2.empty()) {
          if (o->param2.empty() || o->range2.empty())
            throw InputError("--param2 and --range2 go together");
          if (o->param2 == o->param)
            throw InputError("--param2 = '" + o->param2 + "' repeats --param");
          axes.push_back(studies::parse_axis(o->param2, o->range2, "--range2"));
        }
        if (o->jobs < 1 || o->jobs > 64)
          throw InputError("jobs = " + std::to_string(o->jobs) + " must be in [1, 64]");
        SimConfig base = make_config(o->sim);
        apply_cli_overrides(o->sim, base);
        std::cout << studies::run_sweep(axes, scenario_set(o->scenarios, o->suite, o->sim, o->out),
                                        base, scenario_load(o->sim), o->jobs, o->out, !o->no_plots);
        return 0;
      }};
}

}  // namespace tentacles::cli
