// The brake the closed loop applies in fallback (§II-D): the planner's constant deceleration to
// stop before the first obstacle, and once stopped a holding brake until a tentacle is navigable
// again. Never more than the vehicle can brake.
#pragma once

#include <algorithm>

#include "tentacles/agent/vehicle.hpp"
#include "tentacles/planner/select.hpp"

namespace tentacles {

inline constexpr double kHoldDecel = 1.0;  // [m/s²] the least brake in fallback (holds the car)

// [m/s²] 0 when a tentacle is navigable.
inline double fallback_brake(const Decision& d, const VehicleParams& v) {
  return d.fallback ? std::min(std::max(d.deceleration, kHoldDecel), v.decel_max) : 0.0;
}

// [m/s²] the brake `paper` [m/s²] raised so that it still stops within `stop` [m] when it takes
// effect only `onset` [s] from now (the actuator's lag, the command's jerk ramp) and the car
// drives on at v [m/s] meanwhile: v²/(2·(stop − v·onset)), at most what the vehicle can brake.
inline double delayed_brake(double paper, double stop, double v, double onset,
                            const VehicleParams& car) {
  const double room = stop - v * onset;
  const double needed = room > 0.0 ? v * v / (2.0 * room) : car.decel_max;
  return std::min(std::max(paper, needed), car.decel_max);
}

}  // namespace tentacles
