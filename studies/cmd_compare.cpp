// tentacles compare: every scenario with every family, and the paper's claims checked.
#include <iostream>
#include <memory>

#include "commands.hpp"
#include "external_solutions.hpp"
#include "mpi_runs.hpp"
#include "run_viewer.hpp"
#include "study_compare.hpp"
#include "tentacles/base/error.hpp"

namespace tentacles::cli {

Subcommand add_compare(CLI::App& app) {
  struct Options {
    std::string scenarios, suite, families{"clothoid,circular,vh2008"}, out{"results/compare"};
    std::vector<std::string> solutions;
    int jobs{2};
    bool runs{false};
    SimOptions sim;
  };
  auto o = std::make_shared<Options>();
  CLI::App* cmd = app.add_subcommand("compare", "Compare tentacle families on a set of scenarios");
  cmd->add_option("--scenarios", o->scenarios,
                  "a folder of scenario JSON files, or a comma-separated list");
  cmd->add_option("--suite", o->suite,
                  "a named suite instead: paper, tracks, roads, gates, commonroad");
  cmd->add_option("--families", o->families,
                  "comma-separated families, SHAPE or SHAPE/ZONE (circular/clothoid: circular "
                  "arcs with the clothoid's dc; clothoid/circular: the reverse)")
      ->capture_default_str();
  cmd->add_option("--solutions", o->solutions,
                  "NAME=DIR: another planner's CommonRoad solution files (one .xml per scenario) "
                  "judged by CommonRoad's checks as one more family; repeatable");
  add_mpi_flag(*cmd);
  cmd->add_option("--out", o->out, "output folder")->capture_default_str();
  cmd->add_option("--jobs", o->jobs, "runs in parallel (OpenMP)")->capture_default_str();
  cmd->add_flag("--runs", o->runs,
                "also write every run (its files, cycles.json and viewer.html) under OUT/runs/, "
                "linked from OUT/index.html");
  add_sim_options(*cmd, o->sim);
  add_params_option(*cmd, o->sim.params_file);
  return {cmd, [o] {
            if (o->jobs < 1 || o->jobs > 64)
              throw InputError("jobs = " + std::to_string(o->jobs) + " must be in [1, 64]");
            SimConfig base = make_config(o->sim);
            apply_cli_overrides(o->sim, base);
            const auto files = scenario_set(o->scenarios, o->suite, o->sim, o->out);
            const auto families = studies::family_list(o->families);
            // A bad file is reported once and the batch goes on (listed in compare.json); only
            // when every file fails is the batch an error, with no output.
            std::vector<std::string> errors;
            std::vector<studies::SolutionSet> sets;
            for (const std::string& s : o->solutions)
              sets.push_back(studies::parse_solution_set(s));
            auto runs = studies::run_comparison(files, families, base, scenario_load(o->sim),
                                                o->jobs, &errors);
            for (const studies::SolutionSet& s : sets) {
              auto judged = studies::judge_solution_set(s, files, scenario_load(o->sim), errors);
              runs.insert(runs.end(), judged.begin(), judged.end());
            }
            for (const std::string& e : errors) std::cerr << "tentacles: error: " << e << "\n";
            if (errors.size() == files.size()) return 2;
            std::cout << studies::write_comparison(o->out, runs, base, o->jobs, errors);
            if (!studies::mpi::is_root()) return 0;  // rank 0 writes (write_comparison too)
            if (o->runs)
              studies::write_compare_runs(o->out / std::filesystem::path("runs"), runs, base,
                                          scenario_load(o->sim), o->jobs);
            studies::write_index(o->out, o->runs ? "runs" : "");
            return 0;
          }};
}

}  // namespace tentacles::cli
