#include "tentacles/agent/vehicle.hpp"

#include <algorithm>
#include <cmath>

#include "tentacles/base/error.hpp"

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
       field("accel_time_constant", &P::accel_time_constant, "s",
             "longitudinal actuator lag (0: none)", R::non_negative()),
       field("kinematic_below", &P::kinematic_below, "m/s", "kinematic model below this speed",
             R::non_negative()),
       field("kinematic_only", &P::kinematic_only, "", "the kinematic model at every speed"),
       field("step", &P::step, "s", "RK4 step, <= 0.02 s", R::positive()),
       field("model", &P::model, "", "dynamic (the project's car) or ks (CommonRoad's KS)"),
       field("commonroad_type", &P::commonroad_type, "",
             "the CommonRoad vehicle type this car is (1, 2, 3; 0: none)", R::range(0, 3)),
       field("a_max", &P::a_max, "m/s^2", "ks: friction circle and acceleration bound",
             R::positive()),
       field("v_switch", &P::v_switch, "m/s", "ks: above it the drive limit is a_max v_switch/v",
             R::positive()),
       field("speed_min", &P::speed_min, "m/s", "ks: lowest speed", R::range(-100, 0)),
       field("speed_max", &P::speed_max, "m/s", "ks: highest speed", R::positive())}};
  return t;
}

void validate(const VehicleParams& p) {
  check_fields(vehicle_fields(), p);
  if (p.step > 0.02) fail_value("vehicle step", p.step, "must be <= 0.02 s");
}

double ks_steering_rate(const VehicleParams& p, double steer, double u1) {
  if ((steer <= -p.steer_max && u1 <= 0.0) || (steer >= p.steer_max && u1 >= 0.0)) return 0.0;
  return std::clamp(u1, -p.steer_rate_max, p.steer_rate_max);
}

double ks_acceleration(const VehicleParams& p, double v, double u2) {
  const double up = v > p.v_switch ? p.a_max * p.v_switch / v : p.a_max;
  if ((v <= p.speed_min && u2 <= 0.0) || (v >= p.speed_max && u2 >= 0.0)) return 0.0;
  return std::clamp(u2, -p.a_max, up);
}

double VehicleState::beta() const {
  return std::atan2(vy, std::max(std::abs(vx), 1e-3));
}

namespace {

// Dynamic single track, linear tyres: αf = δ − (vy + lf r)/vx, αr = −(vy − lr r)/vx. The lateral
// speed's and yaw rate's derivatives (and ay) need no trigonometry: only the planar ones do.
struct Lateral {
  double vy, r, ay;
};
Lateral lateral(double vy, double r, double steer, double vx, const VehicleParams& p) {
  const double af = steer - (vy + p.lf * r) / vx;
  const double ar = -(vy - p.lr * r) / vx;
  const double fyf = p.cornering_front * af, fyr = p.cornering_rear * ar;
  const double ay = (fyf + fyr) / p.mass;
  return {ay - vx * r, (p.lf * fyf - p.lr * fyr) / p.yaw_inertia, ay};
}

struct Heading {
  double c, s;  // cos ψ, sin ψ
};
Heading heading(double psi) {
  return {std::cos(psi), std::sin(psi)};
}

KsState ks_derivative(const KsState& x, double u1, double u2, const VehicleParams& p) {
  return {x[3] * std::cos(x[4]), x[3] * std::sin(x[4]), ks_steering_rate(p, x[2], u1),
          ks_acceleration(p, x[3], u2), x[3] * std::tan(x[2]) / p.wheelbase()};
}

KsState ks_rk4(const KsState& x, double u1, double u2, double h, const VehicleParams& p) {
  auto add = [](const KsState& a, const KsState& d, double w) {
    KsState o;
    for (std::size_t i = 0; i < a.size(); ++i) o[i] = a[i] + w * d[i];
    return o;
  };
  const KsState k1 = ks_derivative(x, u1, u2, p);
  const KsState k2 = ks_derivative(add(x, k1, 0.5 * h), u1, u2, p);
  const KsState k3 = ks_derivative(add(x, k2, 0.5 * h), u1, u2, p);
  const KsState k4 = ks_derivative(add(x, k3, h), u1, u2, p);
  KsState o;
  for (std::size_t i = 0; i < x.size(); ++i)
    o[i] = x[i] + h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
  return o;
}

// The longitudinal actuator over one step: the demanded acceleration (the speed tracking's, or
// the brake's), within the car's limits, reached through the first-order lag from `applied`.
double actuated_accel(const VehicleParams& p, double applied, double v, double speed_target,
                      double decel) {
  // A brake acts against the motion, reversing too.
  double a = decel > 0.0 ? (v < 0.0 ? decel : -decel) : p.speed_gain * (speed_target - v);
  a = std::clamp(a, -p.decel_max, p.accel_max);
  if (p.accel_time_constant > 0.0)
    a = applied + (a - applied) * (1.0 - std::exp(-p.step / p.accel_time_constant));
  return a;
}

// The acceleration a over a step h, but that the speed v does not cross zero: driving forward
// the car stops, and does not reverse (a speed target below zero only brakes harder); in reverse
// (the recovery, recovery.hpp) it does not drive forward, and out of it, it comes to a stop.
double stop_at_zero(double a, double v, double h, bool reverse) {
  const double next = v + a * h;
  if (reverse) return next > 0.0 ? -v / h : a;
  if (v < 0.0) return next > 0.0 ? -v / h : std::max(a, 0.0);
  return next < 0.0 ? -v / h : a;
}

// One step of CommonRoad's KS model, the inputs held over it and saturated to the model's bounds:
// the steering actuator's rate, and the speed tracking's acceleration within what the friction
// circle leaves beside the lateral acceleration (and a steering angle that keeps that inside it).
VehicleState step_ks(const VehicleState& s, const VehicleParams& p, double steer_cmd,
                     double speed_target, double decel, bool reverse) {
  const double h = p.step, l = p.wheelbase(), v = s.vx;
  double cmd = std::clamp(steer_cmd, -p.steer_max, p.steer_max);
  if (v > 0.1) {
    const double grip = std::atan(0.98 * p.a_max * l / (v * v));
    cmd = std::clamp(cmd, -grip, grip);
  }
  const double u1 = ks_steering_rate(p, s.steer, (cmd - s.steer) / p.steer_time_constant);
  double a = actuated_accel(p, s.accel, v, speed_target, decel);
  const double lat = v * v * std::tan(s.steer) / l;
  const double room = std::sqrt(std::max(0.0, p.a_max * p.a_max - lat * lat));
  a = ks_acceleration(p, v, std::clamp(a, -room, room));
  a = stop_at_zero(a, v, h, reverse);
  const double c = std::cos(s.psi), sn = std::sin(s.psi);
  const KsState x = ks_rk4({s.x - p.lr * c, s.y - p.lr * sn, s.steer, v, s.psi}, u1, a, h, p);
  VehicleState o = s;
  o.x = x[0] + p.lr * std::cos(x[4]);
  o.y = x[1] + p.lr * std::sin(x[4]);
  o.steer = x[2];
  o.vx = x[3];
  o.psi = x[4];
  o.vy = 0.0;
  o.yaw_rate = x[3] * std::tan(x[2]) / l;
  o.accel = a;
  o.lateral_accel = x[3] * o.yaw_rate;
  return o;
}

}  // namespace

