#include "tentacles/vehicle.hpp"

#include <algorithm>
#include <cmath>

#include "tentacles/error.hpp"

namespace tentacles {

void validate(const VehicleParams& p) {
  require_positive("vehicle mass", p.mass);
  require_positive("vehicle yaw_inertia", p.yaw_inertia);
  require_positive("vehicle cornering_front", p.cornering_front);
  require_positive("vehicle cornering_rear", p.cornering_rear);
  require_positive("vehicle lf", p.lf);
  require_positive("vehicle lr", p.lr);
  require_positive("vehicle width", p.width);
  require_positive("vehicle length", p.length);
  require_positive("vehicle steer_max", p.steer_max);
  require_positive("vehicle steer_rate_max", p.steer_rate_max);
  require_positive("vehicle steer_time_constant", p.steer_time_constant);
  require_positive("vehicle accel_max", p.accel_max);
  require_positive("vehicle decel_max", p.decel_max);
  require_positive("vehicle speed_gain", p.speed_gain);
  require_non_negative("vehicle kinematic_below", p.kinematic_below);
  require_positive("vehicle step", p.step);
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
