// tentacles study: the default study that scripts/study runs on the shipped datasets.
#include <chrono>
#include <iostream>
#include <memory>

#include "commands.hpp"
#include "run_output.hpp"
#include "scenario_gen.hpp"
#include "study_compare.hpp"
#include "study_engine.hpp"
#include "study_fans.hpp"
#include "study_sweep.hpp"
#include "study_tracking.hpp"
#include "study_tune.hpp"
#include "tentacles/commonroad.hpp"
#include "tentacles/data_root.hpp"
#include "tentacles/io.hpp"
#include "tentacles/provenance.hpp"
#include "tentacles/scenario_io.hpp"

namespace tentacles::cli {

Subcommand add_study(CLI::App& app) {
  struct Options {
    std::string out{"results"}, data_root;
    FanParams params;
  };
  auto o = std::make_shared<Options>();
  CLI::App* cmd = app.add_subcommand("study", "Run the default study, writing under --out");
  cmd->add_option("--out", o->out, "results folder")->capture_default_str();
  cmd->add_option("--data-root", o->data_root,
                  "datasets folder (else $TENTACLES_DATA_ROOT, else ../shared/datasets)");
  add_fan_param_options(*cmd, o->params);
  return {
      cmd, [o] {
        const std::string table =
            studies::run_fan_study(std::filesystem::path(o->out) / "fans", o->params);
        std::cout << "Fan quantities (clothoid and circular, delta0 = 0):\n" << table;
        const std::string engine =
            studies::run_engine_study(std::filesystem::path(o->out) / "engine", o->params);
        write_file_atomic(std::filesystem::path(o->out) / "engine" / "tables.md", engine);
        std::cout << "\n" << engine;
        // Clothoid versus circular (and vh2008) on every shipped scenario.
        SimConfig base;
        base.fan = o->params;
        base.engine.engine = Engine::fast;
        base.engine.off_bin = OffBin::nearest;
        const auto runs = studies::run_comparison(
            studies::scenario_list(std::string(TENTACLES_SOURCE_DIR) + "/datasets/scenarios"),
            {Family::clothoid, Family::circular, Family::vh2008}, base, o->data_root, 2);
        std::cout << "\n"
                  << studies::write_comparison(std::filesystem::path(o->out) / "compare", runs,
                                               base, 2);
        // A short tuning run: the paper's five parameters on a train/test split of the shipped
        // scenarios and of random roads generated from seeds (train: seeds 1, 2; test: 3, 4).
        const std::string dir = std::string(TENTACLES_SOURCE_DIR) + "/datasets/scenarios/";
        const std::filesystem::path gen_dir = std::filesystem::path(o->out) / "tune" / "scenarios";
        std::vector<std::filesystem::path> train = {dir + "obstacle_avoidance_6mps.json",
                                                    dir + "narrow_gate_10mps.json",
                                                    dir + "slalom_6mps.json"};
        std::vector<std::filesystem::path> test = {dir + "winding_road_6mps.json",
                                                   dir + "narrow_gate_15mps.json",
                                                   dir + "crossing_6mps.json"};
        for (const int seed : {1, 2, 3, 4}) {
          const std::filesystem::path f =
              gen_dir / ("random_road_seed" + std::to_string(seed) + ".json");
          write_file_atomic(
              f, studies::generated_scenario_json(
                     studies::random_road_scenario(seed, 6, 6.0),
                     // The arguments of the `tentacles generate` call that writes the same file.
                     {{"generator", "random_road"},
                      {"track", ""},
                      {"obstacles", 6},
                      {"seed", seed},
                      {"speed", 6.0},
                      {"duration", 0.0}})
                         .dump(1) +
                     "\n");
          (seed <= 2 ? train : test).push_back(f);
        }
        studies::TuneOptions tune;
        tune.algorithm = "GN_DIRECT_L+LN_BOBYQA";
        tune.budget = 30;
        tune.seed = 1;
        const auto problem = studies::make_problem("a0,a1,a2,dc,Lc", "");
        std::cout << "\n"
                  << studies::run_tuning(problem, train, test, base, tune, o->data_root,
                                         std::filesystem::path(o->out) / "tune");
        // The tuning-speed target, measured rather than projected: 200 evaluations on 10 scenarios
        // (the shipped ones without the track laps, and the random roads of seeds 1 and 2).
        {
          std::vector<std::filesystem::path> ten;
          for (const auto& f : studies::scenario_list(dir))
            if (f.filename().string().rfind("track_", 0) != 0) ten.push_back(f);
          ten.push_back(gen_dir / "random_road_seed1.json");
          ten.push_back(gen_dir / "random_road_seed2.json");
          studies::TuneOptions bench = tune;
          bench.budget = 200;
          bench.plots = false;
          const auto t0 = std::chrono::steady_clock::now();
          studies::run_tuning(problem, ten, {gen_dir / "random_road_seed3.json"}, base, bench,
                              o->data_root, std::filesystem::path(o->out) / "tune_200x10");
          const double wall =
              std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
          nlohmann::json names = nlohmann::json::array();
          for (const auto& f : ten) names.push_back(f.filename().string());
          write_file_atomic(std::filesystem::path(o->out) / "tune_200x10" / "wall.json",
                            nlohmann::json{{"provenance", provenance(bench.jobs, bench.seed,
                                                                     sim_config_json(base))},
                                           {"algorithm", bench.algorithm},
                                           {"scenarios", names},
                                           {"evaluations", bench.budget},
                                           {"wall_seconds", wall},
                                           {"target_seconds", 180},
                                           {"jobs", bench.jobs}}
                                    .dump(1) +
                                "\n");
        }
        // predict_moving against the plain grid on the scenarios with moving obstacles.
        {
          SimConfig pm = base;
          pm.predict_moving = true;
          const std::vector<std::filesystem::path> moving = {dir + "oncoming_6mps.json",
                                                             dir + "crossing_6mps.json"};
          auto plain = studies::run_comparison(moving, {Family::clothoid, Family::circular}, base,
                                               o->data_root, 2);
          auto predicted = studies::run_comparison(moving, {Family::clothoid, Family::circular}, pm,
                                                   o->data_root, 2);
          for (auto& r : predicted) r.scenario += " (predict_moving)";
          plain.insert(plain.end(), predicted.begin(), predicted.end());
          std::cout << "\n"
                    << studies::write_comparison(
                           std::filesystem::path(o->out) / "compare_predict_moving", plain, pm, 2);
        }
        // Two sweeps: the weights a0 × a2, and the dc scale × speed on the gate.
        std::cout << studies::run_sweep(
            {{"a0", 0.0, 1.0, 5}, {"a2", 0.0, 1.0, 5}},
            {dir + "obstacle_avoidance_6mps.json", dir + "slalom_6mps.json"}, base, o->data_root, 2,
            std::filesystem::path(o->out) / "sweep_a0_a2", true);
        std::cout << studies::run_sweep({{"dc", 0.7, 1.5, 5}, {"speed", 6.0, 15.0, 4}},
                                        {dir + "narrow_gate_10mps.json"}, base, o->data_root, 2,
                                        std::filesystem::path(o->out) / "sweep_dc_speed", true);
        // Real data: every CommonRoad scenario of the data root, per family, with a figure and a
        // solution file per run.
        {
          const std::filesystem::path real = std::filesystem::path(o->out) / "real";
          const auto files =
              studies::scenario_list(dataset_path("commonroad/scenarios", o->data_root).string());
          const std::vector<Family> fams = {Family::clothoid, Family::circular, Family::vh2008};
          std::cout << "\n"
                    << studies::write_comparison(
                           real / "commonroad",
                           studies::run_comparison(files, fams, base, o->data_root, 2), base, 2);
          for (const auto& f : files)
            for (const Family fam : fams) {
              SimConfig c = base;
              c.family = fam;
              const Scenario sc = load_scenario(f, c, o->data_root);
              const RunResult r = simulate(sc, c);
              const std::string name = sc.name + "_" + to_string(fam);
              studies::write_run(real / "commonroad_runs" / name, sc, c, r, true);
              write_file_atomic(real / "commonroad_runs" / name / "solution.xml",
                                studies::solution_xml(sc, c, r, "SM1"));
            }
        }
        // The paper's figures: trajectories and dynamic variables per family (Figs. 7 and 8),
        // and the gate.
        for (const std::string name : {"obstacle_avoidance_6mps", "narrow_gate_10mps"})
          for (const Family fam : {Family::clothoid, Family::circular, Family::vh2008}) {
            SimConfig c = base;
            c.family = fam;
            const Scenario sc = load_scenario(dir + name + ".json", c, o->data_root);
            studies::write_run(
                std::filesystem::path(o->out) / "runs" / (name + "_" + to_string(fam)), sc, c,
                simulate(sc, c), true);
          }
        return 0;
      }};
}

}  // namespace tentacles::cli
