// CommonRoad's kinematic feasibility of a trajectory (commonroad-drivability-checker,
// commonroad_dc/feasibility/feasibility_checker.py, trajectory_feasibility with its defaults): for
// each pair of consecutive states, an input (steering rate, acceleration) within the model's
// bounds and the friction circle is sought so that the KS model, integrated over one time step
// from the first state, lands on the second; the pair is feasible when the landing error, rounded
// to 4 decimals, is below 0.02 m in x and in y and 0.03 rad in heading.
#pragma once

#include <vector>

#include "tentacles/agent/vehicle.hpp"

namespace tentacles {

// A state of a KS trajectory as a solution file holds it: the position as the checker reads it
// (b ahead of the rear axle), the steering angle, the speed and the heading, at a time step.
struct KsSolutionState {
  int time_step{0};
  double x{0.0}, y{0.0}, steer{0.0}, v{0.0}, psi{0.0};
};

struct KsTransition {
  bool feasible{false};
  double steer_rate{0.0}, accel{0.0};                 // the input found
  double error_x{0.0}, error_y{0.0}, error_psi{0.0};  // [m], [m], [rad] where it lands
};

// The transition a -> b over dt seconds for the vehicle p (model ks, its bounds).
KsTransition ks_transition(const KsSolutionState& a, const KsSolutionState& b,
                           const VehicleParams& p, double dt);

}  // namespace tentacles
