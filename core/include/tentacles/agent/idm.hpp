// The Intelligent Driver Model (Treiber, Hennecke and Helbing 2000) as nuPlan steps it
// (nuplan-devkit `planning/simulation/observation/idm/idm_policy.py`): the reactive traffic's
// vehicles and the idm_lane peer follow their leads by it.
#pragma once

namespace tentacles {

struct IdmParams {
  double min_gap{1.0};    // s0 [m]
  double headway{1.5};    // T [s]
  double accel_max{1.0};  // a [m/s²], also the clamp
  double decel_max{2.0};  // b [m/s²], also the clamp
};

// Treiber's desired gap s* = s0 + max(0, v·T + v·Δv / (2·√(a·b))), Δv the closing speed.
double idm_desired_gap(const IdmParams& p, double v, double closing);
// a·(1 − (v/v0)⁴ − (s*/max(gap, s0))²) clamped to [−b, a], at speed v toward v0, `gap` [m]
// behind a lead going lead_speed (INFINITY gap: the free road).
double idm_accel(const IdmParams& p, double v, double v0, double gap, double lead_speed);

}  // namespace tentacles
