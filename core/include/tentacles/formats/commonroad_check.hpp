// A CommonRoad solution judged by CommonRoad's own rules (commonroad-drivability-checker,
// commonroad_dc/feasibility/solution_checker.py, valid_solution; commonroad-io,
// planning/goal.py, GoalRegion.is_reached), at the scenario's time steps:
// - start: the first state is the planning problem's initial state (time step, position and
//   heading within 0.1, speed within 2.0, as np.allclose);
// - feasible: every pair of states is a KS transition (ks_feasibility.hpp);
// - obstacle_collision: the vehicle's rectangle, centred on each state, against every obstacle's
//   occupancy at the same time step (recorded states, static and environment obstacles; touching
//   counts; traffic lights are not obstacles);
// - boundary_collision: the rectangle inside the lanelet network's area at every time step;
// - goal_reached: some state in the goal's time interval, position, speed and heading intervals.
// The solution is valid, and the run a success, when all five hold.
#pragma once

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "tentacles/formats/ks_feasibility.hpp"
#include "tentacles/sim/scenario.hpp"
#include "tentacles/sim/simulation.hpp"

namespace tentacles {

struct CommonRoadSolution {
  std::string source;
  std::string benchmark_id;  // "KS2:SM1:ZAM_Ramp-1_1-T-1:2020a"
  int vehicle_type{2};       // 1, 2, 3
  std::string cost, scenario_id, version;
  long planning_problem_id{0};
  std::vector<KsSolutionState> states;  // one per time step, in order
};

// Reads a solution file (2020a, one ksTrajectory). Throws InputError naming the file, line and
// value for XML errors, a benchmark id that is not MODEL:COST:SCENARIO:VERSION, a vehicle model
// other than KS or an unknown one, a vehicle type other than 1, 2, 3, a state missing an element,
// or states out of order or with a time step missing.
CommonRoadSolution parse_commonroad_solution(const std::string& text, const std::string& source);
CommonRoadSolution load_commonroad_solution(const std::filesystem::path& path);

// The states a run's solution file holds: its rows at every time step (commonroad_solution.hpp).
std::vector<KsSolutionState> solution_states(const std::vector<TrajectoryRow>& rows, double dt);

// Whether the checker counts `o` as an obstacle at the time step at t seconds (dt the scenario's
// time step): not a traffic light, and present then.
bool obstacle_at_step(const Obstacle& o, double t, double dt);

struct CheckVerdict {
  std::string name;
  bool passed{false};
  int first_failing_step{-1};  // the time step where it fails (-1: none, or not by step)
  std::string detail;
};

struct SolutionVerdict {
  std::vector<CheckVerdict> checks;  // start, feasible, obstacle_collision, boundary_collision,
                                     // goal_reached, in this order
  int feasible_pairs{0}, pairs{0};
  int goal_step{-1};  // the first time step that reaches the goal
  bool valid() const;
  const CheckVerdict& check(const std::string& name) const;
};

// Judges states of the vehicle type against an imported CommonRoad scenario. Throws InputError
// for a solution of another scenario or planning problem.
SolutionVerdict check_solution(const Scenario& sc, const CommonRoadSolution& solution);
SolutionVerdict check_states(const Scenario& sc, const std::vector<KsSolutionState>& states,
                             const VehicleParams& vehicle);

nlohmann::json verdict_json(const SolutionVerdict& v);

// The verdict as a run's metrics record it (RunMetrics::official...; success is its validity).
void record_verdict(const SolutionVerdict& v, RunMetrics& m);

}  // namespace tentacles
