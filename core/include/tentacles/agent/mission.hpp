// What the car is told before it drives: the route it follows, the speeds it may and should
// drive, and where and when its goal is. The simulator builds it from a scenario (run.hpp); the
// agent reads nothing else of the scenario.
#pragma once

#include <cmath>
#include <vector>

#include "tentacles/geometry/reference_path.hpp"
#include "tentacles/perception/lanelet.hpp"

namespace tentacles {

struct SpeedZone {
  double s_start{0.0}, s_end{0.0};  // [m] along the reference
  double limit{INFINITY};           // [m/s]
};

struct Mission {
  ReferencePath reference;       // world frame
  bool closed{false};            // the reference is a loop
  double target_speed{6.0};      // [m/s]
  double speed_limit{INFINITY};  // [m/s] never commanded above
  std::vector<SpeedZone> speed_zones;
  // The goal area's place along the reference [m] and its time window [s], which the speed
  // policy schedules toward; NAN: no goal area.
  double goal_s{NAN};
  double goal_t_start{0.0}, goal_t_end{INFINITY};
  // Every goal state's areas (world frame): a car that stands in one is not reversed out of it.
  std::vector<std::vector<Vec2>> goal_areas;
  std::vector<Lanelet> lanelets;  // the road map's lanes, for the lane-following prediction
};

}  // namespace tentacles
