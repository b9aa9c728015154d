#include "tentacles/formats/commonroad_vehicle.hpp"

#include "tentacles/base/error.hpp"

namespace tentacles {

namespace {

constexpr double kFoot = 0.3048;  // [m], commonroad-vehicle-models' unitConversion.ft_IN_m

struct VehicleType {
  double length, width, a, b, steer_max, steer_rate_max, speed_min, speed_max, v_switch, a_max;
};

// parameters_vehicle1.py (Ford Escort), parameters_vehicle2.py (BMW 320i), parameters_vehicle3.py
// (VW Vanagon): p.l, p.w, p.a, p.b, p.steering.max (= -min), p.steering.v_max (= -v_min),
// p.longitudinal.v_min, v_max, v_switch, a_max.
constexpr VehicleType kTypes[3] = {
    {4.298, 1.674, 2.9 * kFoot, 4.95 * kFoot, 0.910, 0.4, -13.9, 45.8, 4.755, 11.5},
    {4.508, 1.610, 3.793293 * kFoot, 4.667707 * kFoot, 1.066, 0.4, -13.6, 50.8, 7.319, 11.5},
    {4.569, 1.844, 3.775563 * kFoot, 4.334437 * kFoot, 1.023, 0.4, -11.2, 41.7, 7.824, 11.5}};

}  // namespace

VehicleParams commonroad_vehicle(int type, const VehicleParams& base) {
  if (type < 1 || type > 3)
    fail_value("vehicle commonroad_type", type, "is not a CommonRoad vehicle type (1, 2, 3)");
  const VehicleType& t = kTypes[type - 1];
  VehicleParams v = base;
  v.model = VehicleModel::ks;
  v.commonroad_type = type;
  v.length = t.length;
  v.width = t.width;
  v.lf = t.a;
  v.lr = t.b;
  v.steer_max = t.steer_max;
  v.steer_rate_max = t.steer_rate_max;
  v.speed_min = t.speed_min;
  v.speed_max = t.speed_max;
  v.v_switch = t.v_switch;
  v.a_max = t.a_max;
  // The KS model takes the acceleration as its input: the benchmark's car has no actuator lag.
  v.accel_time_constant = 0.0;
  return v;
}

bool is_commonroad_vehicle(const VehicleParams& v) {
  return v.model == VehicleModel::ks && v.commonroad_type >= 1 && v.commonroad_type <= 3;
}

std::string commonroad_vehicle_id(const VehicleParams& v) {
  if (!is_commonroad_vehicle(v))
    throw InputError(
        "a CommonRoad solution needs a CommonRoad vehicle: vehicle model = ks and "
        "commonroad_type 1, 2 or 3 (the project's own car has no benchmark id)");
  return "KS" + std::to_string(v.commonroad_type);
}

}  // namespace tentacles
