// The vehicle: a dynamic single-track (bicycle) model with linear tyres, steering and speed
// actuators, integrated by fixed-step RK4. A kinematic model serves very low speeds.
#pragma once

#include "tentacles/base/field_table.hpp"

namespace tentacles {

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
  double decel_max{8.0};        // [m/s²]
  double speed_gain{1.0};       // [1/s] speed tracking: a = gain·(v_target − v), limited
  double kinematic_below{1.0};  // [m/s] the kinematic model runs below this speed
  bool kinematic_only{false};   // use the kinematic model at every speed
  double step{0.001};           // [s] RK4 step

  double wheelbase() const { return lf + lr; }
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

// Advances the state by one step of p.step seconds toward the commanded steering angle and speed
// (a braking command `decel` > 0 overrides the speed target).
VehicleState step_vehicle(const VehicleState& s, const VehicleParams& p, double steer_cmd,
                          double speed_target, double decel = 0.0);

// The steady-state yaw-rate gain ψ̇/δ of the linear bicycle model at speed v [1/s].
double steady_state_yaw_gain(const VehicleParams& p, double v);

}  // namespace tentacles
