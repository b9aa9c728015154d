// tentacles simulate: one scenario in closed loop.
#include <cmath>
#include <iostream>
#include <memory>

#include "commands.hpp"
#include "run_output.hpp"
#include "run_viewer.hpp"
#include "study_compare.hpp"
#include "suites.hpp"
#include "tentacles/base/error.hpp"
#include "tentacles/base/io.hpp"
#include "tentacles/formats/commonroad.hpp"
#include "tentacles/formats/commonroad_solution.hpp"
#include "tentacles/formats/run.hpp"
#include "tentacles/formats/scenario_reader.hpp"
#include "tentacles/sim/agents.hpp"

namespace tentacles::cli {

namespace {

// "one of clothoid, circular, ..., idm_lane, ...": every agent the process knows.
std::string agent_help() {
  std::string names;
  for (const AgentEntry& e : agent_entries()) names += (names.empty() ? "" : ", ") + e.name;
  return "the agent that drives: " + names;
}

}  // namespace

void add_sim_options(CLI::App& cmd, SimOptions& o) {
  cmd.add_option("--family,--agent", o.family, agent_help())->capture_default_str();
  cmd.add_option("--engine", o.engine, enum_help<Engine>())->capture_default_str();
  cmd.add_option("--threads", o.threads, "OpenMP threads of the fast engine")
      ->capture_default_str();
  cmd.add_option("--off-bin", o.off_bin,
                 "table engines between bin centres: " + enum_help<OffBin>())
      ->capture_default_str();
  cmd.add_option("--sensor", o.sensor, enum_help<SensorMode>() + " (overrides the scenario)");
  cmd.add_option("--traffic", o.traffic, enum_help<TrafficMode>() + " (overrides the scenario)");
  cmd.add_option("--controller", o.controller,
                 enum_help<SteeringLaw>() + " (overrides the scenario)");
  cmd.add_flag("--predict-moving", o.predict_moving,
               "project moving obstacles' predicted positions into the grid");
  cmd.add_option("--seed", o.seed, "LIDAR noise seed")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  cmd.add_option("--data-root", o.data_root,
                 "datasets folder (else $TENTACLES_DATA_ROOT, else ../shared/datasets)");
}

SimConfig make_config(const SimOptions& o) {
  SimConfig c;
  set_agent(c, o.family);
  c.engine.engine = parse_engine(o.engine);
  c.engine.threads = o.threads;
  c.engine.off_bin = parse_off_bin(o.off_bin);
  c.prediction.enabled = o.predict_moving;
  c.seed = o.seed;
  return c;
}

void add_params_option(CLI::App& cmd, std::string& file) {
  cmd.add_option("--params", file,
                 "params file: JSON override sections (fan, planner, vehicle, ...) applied on top "
                 "of each scenario's own; tune writes one as best_params.json");
}

std::vector<std::filesystem::path> scenario_set(const std::string& scenarios,
                                                const std::string& suite, const SimOptions& o,
                                                const std::string& out) {
  if (scenarios.empty() == suite.empty())
    throw InputError(
        "give either --scenarios or --suite (paper, tracks, roads, gates, commonroad)");
  if (!suite.empty())
    return studies::suite_files(suite, o.data_root, std::filesystem::path(out) / "suite");
  return studies::scenario_list(scenarios);
}

ScenarioLoad scenario_load(const SimOptions& o) {
  ScenarioLoad load(o.data_root);
  if (!o.params_file.empty()) read_params_file(o.params_file, load);
  return load;
}

void apply_cli_overrides(const SimOptions& o, SimConfig& c) {
  if (!o.sensor.empty()) c.sensor.mode = parse_enum<SensorMode>(o.sensor, "sensor");
  if (!o.traffic.empty()) c.traffic.mode = parse_enum<TrafficMode>(o.traffic, "traffic");
  if (!o.controller.empty()) c.controller.law = parse_enum<SteeringLaw>(o.controller, "controller");
}

Subcommand add_simulate(CLI::App& app) {
  struct Options {
    std::string scenario, out, solution, cost{"SM1"};
    bool json{false}, no_plots{false};
    SimOptions sim;
  };
  auto o = std::make_shared<Options>();
  CLI::App* cmd = app.add_subcommand("simulate", "Run one scenario in closed loop");
  cmd->add_option("--scenario", o->scenario, "scenario JSON")->required();
  cmd->add_option(
      "--out", o->out,
      "folder for metrics.json, trajectory.csv, the plots, cycles.json and viewer.html");
  cmd->add_flag("--json", o->json, "print the metrics as one JSON object");
  cmd->add_option("--solution", o->solution,
                  "CommonRoad scenarios: write the ego trajectory as a CommonRoad solution file");
  cmd->add_option("--cost", o->cost, "cost function named in the solution's benchmark id")
      ->capture_default_str();
  cmd->add_flag("--no-plots", o->no_plots, "with --out, skip the PNG plots");
  add_sim_options(*cmd, o->sim);
  add_params_option(*cmd, o->sim.params_file);
  return {
      cmd, [o] {
        SimConfig cfg = make_config(o->sim);
        const Scenario sc = load_scenario(o->scenario, cfg, scenario_load(o->sim));
        apply_cli_overrides(o->sim, cfg);
        if (!o->solution.empty() && !sc.commonroad)
          throw InputError("--solution: " + o->scenario + " is not a CommonRoad scenario (.xml)");
        if (!o->solution.empty()) check_cost_function(o->cost);  // fails before the run
        cfg.record_cycles = !o->out.empty();  // for the viewer; the same decisions
        const RunResult r = run_scenario(sc, cfg);
        if (!o->solution.empty())
          write_file_atomic(o->solution, studies::solution_xml(sc, cfg, r, o->cost));
        if (!o->out.empty()) {
          studies::write_run(o->out, sc, cfg, r, !o->no_plots);
          studies::write_viewer(o->out, studies::cycles_json(sc, cfg, r));
        }
        const nlohmann::json j = studies::run_json(sc, cfg, r);
        if (o->json) {
          std::cout << j.dump() << "\n";
        } else {
          const RunMetrics& m = r.metrics;
          std::printf(
              "%s (%s): %s%s after %.1f s, %.1f m; min clearance %.2f m, rms lateral error %.2f m, "
              "fallback cycles %d, planning p50 %.0f us, real-time factor %.0f\n",
              sc.name.c_str(), agent_name(cfg).c_str(),
              m.collision ? "COLLISION with " : (m.completed ? "completed" : "not completed"),
              m.collision ? m.collision_with.c_str() : "", m.time, m.distance, m.min_clearance,
              m.rms_lateral_error, m.fallback_cycles, m.latency_p50_us,
              m.wall_seconds > 0 ? m.time / m.wall_seconds : 0.0);
          if (m.has_goal)
            std::printf(
                "  goal %s%s\n", m.goal_reached ? "reached at " : "not reached",
                m.goal_reached ? (show(std::round(m.goal_time * 100) / 100) + " s").c_str() : "");
          if (m.official)
            std::printf("  CommonRoad's checker: %s%s (KS-feasible pairs %d of %d)\n",
                        m.official_valid ? "valid" : "not valid, fails ", m.official_failed.c_str(),
                        m.official_feasible_pairs, m.official_pairs);
          if (!m.costs.empty()) {
            std::printf("  costs:");
            for (std::size_t k = 0; k < 4 && k < m.costs.size(); ++k)
              std::printf(" %s %.4g", m.costs[k].first.c_str(), m.costs[k].second);
            std::printf("\n");
          }
        }
        return 0;
      }};
}

}  // namespace tentacles::cli
