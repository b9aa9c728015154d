// A scenario: the world, the reference to follow, the ego's start, and how the run ends (the end
// of the reference, a lap, or a goal region). Readers build it (scenario_reader.hpp, JSON;
// commonroad.hpp, CommonRoad XML); the closed loop only reads it.
#pragma once

#include <cmath>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "tentacles/agent/mission.hpp"
#include "tentacles/agent/vehicle.hpp"
#include "tentacles/geometry/reference_path.hpp"
#include "tentacles/sim/goal.hpp"
#include "tentacles/sim/world.hpp"

namespace tentacles {

struct CommonRoadInfo;  // commonroad.hpp: the route and ids of an imported scenario

// A stretch of the reference with a speed limit; the adaptive policy slows at its comfort
// deceleration to enter it at the limit (speed_policy.hpp).
struct Scenario {
  std::string name;
  std::string source;     // the file it came from
  double duration{60.0};  // [s]
  World world;
  ReferencePath reference;  // world frame
  bool reference_closed{false};
  VehicleState ego;
  double target_speed{6.0};  // [m/s]
  // [m/s] the adaptive speed policy never commands more (CommonRoad: the route's MAX_SPEED
  // signs and the goal's speed interval); INFINITY: no limit.
  double speed_limit{INFINITY};
  // Stretches of the reference with a lower limit (CommonRoad: a lanelet's MAX_SPEED sign).
  std::vector<SpeedZone> speed_zones;
  double goal_distance{0.0};       // [m] along a closed road; 0: one lap
  std::optional<GoalRegion> goal;  // replaces "reach the end of the reference" when given
  // [s] the scenario's own time grid (CommonRoad: its time step size), 0: none. On a grid the goal
  // is judged at its times only, and a run that meets its goal or a contact ends at the first
  // grid time from then on, so its record holds the state that decides.
  double time_step{0.0};
  // The road map's lanes (CommonRoad's lanelets): what the car knows of the road, for the lane
  // prediction, and the costs' lane centres.
  std::vector<Lanelet> lanelets;
  // Set for imported CommonRoad files; the closed loop never reads it (format-specific measures
  // are added after the run, commonroad_costs.hpp).
  std::shared_ptr<const CommonRoadInfo> commonroad;
};

}  // namespace tentacles
