// tentacles tune: NLopt over a0, a1, a2, dc and Lc on a training set, reported on a test set.
#include <iostream>
#include <memory>

#include "commands.hpp"
#include "study_compare.hpp"
#include "study_tune.hpp"
#include "tentacles/error.hpp"
#include "tentacles/scenario_reader.hpp"

namespace tentacles::cli {

Subcommand add_tune(CLI::App& app) {
  struct Options {
    std::string params{"a0,a1,a2,dc,Lc"}, bounds, train, test, out{"results/tune"};
    studies::TuneOptions tune;
    SimOptions sim;
  };
  auto o = std::make_shared<Options>();
  CLI::App* cmd = app.add_subcommand("tune", "Tune planner weights and parameters offline (NLopt)");
  cmd->add_option("--params", o->params,
                  "comma-separated: a0, a1, a2, dc, Lc; or a params file (.json, e.g. a "
                  "best_params.json): all five tuned from its values, its sections applied to "
                  "every scenario")
      ->capture_default_str();
  cmd->add_option("--bounds", o->bounds,
                  "name=lower:upper,... (defaults: weights [0,1], dc [0.7,1.5], Lc [0.5,1.5])");
  cmd->add_option("--algorithm", o->tune.algorithm,
                  "NLopt algorithm, or GLOBAL+LOCAL (e.g. GN_DIRECT_L+LN_BOBYQA)")
      ->capture_default_str();
  cmd->add_option("--budget", o->tune.budget, "objective evaluations")->capture_default_str();
  cmd->add_option("--train", o->train, "training scenarios: a folder or a comma-separated list")
      ->required();
  cmd->add_option("--test", o->test, "test scenarios: a folder or a comma-separated list")
      ->required();
  cmd->add_option("--jobs", o->tune.jobs, "scenario runs in parallel inside an evaluation")
      ->capture_default_str();
  add_mpi_flag(*cmd);
  cmd->add_option("--out", o->out, "output folder")->capture_default_str();
  cmd->add_flag("--resume", o->tune.resume, "continue from DIR/log.csv");
  add_sim_options(*cmd, o->sim);
  cmd->get_option("--seed")->description("seed of the optimiser (and of LIDAR noise)");
  return {cmd, [o] {
            SimConfig base = make_config(o->sim);
            apply_cli_overrides(o->sim, base);
            o->tune.seed = o->sim.seed;
            ScenarioLoad load = o->sim.data_root;
            std::string names = o->params;
            const bool file = names.size() > 5 && names.substr(names.size() - 5) == ".json";
            if (file) {
              read_params_file(names, load);
              names = "a0,a1,a2,dc,Lc";
            }
            auto problem = studies::make_problem(names, o->bounds);
            if (file) studies::start_from(load.params, load.params_file, problem);
            std::cout << studies::run_tuning(problem, studies::scenario_list(o->train),
                                             studies::scenario_list(o->test), base, o->tune, load,
                                             o->out);
            return 0;
          }};
}

}  // namespace tentacles::cli