KsState ks_integrate(const KsState& x, double u1, double u2, double duration, int steps,
                     const VehicleParams& p) {
  KsState o = x;
  for (int i = 0; i < steps; ++i) o = ks_rk4(o, u1, u2, duration / steps, p);
  return o;
}

VehicleState step_vehicle(const VehicleState& s0, const VehicleParams& p, double steer_cmd,
                          double speed_target, double decel, bool reverse) {
  if (p.model == VehicleModel::ks) return step_ks(s0, p, steer_cmd, speed_target, decel, reverse);
  const double h = p.step;
  VehicleState s = s0;
  // Steering actuator: first-order lag toward the clamped command, rate-limited.
  const double cmd = std::clamp(steer_cmd, -p.steer_max, p.steer_max);
  const double rate =
      std::clamp((cmd - s.steer) / p.steer_time_constant, -p.steer_rate_max, p.steer_rate_max);
  s.steer = std::clamp(s.steer + rate * h, -p.steer_max, p.steer_max);
  // Speed: proportional tracking within the limits; a braking command overrides it.
  double a = actuated_accel(p, s.accel, s.vx, speed_target, decel);
  a = stop_at_zero(a, s.vx, h, reverse);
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
  // RK4 on the lateral and planar states, the longitudinal speed held over the step. Each
  // stage's heading is known one stage ahead of its lateral state (ψ̇ is the yaw rate), so its
  // cosine and sine are taken while the lateral chain runs; the values are those of four plain
  // stages.
  const double vx = s.vx, hh = 0.5 * h;
  const Heading q1 = heading(s.psi);
  const Heading q2 = heading(s.psi + hh * s.yaw_rate);
  const Lateral l1 = lateral(s.vy, s.yaw_rate, s.steer, vx, p);
  const double vy2 = s.vy + hh * l1.vy, r2 = s.yaw_rate + hh * l1.r;
  const Heading q3 = heading(s.psi + hh * r2);
  const Lateral l2 = lateral(vy2, r2, s.steer, vx, p);
  const double vy3 = s.vy + hh * l2.vy, r3 = s.yaw_rate + hh * l2.r;
  const Heading q4 = heading(s.psi + h * r3);
  const Lateral l3 = lateral(vy3, r3, s.steer, vx, p);
  const double vy4 = s.vy + h * l3.vy, r4 = s.yaw_rate + h * l3.r;
  const Lateral l4 = lateral(vy4, r4, s.steer, vx, p);
  auto dx = [&](const Heading& q, double vy) { return vx * q.c - vy * q.s; };
  auto dy = [&](const Heading& q, double vy) { return vx * q.s + vy * q.c; };
  const double sx = dx(q1, s.vy) + 2 * dx(q2, vy2) + 2 * dx(q3, vy3) + dx(q4, vy4);
  const double sy = dy(q1, s.vy) + 2 * dy(q2, vy2) + 2 * dy(q3, vy3) + dy(q4, vy4);
  const double w = h / 6.0;
  VehicleState o = s;
  o.x += w * sx;
  o.y += w * sy;
  o.psi += w * (s.yaw_rate + 2 * r2 + 2 * r3 + r4);
  o.vy += w * (l1.vy + 2 * l2.vy + 2 * l3.vy + l4.vy);
  o.yaw_rate += w * (l1.r + 2 * l2.r + 2 * l3.r + l4.r);
  o.vx = s.vx + a * h;
  o.lateral_accel = l1.ay;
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
