// Every tunable number of the planner's decision (§II-C, §II-D), in one place.
#pragma once

#include "tentacles/base/field_table.hpp"

namespace tentacles {

struct PlannerParams {
  double a0{0.1};                        // weight of V_clearance (§III-A)
  double a1{0.2};                        // weight of V_curvature
  double a2{0.5};                        // weight of V_trajectory
  double clearance_half_distance{20.0};  // [m] L_0.5: V_clearance(L_0.5) = 0.5
  double heading_weight{0.3};            // [m/rad] ca in V_dist = b + ca·α
  double sample_step{0.25};              // [m] classification samples along each tentacle
  // Fallback braking when nothing is navigable: stop this far before the first obstacle sample
  // of the chosen tentacle, at a constant deceleration capped at fallback_decel_max.
  double fallback_margin{2.0};     // [m]
  double fallback_decel_max{9.0};  // [m/s²] about 0.9 g, a full emergency stop
};

const FieldTable<PlannerParams>& planner_fields();  // field_table.hpp
void validate(const PlannerParams& p);

}  // namespace tentacles
