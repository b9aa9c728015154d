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

}  // namespace tentacles
