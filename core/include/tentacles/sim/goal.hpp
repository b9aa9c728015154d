// A goal region (CommonRoad's goal): reached at the first control step where one of its states
// holds: inside the time window, the CoG in one of the areas (none: anywhere), heading and speed
// in their ranges.
#pragma once

#include <cmath>
#include <vector>

#include "tentacles/agent/vehicle.hpp"
#include "tentacles/geometry/geometry.hpp"

namespace tentacles {

struct GoalState {
  double t_start{0.0}, t_end{INFINITY};  // [s]
  std::vector<std::vector<Vec2>> areas;  // polygons, world frame
  bool has_heading{false};
  double heading_lo{0.0}, heading_hi{0.0};  // [rad], compared modulo 2π
  bool has_speed{false};
  double speed_lo{0.0}, speed_hi{0.0};  // [m/s]

  bool reached(double t, const VehicleState& s) const;
};

struct GoalRegion {
  std::vector<GoalState> any_of;
  bool reached(double t, const VehicleState& s) const;
  double t_end() const;  // the latest end of a window
};

}  // namespace tentacles
