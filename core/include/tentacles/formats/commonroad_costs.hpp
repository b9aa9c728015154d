// The CommonRoad cost functions of a run, added after the closed loop by whoever runs CommonRoad
// scenarios (the loop itself knows no file format; see run.hpp).
#pragma once

#include <vector>

#include "tentacles/sim/run_metrics.hpp"
#include "tentacles/sim/scenario.hpp"
#include "tentacles/sim/simulation.hpp"

namespace tentacles {

// The run at the scenario's time steps 0, 1, ... (the control step at or just before each).
std::vector<TrajectoryRow> at_time_steps(const std::vector<TrajectoryRow>& rows, double dt);

// JB1, SA1, SM1 and WX1 and their partial terms (T, A, J, SA, SR, D, LC, V, O) for a run of a
// CommonRoad scenario, integrated with Simpson's rule at the scenario's time step as
// commonroad_dc does. Names come first, values in the same order.
Costs commonroad_costs(const Scenario& s, const std::vector<TrajectoryRow>& rows,
                       const VehicleParams& v);

}  // namespace tentacles
