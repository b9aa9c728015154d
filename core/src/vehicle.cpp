#include "tentacles/vehicle.hpp"

#include <algorithm>
#include <cmath>

#include "tentacles/error.hpp"

namespace tentacles {

const FieldTable<VehicleParams>& vehicle_fields() {
  using P = VehicleParams;
  using R = Rule;
  static const FieldTable<P> t{
      "vehicle",
      {field("mass", &P::mass, "kg", "", R::positive()),
       field("yaw_inertia", &P::yaw_inertia, "kg m^2", "Iz", R::positive()),
       field("cornering_front", &P::cornering_front, "N/rad", "Cf, front axle", R::positive()),
       field("cornering_rear", &P::cornering_rear, "N/rad", "Cr, rear axle", R::positive()),
       field("lf", &P::lf, "m", "CoG to front axle", R::positive()),
       field("lr", &P::lr, "m", "CoG to rear axle", R::positive()),
       field("width", &P::width, "m", "", R::positive()),
       field("length", &P::length, "m", "", R::positive()),
       field("steer_max", &P::steer_max, "rad", "road-wheel angle limit", R::positive()),
       field("steer_rate_max", &P::steer_rate_max, "rad/s", "", R::positive()),
       field("steer_time_constant", &P::steer_time_constant, "s", "steering lag", R::positive()),
       field("accel_max", &P::accel_max, "m/s^2", "", R::positive()),
       field("decel_max", &P::decel_max, "m/s^2", "", R::positive()),
       field("speed_gain", &P::speed_gain, "1/s", "speed tracking gain", R::positive()),
       field("kinematic_below", &P::kinematic_below, "m/s", "kinematic model below this speed",
             R::non_negative()),
       field("kinematic_only", &P::kinematic_only, "", "the kinematic model at every speed"),
       field("step", &P::step, "s", "RK4 step, <= 0.02 s", R::positive())}};
  return t;
}

void validate(const VehicleParams& p) {
  check_fields(vehicle_fields(), p);
  if (p.step > 0.02) fail_value("vehicle step", p.step, "must be <= 0.02 s");
}

double VehicleState::beta() const {
  return std::atan2(vy, std::max(std::abs(vx), 1e-3));
}

namespace {

struct Derivative {
  double x, y, psi, vy, r;
};

// Dynamic single track, linear tyres: αf = δ − (vy + lf r)/vx, αr = −(vy − lr r)/vx.
Derivative dynamics(const VehicleState& s, const VehicleParams& p, double& ay) {
  const double vx = s.vx;
  const double af = s.steer - (s.vy + p.lf * s.yaw_rate) / vx;
  const double ar = -(s.vy - p.lr * s.yaw_rate) / vx;
  const double fyf = p.cornering_front * af, fyr = p.cornering_rear * ar;
  ay = (fyf + fyr) / p.mass;
  const double c = std::cos(s.psi), sn = std::sin(s.psi);
  return {vx * c - s.vy * sn, vx * sn + s.vy * c, s.yaw_rate, ay - vx * s.yaw_rate,
          (p.lf * fyf - p.lr * fyr) / p.yaw_inertia};
}

VehicleState add(const VehicleState& s, const Derivative& d, double h) {
  VehicleState o = s;
  o.x += h * d.x;
  o.y += h * d.y;
  o.psi += h * d.psi;
  o.vy += h * d.vy;
  o.yaw_rate += h * d.r;
  return o;
}

}  // namespace

VehicleState step_vehicle(const VehicleState& s0, const VehicleParams& p, double steer_cmd,
                          double speed_target, double decel) {
  const double h = p.step;
  VehicleState s = s0;
  // Steering actuator: first-order lag toward the clamped command, rate-limited.
  const double cmd = std::clamp(steer_cmd, -p.steer_max, p.steer_max);
  const double rate =
      std::clamp((cmd - s.steer) / p.steer_time_constant, -p.steer_rate_max, p.steer_rate_max);
  s.steer = std::clamp(s.steer + rate * h, -p.steer_max, p.steer_max);
  // Speed: proportional tracking within the limits; a braking command overrides it.
  double a = decel > 0.0 ? -decel : p.speed_gain * (speed_target - s.vx);
  a = std::clamp(a, -p.decel_max, p.accel_max);
  if (s.vx + a * h < 0.0) a = -s.vx / h;  // stop, do not reverse
  s.accel = a;

  if (p.kinematic_only || s.vx < p.kinematic_below) {
    // Kinematic bicycle: β = atan(lr tan δ / ℓ), ψ̇ = v cos β tan δ / ℓ (no tyre slip).
    const double v = s.vx + 0.5 * a * h;
    const double beta = std::atan(p.lr * std::tan(s.steer) / p.wheelbase());
    const double r = v * std::cos(beta) * std::tan(s.steer) / p.wheelbase();
    s.x += h * v * std::cos(s.psi + beta);
    s.y += h * v * std::sin(s.psi + beta);
    s.psi += h * r;
    s.vx += a * h;
    s.vy = s.vx * std::tan(beta);
    s.lateral_accel = v * r;
    s.yaw_rate = s.vx * std::cos(beta) * std::tan(s.steer) / p.wheelbase();
    return s;
  }
  // RK4 on the lateral and planar states, the longitudinal speed held over the step.
  double ay = 0.0, ay_unused = 0.0;
  const Derivative k1 = dynamics(s, p, ay);
  const Derivative k2 = dynamics(add(s, k1, 0.5 * h), p, ay_unused);
  const Derivative k3 = dynamics(add(s, k2, 0.5 * h), p, ay_unused);
  const Derivative k4 = dynamics(add(s, k3, h), p, ay_unused);
  const Derivative sum{k1.x + 2 * k2.x + 2 * k3.x + k4.x, k1.y + 2 * k2.y + 2 * k3.y + k4.y,
                       k1.psi + 2 * k2.psi + 2 * k3.psi + k4.psi,
                       k1.vy + 2 * k2.vy + 2 * k3.vy + k4.vy, k1.r + 2 * k2.r + 2 * k3.r + k4.r};
  VehicleState o = add(s, sum, h / 6.0);
  o.vx = s.vx + a * h;
  o.lateral_accel = ay;
  return o;
}

double steady_state_yaw_gain(const VehicleParams& p, double v) {
  const double l = p.wheelbase();
  const double ku =
      p.mass / l *
      (p.lr / p.cornering_front - p.lf / p.cornering_rear);  // understeer gradient [rad/(m/s²)]
  return v / (l + ku * v * v);
}

}  // namespace tentacles
