// CommonRoad's vehicles: the three vehicle types its benchmarks name (the digit after the model in
// a benchmark id, "KS2"), as commonroad-vehicle-models defines them, driven by the KS model.
#pragma once

#include <string>

#include "tentacles/agent/vehicle.hpp"

namespace tentacles {

// The benchmark's default vehicle type: 2, the BMW 320i.
inline constexpr int kCommonRoadVehicleType = 2;

// `base` made CommonRoad vehicle type 1 (Ford Escort), 2 (BMW 320i) or 3 (VW Vanagon): model ks,
// its dimensions, a and b, steering and steering-rate bounds, a_max, v_switch and speed bounds
// (commonroad-vehicle-models, PYTHON/vehiclemodels/parameters_vehicle{1,2,3}.py; a and b converted
// from feet there). The drive's own comfort limits (accel_max, decel_max), the actuator lag and
// the integration step stay `base`'s. Throws InputError for another type.
VehicleParams commonroad_vehicle(int type, const VehicleParams& base = {});

// A CommonRoad vehicle type driven by the KS model: what a solution file and the official
// verdict need.
bool is_commonroad_vehicle(const VehicleParams& v);

// "KS2": the model and type a solution file's benchmark id names. Throws InputError for a vehicle
// that is not a CommonRoad type driven by the KS model.
std::string commonroad_vehicle_id(const VehicleParams& v);

}  // namespace tentacles
