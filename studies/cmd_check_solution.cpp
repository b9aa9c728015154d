// tentacles check-solution: a CommonRoad solution file, this project's or another planner's,
// judged by CommonRoad's own rules (commonroad_check.hpp). Exit 0: valid; 1: not; 2: bad input.
#include <cstdio>
#include <iostream>
#include <memory>

#include "commands.hpp"
#include "tentacles/base/data_root.hpp"
#include "tentacles/formats/commonroad.hpp"
#include "tentacles/formats/commonroad_check.hpp"

namespace tentacles::cli {

namespace {

struct CheckOptions {
  std::string scenario, solution;
  bool json{false};
};

void print_table(const CommonRoadSolution& s, const SolutionVerdict& v) {
  std::printf("%s on %s: %s\n", s.source.c_str(), s.scenario_id.c_str(),
              v.valid() ? "valid" : "not valid");
  for (const CheckVerdict& c : v.checks) {
    std::printf("  %-20s %s", c.name.c_str(), c.passed ? "pass" : "FAIL");
    if (c.first_failing_step >= 0) std::printf(" at time step %d", c.first_failing_step);
    if (!c.detail.empty()) std::printf(": %s", c.detail.c_str());
    std::printf("\n");
  }
  std::printf("  KS-feasible pairs of states: %d of %d\n", v.feasible_pairs, v.pairs);
}

int run_check(const CheckOptions& o) {
  const Scenario sc = load_commonroad(o.scenario);
  const CommonRoadSolution s = load_commonroad_solution(o.solution);
  const SolutionVerdict v = check_solution(sc, s);
  if (o.json) {
    nlohmann::json j = verdict_json(v);
    j["scenario_file"] = recorded_path(o.scenario);
    j["solution_file"] = recorded_path(o.solution);
    j["benchmark_id"] = s.benchmark_id;
    j["states"] = s.states.size();
    std::cout << j.dump(2) << "\n";
  } else {
    print_table(s, v);
  }
  return v.valid() ? 0 : 1;
}

}  // namespace

Subcommand add_check_solution(CLI::App& app) {
  auto o = std::make_shared<CheckOptions>();
  CLI::App* cmd = app.add_subcommand(
      "check-solution",
      "Judge a CommonRoad solution file by CommonRoad's own checks (exit 0 valid, 1 not)");
  cmd->add_option("--scenario", o->scenario, "the CommonRoad scenario (.xml)")->required();
  cmd->add_option("--solution", o->solution, "the solution file (.xml, 2020a, ksTrajectory)")
      ->required();
  cmd->add_flag("--json", o->json, "print the verdict as JSON");
  return {cmd, [o] { return run_check(*o); }};
}

}  // namespace tentacles::cli
