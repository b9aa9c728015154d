// CommonRoad 2020a scenarios (https://commonroad.in.tum.de): lanelets become the drivable area,
// static and dynamic obstacles keep their recorded trajectories, the planning problem gives the
// ego's initial state and goal, and a route over the lanelet graph gives the reference path.
// What the importer cannot represent is refused with the file, line and value, never guessed.
// By concern: this reader; the route (lanelet_route.hpp); the costs (commonroad_costs.hpp); the
// solution writer (commonroad_solution.hpp).
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "tentacles/perception/lanelet.hpp"
#include "tentacles/sim/scenario.hpp"

namespace tentacles {

struct CommonRoadInfo {
  std::string benchmark_id;  // e.g. "USA_US101-4_1_T-1"
  long planning_problem_id{0};
  double dt{0.1};           // [s] the file's timeStepSize
  std::vector<long> route;  // lanelet ids along the reference, from the initial lanelet
  int static_obstacles{0}, dynamic_obstacles{0}, traffic_lights{0};
  int set_based_obstacles{0};  // dynamic obstacles given as occupancy sets (time-varying shapes)
  double goal_speed{NAN};      // [m/s] the goal's lowest speed, when the goal has one (cost V)
  // What the import approximated or left out (traffic signs, extra planning problems, ...).
  std::vector<std::string> notes;
};

// Refinements a caller may set before loading.
struct CommonRoadOptions {
  double open_end_extension{50.0};  // [m] lanelets without successor (predecessor) go on straight
};

// Reads a CommonRoad 2020a XML file. Throws InputError naming the file, line and value for
// malformed or unsupported content (other versions, probabilistic predictions, dangling
// references). Set-based predictions become time-varying shapes, one obstacle per occupancy.
Scenario load_commonroad(const std::filesystem::path& path, const CommonRoadOptions& opt = {});
Scenario parse_commonroad(const std::string& text, const std::string& source,
                          const CommonRoadOptions& opt = {});

}  // namespace tentacles
