// CommonRoad solution files: a run written as the trajectory the CommonRoad benchmarks score.
#pragma once

#include <string>
#include <vector>

#include "tentacles/sim/scenario.hpp"
#include "tentacles/sim/simulation.hpp"

namespace tentacles {

// Throws InputError unless `cost` names a CommonRoad cost function (JB1, SA1, SM1, SM2, SM3, WX1).
void check_cost_function(const std::string& cost);

// A CommonRoad solution file (2020a): benchmark id "KS<type>:<cost>:<scenario>:2020a" and one
// ksTrajectory of the run at every time step from 0 to its last, each state as the official
// checker reads it (the position centred in the vehicle's rectangle, the KS steering angle). The
// vehicle must be a CommonRoad type driven by the KS model (commonroad_vehicle.hpp). A non-empty
// `note` (e.g. the run's provenance) goes into an XML comment before the root.
std::string commonroad_solution_xml(const Scenario& s, const std::vector<TrajectoryRow>& rows,
                                    const VehicleParams& v, const std::string& cost = "SM1",
                                    const std::string& note = "");

}  // namespace tentacles
