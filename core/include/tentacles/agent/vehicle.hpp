// The vehicle: a dynamic single-track (bicycle) model with linear tyres, steering and speed
// actuators, integrated by fixed-step RK4. A kinematic model serves very low speeds. Or, for a
// benchmark that defines its car by it, CommonRoad's kinematic single-track model (KS) with its
// input constraints: the commands are saturated to them, so every trajectory is feasible for it.
#pragma once

#include <array>
#include <cmath>

#include "tentacles/base/enum_table.hpp"
#include "tentacles/base/field_table.hpp"

namespace tentacles {

// dynamic: the project's car; ks: CommonRoad's KS model (vehicle_dynamics_ks with
// steering_constraints and acceleration_constraints of commonroad-vehicle-models), its reference
// point b ahead of the rear axle, the footprint centred on it.
enum class VehicleModel { dynamic, ks };
template <>
struct EnumNames<VehicleModel> {
  static constexpr std::array<const char*, 2> names{"dynamic", "ks"};
};

// Defaults describe a C-segment car like the paper's Peugeot 308. Sources: wheelbase 2.61 m,
// width 1.80 m and length 4.25 m are the 308's published dimensions; m = 1400 kg is its kerb mass
// with a driver; Lf = 1.04 m puts 60 % of the mass on the front axle (front-engined); Iz =
// 2400 kg·m² and the axle cornering stiffnesses of 80 kN/rad are typical of this class (Rajamani,
// Vehicle Dynamics and Control, 2nd ed., ch. 2), with Lr·Cr > Lf·Cf so the car understeers.
struct VehicleParams {
  double mass{1400.0};               // [kg]
  double yaw_inertia{2400.0};        // Iz [kg·m²]
  double cornering_front{80000.0};   // Cf [N/rad], front axle
  double cornering_rear{80000.0};    // Cr [N/rad], rear axle
  double lf{1.04};                   // [m] CoG to front axle
  double lr{1.57};                   // [m] CoG to rear axle (lf + lr = wheelbase 2.61)
  double width{1.80};                // [m]
  double length{4.25};               // [m], overhangs split evenly beyond the axles
  double steer_max{0.5};             // [rad] road-wheel angle limit
  double steer_rate_max{1.0};        // [rad/s]
  double steer_time_constant{0.05};  // [s] first-order lag of the steering actuator
  // [m/s²] a mid-size car's at urban speeds; recorded CommonRoad traffic pulls away at up to
  // 2.5 m/s², and a slower ego in front of it is rear-ended. The paper's runs pin 2.0.
  double accel_max{3.0};
  double decel_max{8.0};   // [m/s²]
  double speed_gain{1.0};  // [1/s] speed tracking: a = gain·(v_target − v), limited
  // [s] first-order lag between the demanded and the applied acceleration (drive and brakes); 0:
  // none, as in the paper's runs. 0.3 s is a house value inside the 0.2–0.5 s that longitudinal
  // models of passenger cars use (an engine and brake lag, as in ACC and platooning studies).
  double accel_time_constant{0.3};
  double kinematic_below{1.0};  // [m/s] the kinematic model runs below this speed
  bool kinematic_only{false};   // use the kinematic model at every speed
  double step{0.001};           // [s] RK4 step
  VehicleModel model{VehicleModel::dynamic};
  int commonroad_type{0};  // the CommonRoad vehicle type (1, 2, 3) this car is; 0: the project's
  // The KS model's own bounds (used by model = ks; defaults: CommonRoad's type 2, the BMW 320i):
  // the friction circle's and the longitudinal limit a_max, the switching speed above which the
  // drive's limit falls as a_max·v_switch/v, and the speed range.
  double a_max{11.5};       // [m/s²]
  double v_switch{7.319};   // [m/s]
  double speed_min{-13.6};  // [m/s]
  double speed_max{50.8};   // [m/s]

  double wheelbase() const { return lf + lr; }
  // [m] the body's centre ahead of the CoG (the overhangs split evenly), and its front.
  double body_centre() const { return 0.5 * (lf - lr); }
  double front() const { return body_centre() + 0.5 * length; }
  // [m] the body's ends ahead of and behind the reference point (VehicleState x, y):
  // CommonRoad's rectangle is centred on the KS model's; the project's car has its overhangs
  // split evenly beyond the axles.
  double body_front() const {
    return model == VehicleModel::ks ? 0.5 * length : lf + 0.5 * (length - wheelbase());
  }
  double body_rear() const {
    return model == VehicleModel::ks ? 0.5 * length : lr + 0.5 * (length - wheelbase());
  }
};

const FieldTable<VehicleParams>& vehicle_fields();  // field_table.hpp
void validate(const VehicleParams& p);

struct VehicleState {
  double x{0.0}, y{0.0};      // CoG [m], world frame
  double psi{0.0};            // heading [rad]
  double vx{0.0};             // longitudinal speed [m/s]
  double vy{0.0};             // lateral speed at the CoG [m/s]
  double yaw_rate{0.0};       // ψ̇ [rad/s]
  double steer{0.0};          // road-wheel angle δ [rad]
  double accel{0.0};          // longitudinal acceleration last applied [m/s²]
  double lateral_accel{0.0};  // [m/s²], last step

  double beta() const;  // sideslip at the CoG [rad]
};

// The KS model's input constraints (commonroad-vehicle-models, steering_constraints and
// acceleration_constraints): the steering rate u1 at steering angle `steer` and the acceleration
// u2 at speed v, as the model applies them.
double ks_steering_rate(const VehicleParams& p, double steer, double u1);
double ks_acceleration(const VehicleParams& p, double v, double u2);

// The KS model's state at the rear axle: x, y [m], steering angle δ [rad], speed v [m/s],
// heading ψ [rad]; and its motion over `duration` seconds under the constant inputs u1 (steering
// rate) and u2 (acceleration), both constrained as the model does, by `steps` RK4 steps.
using KsState = std::array<double, 5>;
KsState ks_integrate(const KsState& x, double u1, double u2, double duration, int steps,
                     const VehicleParams& p);

// Advances the state by one step of p.step seconds toward the commanded steering angle and speed
// (a braking command `decel` > 0 overrides the speed target). The speed does not cross zero: only
// in `reverse` does the car move backward, toward a speed target below zero.
VehicleState step_vehicle(const VehicleState& s, const VehicleParams& p, double steer_cmd,
                          double speed_target, double decel = 0.0, bool reverse = false);

// The steady-state yaw-rate gain ψ̇/δ of the linear bicycle model at speed v [1/s].
double steady_state_yaw_gain(const VehicleParams& p, double v);

}  // namespace tentacles
