// tentacles tune: NLopt over a0, a1, a2, dc and Lc on a training set, reported on a test set.
#include <filesystem>
#include <iostream>
#include <memory>
#include <utility>
#include <vector>

#include "commands.hpp"
#include "study_compare.hpp"
#include "study_tune.hpp"
#include "study_tune_families.hpp"
#include "tentacles/base/error.hpp"
#include "tentacles/formats/scenario_reader.hpp"
#include "tentacles/sim/agents.hpp"

namespace tentacles::cli {

namespace {

using Paths = std::vector<std::filesystem::path>;

// --train and --test, or a suite split alternately (studies::split_alternately).
std::pair<Paths, Paths> tuning_sets(const std::string& train, const std::string& test,
                                    const std::string& suite, const SimOptions& sim,
                                    const std::string& out) {
  if (suite.empty()) {
    if (train.empty() || test.empty())
      throw InputError("tune needs --train and --test, or --suite NAME");
    return {studies::scenario_list(train), studies::scenario_list(test)};
  }
  if (!train.empty() || !test.empty())
    throw InputError("--suite splits the suite into training and test; give no --train or --test");
  const Paths files = scenario_set("", suite, sim, out);
  if (files.size() < 2)
    throw InputError("suite '" + suite + "' has " + std::to_string(files.size()) +
                     " scenario(s); tuning needs at least 2 (one to train, one to test)");
  return studies::split_alternately(files);
}

// --params as names, or a params file whose sections every scenario gets and whose values the
// family's own parameters start from; an empty --params tunes the family's own
// (studies::family_tuning).
studies::TuneProblem tune_problem(const std::string& params, const std::string& bounds,
                                  const SimConfig& base, ScenarioLoad& load) {
  const studies::FamilyTuning family = studies::family_tuning(base);
  const bool file = params.size() > 5 && params.substr(params.size() - 5) == ".json";
  const std::string names = params.empty() || file ? family.params : params;
  if (names.empty())
    throw InputError("tune --family " + agent_name(base) +
                     ": the agent has no default parameters; name them with --params "
                     "SECTION.FIELD,...");
  if (file) read_params_file(params, load);
  auto problem = studies::make_problem(names, bounds, family.bounds);
  studies::check_params_act(problem, base);
  if (file) studies::start_from(load.params, load.params_file, problem);
  return problem;
}

}  // namespace

Subcommand add_tune(CLI::App& app) {
  struct Options {
    std::string params, bounds, train, test, suite, families, out{"results/tune"};
    studies::TuneOptions tune;
    SimOptions sim;
  };
  auto o = std::make_shared<Options>();
  CLI::App* cmd = app.add_subcommand("tune", "Tune planner weights and parameters offline (NLopt)");
  cmd->add_option("--params", o->params,
                  "comma-separated: a0, a1, a2, dc, Lc, or any real-valued SECTION.FIELD of the "
                  "params sections (frenet.k_jerk, ...); or a params file (.json, e.g. a "
                  "best_params.json): the family's own tuned from its values, its sections "
                  "applied to every scenario. Default: the family's own five (tentacles: "
                  "a0,a1,a2,dc,Lc; frenet: its cost weights; idm_lane: its IDM parameters)");
  cmd->add_option("--bounds", o->bounds,
                  "name=lower:upper,... (defaults: weights [0,1], dc [0.3,1.5], Lc [0.5,1.5], "
                  "frenet's and idm_lane's own (README, Agents), any other SECTION.FIELD [0, "
                  "twice its default])");
  cmd->add_option(
         "--families", o->families,
         "comma-separated agents, each tuned over its own parameters with the same budget, "
         "then all compared on the test set with their defaults and tuned, paired against "
         "clothoid (DIR/<family>/, DIR/test_default/, DIR/test_tuned/, DIR/families.md)")
      ->excludes("--params")
      ->excludes("--bounds");
  cmd->add_option("--algorithm", o->tune.algorithm,
                  "NLopt algorithm, or GLOBAL+LOCAL (e.g. GN_DIRECT_L+LN_BOBYQA)")
      ->capture_default_str();
  cmd->add_option("--budget", o->tune.budget, "objective evaluations")->capture_default_str();
  cmd->add_option("--train", o->train, "training scenarios: a folder or a comma-separated list");
  cmd->add_option("--test", o->test, "test scenarios: a folder or a comma-separated list");
  cmd->add_option("--suite", o->suite,
                  "a named suite (paper, tracks, roads, gates, commonroad) in place of --train and "
                  "--test: its files in order, alternately to training (the first) and test");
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
            if (!o->families.empty()) {
              const auto families = studies::family_list(o->families);
              const auto [train, test] = tuning_sets(o->train, o->test, o->suite, o->sim, o->out);
              std::cout << studies::run_families_tuning(families, train, test, base, o->tune, load,
                                                        o->out);
              return 0;
            }
            const auto problem = tune_problem(o->params, o->bounds, base, load);
            const auto [train, test] = tuning_sets(o->train, o->test, o->suite, o->sim, o->out);
            std::cout
                << studies::run_tuning(problem, train, test, base, o->tune, load, o->out).markdown;
            return 0;
          }};
}

}  // namespace tentacles::cli
