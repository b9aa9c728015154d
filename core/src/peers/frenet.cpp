#include "tentacles/peers/frenet.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <numeric>

#include "tentacles/base/error.hpp"
#include "tentacles/base/stage_timer.hpp"
#include "tentacles/peers/polynomial.hpp"
#include "tentacles/peers/route.hpp"

namespace tentacles {

const FieldTable<FrenetParams>& frenet_fields() {
  using P = FrenetParams;
  using R = Rule;
  static const FieldTable<P> t{
      "frenet",
      {field("max_offset", &P::max_offset, "m", "end offsets from -max to +max", R::positive()),
       field("offsets", &P::offsets, "", "end offsets (odd: the route among them)",
             R::range(1, 201)),
       field("t_min", &P::t_min, "s", "shortest end time", R::positive()),
       field("t_max", &P::t_max, "s", "longest end time", R::positive()),
       field("times", &P::times, "", "end times", R::range(1, 50)),
       field("speeds", &P::speeds, "", "end speeds from 0 to the desired one", R::range(2, 50)),
       field("k_jerk", &P::k_jerk, "", "cost of the squared jerk's integral", R::non_negative()),
       field("k_time", &P::k_time, "", "cost of the end time", R::non_negative()),
       field("k_offset", &P::k_offset, "", "cost of the squared end offset", R::non_negative()),
       field("k_speed", &P::k_speed, "", "cost of the squared end speed's deviation",
             R::non_negative()),
       field("k_lat", &P::k_lat, "", "weight of the lateral cost", R::non_negative()),
       field("k_lon", &P::k_lon, "", "weight of the longitudinal cost", R::non_negative()),
       field("sample_step", &P::sample_step, "s", "between the points checked", R::positive()),
       field("margin", &P::margin, "m", "clearance beyond the car's circles", R::non_negative()),
       field("low_speed", &P::low_speed, "m/s", "below it the offset follows the arc",
             R::non_negative())}};
  return t;
}

void validate(const FrenetParams& p) {
  check_fields(frenet_fields(), p);
  if (p.offsets % 2 == 0) fail_value("frenet offsets", p.offsets, "must be odd");
  if (p.t_max < p.t_min) fail_value("frenet t_max", p.t_max, "must be >= t_min " + show(p.t_min));
}

namespace {

constexpr double kOnPlan = 0.25;         // [m] the car is on its plan
constexpr double kSplineStep = 0.5;      // [m] between the smooth reference line's samples
constexpr double kSpeedTolerance = 0.5;  // [m/s] over the maximum speed a candidate may go

std::vector<double> spaced(double lo, double hi, int n) {
  std::vector<double> v(static_cast<std::size_t>(n), lo);
  for (int k = 1; k < n; ++k) v[static_cast<std::size_t>(k)] = lo + (hi - lo) * k / (n - 1);
  return v;
}

// ∫₀ᵀ x⃛² dt by the samples' rectangle rule.
double jerk_cost(const Polynomial& p, double T, double h) {
  double j = 0.0;
  for (double t = 0.0; t < T - 1e-9; t += h) j += p.dddx(t) * p.dddx(t) * h;
  return j;
}

double theta_at(const TrackedPath& p, double s) {
  if (s >= p.s.back()) return p.theta.back();
  const auto it = std::upper_bound(p.s.begin(), p.s.end(), s);
  const std::size_t i = std::min<std::size_t>(
      p.s.size() - 2, static_cast<std::size_t>(std::max<long>(0, it - p.s.begin() - 1)));
  const double u = (s - p.s[i]) / std::max(p.s[i + 1] - p.s[i], 1e-12);
  return p.theta[i] + u * (p.theta[i + 1] - p.theta[i]);
}

// The car covered by three circles along its body: their centres from the CoG, and radius.
struct Circles {
  std::array<double, 3> along;
  double radius;
};
Circles circles(const VehicleParams& v) {
  const double centre = v.body_centre(), third = v.length / 3.0;
  return {{centre - third, centre, centre + third}, std::hypot(v.length / 6.0, v.width / 2.0)};
}

// The headings along sampled points, each segment's, carried over segments too short to tell
// (a car standing or creeping), from `start`; and the curvature between them.
void headings(const std::vector<Vec2>& pts, double start, std::vector<double>& theta,
              std::vector<double>& kappa) {
  theta.assign(pts.size(), start);
  kappa.assign(pts.size(), 0.0);
  double last = start, arc = 0.0;
  for (std::size_t k = 1; k < pts.size(); ++k) {
    const Vec2 d = pts[k] - pts[k - 1];
    arc += d.norm();
    if (arc >= 0.05) {
      const double h = last + std::remainder(std::atan2(d.y(), d.x()) - last, 2.0 * M_PI);
      kappa[k] = (h - last) / arc;
      last = h;
      arc = 0.0;
    }
    theta[k] = last;
  }
}

}  // namespace

FrenetAgent::FrenetAgent(const FrenetParams& params, const VehicleParams& vehicle,
                         const ControllerParams& controller, const SpeedPolicyParams& speed,
                         double lateral_accel_max, int controls_per_plan, const Mission& mission)
    : PeerAgent(vehicle, controller, controls_per_plan),
      p_((validate(params), params)),
      speed_(speed),
      lateral_accel_max_(lateral_accel_max),
      mission_(mission),
      reference_(
          ReferencePath{spline_through(mission_.reference.points, mission_.closed, kSplineStep)},
          mission_.closed),
      dt_(controller.period) {}

bool FrenetAgent::feasible(const FrenetTrajectory& c, double heading, double v_max) const {
  v_max = std::max(v_max, c.speed.front() + 1e-6);
  const double kappa_max = std::tan(vehicle_.steer_max) / vehicle_.wheelbase();
  std::vector<double> theta, kappa;
  headings(c.points, heading, theta, kappa);
  for (std::size_t k = 0; k < c.points.size(); ++k) {
    const double v = c.speed[k];
    if (v < -1e-6 || v > v_max || c.accel[k] > vehicle_.accel_max + 1e-9 ||
        c.accel[k] < -vehicle_.decel_max - 1e-9)
      return false;
    if (std::abs(kappa[k]) > kappa_max || v * v * std::abs(kappa[k]) > vehicle_.a_max) return false;
  }
  return true;
}

// Whether a blocked cell of the grid (taken at `pose`) lies inside the car's rectangle, grown
// by `margin`, at `centre` heading along `dir`; a blocked cell a moving object covers now is that
// object, which is checked where it will be instead.
bool FrenetAgent::grid_hit(const OccupancyGrid& grid, const Pose2& pose, const Vec2& centre,
                           const Vec2& dir, double margin, const Observation& obs) const {
  const GridSpec& g = grid.spec;
  const double hl = 0.5 * vehicle_.length + margin, hw = 0.5 * vehicle_.width + margin;
  const Vec2 l = pose.to_local(centre);
  const Vec2 ldir = pose.to_local(centre + dir) - l;
  const double r = std::hypot(hl, hw);
  const int x0 = static_cast<int>(std::floor((l.x() - r - g.origin_x) / g.resolution));
  const int x1 = static_cast<int>(std::floor((l.x() + r - g.origin_x) / g.resolution));
  const int y0 = static_cast<int>(std::floor((l.y() - r - g.origin_y) / g.resolution));
  const int y1 = static_cast<int>(std::floor((l.y() + r - g.origin_y) / g.resolution));
  if (x0 < 0 || y0 < 0 || x1 >= g.nx || y1 >= g.ny) return true;  // off the grid
  for (int iy = y0; iy <= y1; ++iy)
    for (int ix = x0; ix <= x1; ++ix) {
      if (grid.at(ix, iy) == Cell::free) continue;
      const Vec2 d =
          Vec2(g.origin_x + (ix + 0.5) * g.resolution, g.origin_y + (iy + 0.5) * g.resolution) - l;
      if (std::abs(d.dot(ldir)) > hl || std::abs(ldir.x() * d.y() - ldir.y() * d.x()) > hw)
        continue;
      const Vec2 w = pose.to_world(l + d);
      const bool mover = std::any_of(obs.objects.begin(), obs.objects.end(), [&](const auto& o) {
        return o.moving && o.shape.distance(w) <= g.resolution;
      });
      if (!mover) return true;
    }
  return false;
}

bool FrenetAgent::clear(const FrenetTrajectory& c, const Observation& obs,
                        const OccupancyGrid& grid, const Pose2& pose, double heading,
                        double margin) const {
  const Circles cc = circles(vehicle_);
  const double reach = cc.radius + margin;
  const double body = vehicle_.body_centre();
  std::vector<double> theta, kappa;
  headings(c.points, heading, theta, kappa);
  for (std::size_t k = 0; k < c.points.size(); ++k) {
    const double tau = static_cast<double>(k) * p_.sample_step;
    const Vec2 dir(std::cos(theta[k]), std::sin(theta[k]));
    if (grid_hit(grid, pose, c.points[k] + body * dir, dir, margin, obs)) return false;
    for (const ObservedObject& o : obs.objects) {
      if (!o.moving) continue;
      Obstacle at = o.shape;
      at.center += tau * o.velocity;
      for (Vec2& q : at.points) q += tau * o.velocity;
      for (const double a : cc.along)
        if (at.distance(c.points[k] + a * dir) <= reach) return false;
    }
  }
  return true;
}

namespace {

// The chosen trajectory as the path the controller tracks: its points at least 0.5 m apart (a
// stop bunches them, and the headings of short segments are noise), headings unwrapped, and
// curvature from their change; a trajectory that stands still gives the route.
TrackedPath tracked(const std::vector<Vec2>& points, const TrackedPath& route) {
  std::vector<Vec2> kept;
  for (const Vec2& q : points)
    if (kept.empty() || (q - kept.back()).norm() >= 0.5) kept.push_back(q);
  return kept.size() < 2 ? route : path_through(std::move(kept));
}

}  // namespace

// One sampled end state: the lateral quintic and the longitudinal quartic, and the cost.
struct FrenetCandidate {
  Polynomial lat, lon;
  double T, cost;
  double arc{0.0};  // > 0: at low speed the offset is a function of the arc from s0, over this
  double s0{0.0};
};

// The car's state along the route, where its candidates start, and their bounds.
struct FrenetStart {
  double s0, d0, ds0, dd0, dds0, dth;  // dth: the heading from the route's
  double dd_ds;                        // the offset's slope along the route
  double ddd0;                         // d̈ [m/s²]: the last plan's, where the car is on it
  double heading;                      // [rad] world frame
  double v_des, s_end;                 // [m/s] the desired speed; [m] no front beyond
  bool low_speed;
};

namespace {

// The candidate as the car would drive it to `horizon` [s]: world points, speeds and
// accelerations; past its end time it holds its end offset and speed, so that every candidate
// is checked as far ahead, whatever its end time.
FrenetTrajectory sampled(const FrenetCandidate& c, const TrackedPath& route, double h,
                         double horizon) {
  FrenetTrajectory out;
  out.cost = c.cost;
  const double s_T = c.lon.x(c.T), v_T = c.lon.dx(c.T);
  const double d_T = c.lat.x(c.arc > 0.0 ? c.arc : c.T);
  for (double t = 0.0; t <= std::max(c.T, horizon) + 1e-9; t += h) {
    const bool on = t <= c.T + 1e-9;
    const double s = on ? c.lon.x(t) : s_T + v_T * (t - c.T);
    const double ds = on ? c.lon.dx(t) : v_T;
    double d = on ? c.lat.x(t) : d_T, dd = on ? c.lat.dx(t) : 0.0;
    if (c.arc > 0.0) {
      const double u = std::clamp(s - c.s0, 0.0, c.arc);
      d = c.lat.x(u);
      dd = u < c.arc ? c.lat.dx(u) * ds : 0.0;
    }
    out.lateral_accel.push_back(c.arc > 0.0 || !on ? 0.0 : c.lat.ddx(t));
    const double th = theta_at(route, s);
    out.points.push_back(route.point_at(s) + d * Vec2(-std::sin(th), std::cos(th)));
    const double along = ds * (1.0 - route.kappa_at(s) * d);
    out.speed.push_back(std::copysign(std::hypot(along, dd), along));
  }
  out.accel.assign(out.speed.size(), 0.0);
  for (std::size_t k = 1; k < out.speed.size(); ++k)
    out.accel[k] = (out.speed[k] - out.speed[k - 1]) / h;
  if (out.accel.size() > 1) out.accel[0] = out.accel[1];
  return out;
}

}  // namespace

// Every end state's candidate and cost. At low speed the offset follows the arc, not the time,
// so that its curvature does not grow as the speed falls (Werling's low-speed trajectories).
std::vector<FrenetCandidate> FrenetAgent::candidates(const FrenetStart& a) const {
  std::vector<FrenetCandidate> all;
  for (const double T : spaced(p_.t_min, p_.t_max, p_.times)) {
    std::vector<std::pair<Polynomial, double>> lons;  // with their cost
    for (const double v1 : spaced(0.0, a.v_des, p_.speeds)) {
      const Polynomial lon = quartic(a.s0, a.ds0, a.dds0, v1, 0.0, T);
      if (lon.x(T) + v1 * (p_.t_max - T) > a.s_end) continue;
      lons.emplace_back(lon, p_.k_jerk * jerk_cost(lon, T, p_.sample_step) + p_.k_time * T +
                                 p_.k_speed * (v1 - a.v_des) * (v1 - a.v_des));
    }
    // Werling's stopping: a quintic to a standstill at the route's end, once it is within reach.
    if (a.s_end - a.s0 < a.v_des * p_.t_max) {
      const Polynomial stop = quintic(a.s0, a.ds0, a.dds0, a.s_end, 0.0, 0.0, T);
      lons.emplace_back(stop, p_.k_jerk * jerk_cost(stop, T, p_.sample_step) + p_.k_time * T);
    }
    for (const auto& [lon, c_lon] : lons) {
      const double arc = lon.x(T) - a.s0;
      for (const double d1 : spaced(-p_.max_offset, p_.max_offset, p_.offsets)) {
        FrenetCandidate c{{}, lon, T, 0.0};
        double c_lat = p_.k_time * T + p_.k_offset * d1 * d1;
        if (a.low_speed && arc <= 0.5) {
          // Barely moving: a car does not move sideways, it keeps its offset.
          c.lat = quintic(a.d0, 0.0, 0.0, a.d0, 0.0, 0.0, T);
        } else if (a.low_speed) {
          c.arc = arc;
          c.s0 = a.s0;
          c.lat = quintic(a.d0, a.dd_ds, 0.0, d1, 0.0, 0.0, arc);
          c_lat += p_.k_jerk * jerk_cost(c.lat, arc, arc / 50.0);
        } else {
          c.lat = quintic(a.d0, a.dd0, a.ddd0, d1, 0.0, 0.0, T);
          c_lat += p_.k_jerk * jerk_cost(c.lat, T, p_.sample_step);
        }
        c.cost = p_.k_lat * c_lat + p_.k_lon * c_lon;
        all.push_back(c);
      }
    }
  }
  return all;
}

// Where the candidates start: the last plan's state at this time where the car is on it (within
// kOnPlan: Werling's replanning from the planned state, which keeps one plan's intent in the next),
// else the car's own, along the route.
FrenetStart FrenetAgent::start_state(const VehicleState& st, const TrackedPath& route,
                                     double v_des) const {
  Vec2 p(st.x, st.y);
  double heading = st.psi + st.beta(), v = std::hypot(st.vx, st.vy), a = st.accel, dd_dt2 = 0.0;
  const std::size_t k = static_cast<std::size_t>(std::lround(since_plan_ / p_.sample_step));
  if (!braking_ && k + 1 < chosen_.points.size() && (chosen_.points[k] - p).norm() < kOnPlan) {
    const Vec2 d = chosen_.points[k + 1] - chosen_.points[k];
    p = chosen_.points[k];
    if (d.norm() > 0.05) heading = std::atan2(d.y(), d.x());
    v = std::max(0.0, chosen_.speed[k]);
    a = chosen_.accel[k];
    dd_dt2 = chosen_.lateral_accel[k];
  }
  // A car standing still does not keep decelerating: a braked stop leaves st.accel at the brake's.
  if (v < 0.1) a = std::max(a, 0.0);
  const TrackedPath::Projection at = route.project(p);
  const double dth = std::remainder(heading - at.heading, 2.0 * M_PI);
  // The end of an open route stands like a wall: no candidate's front goes past it.
  const double front = vehicle_.front();
  const double s_end = route.s.back() - (mission_.closed ? 0.0 : front);
  // Werling's Cartesian-to-Frenet state: off a bending route an arc length of the route is not
  // one of the car's, by the factor 1 - kappa_r d.
  const double scale = std::max(0.1, 1.0 - route.kappa_at(at.s) * at.e);
  return {at.s,
          at.e,
          v * std::cos(dth) / scale,
          v * std::sin(dth),
          a,
          dth,
          scale * std::tan(std::clamp(dth, -1.0, 1.0)),
          dd_dt2,
          heading,
          v_des,
          s_end,
          v < p_.low_speed};
}

// [m/s] the speed at which the route's sharpest bend within `reach` metres of s0 is driven at
// the comfortable lateral acceleration (its curvature over 5 m spans, so that a polyline's kinks
// do not count); INFINITY on a straight route.
double FrenetAgent::curve_speed(const TrackedPath& route, double s0, double reach) const {
  double kappa = 0.0;
  for (double s = s0; s + 5.0 <= std::min(s0 + reach, route.s.back()); s += 1.0)
    kappa = std::max(kappa, std::abs(theta_at(route, s + 5.0) - theta_at(route, s)) / 5.0);
  return kappa > 0.0 ? std::sqrt(lateral_accel_max_ / kappa) : INFINITY;
}

// Every plan period: the car's Frenet state along the route, every end state's candidate and
// cost, and in order of cost the first feasible and clear one.
void FrenetAgent::plan(const Observation& obs) {
  const auto t0 = std::chrono::steady_clock::now();
  const VehicleState& st = obs.ego;
  const Pose2 pose{st.x, st.y, st.psi};
  const double s_ref = reference_.project({st.x, st.y}).s;
  const double v_des = std::min({mission_.target_speed, mission_.speed_limit,
                                 zone_limit(speed_, mission_.speed_zones, s_ref)});
  const double v = std::hypot(st.vx, st.vy);
  const double ahead = std::max(30.0, std::max(v_des, v) * p_.t_max + 20.0);
  const TrackedPath route = route_window(reference_, pose, 10.0, ahead);
  const FrenetStart start = start_state(
      st, route,
      std::min(v_des,
               curve_speed(route, route.project({st.x, st.y}).s, std::max(v_des, v) * p_.t_max)));
  const double heading = start.heading;
  // Werling's maximum speed: the desired one with a tolerance; without it a quartic leaving a
  // bend at full acceleration overshoots, and each replan from the plan's state carries the
  // overshoot on. A car faster already (a bend ahead) may keep its speed, not gain.
  const double v_max = start.v_des + kSpeedTolerance;
  std::vector<FrenetCandidate> all = candidates(start);
  std::sort(all.begin(), all.end(),
            [](const FrenetCandidate& a, const FrenetCandidate& b) { return a.cost < b.cost; });
  const GridSpec& spec = obs.grid->spec();
  const int half = static_cast<int>(std::ceil((ahead + 10.0) / spec.resolution));
  const int cx = static_cast<int>(std::floor(-spec.origin_x / spec.resolution));
  const int cy = static_cast<int>(std::floor(-spec.origin_y / spec.resolution));
  const OccupancyGrid& grid =
      obs.grid->sense(CellBox{cx - half, cy - half, cx + half, cy + half}.clipped(spec));
  // The margin where any candidate keeps it, else none (the car may stand within it already).
  braking_ = true;
  std::vector<FrenetTrajectory> drivable;
  for (const FrenetCandidate& c : all) {
    FrenetTrajectory tr = sampled(c, route, p_.sample_step, p_.t_max);
    if (feasible(tr, heading, v_max)) drivable.push_back(std::move(tr));
  }
  for (const double margin : {p_.margin, 0.0}) {
    for (FrenetTrajectory& tr : drivable) {
      if (!clear(tr, obs, grid, pose, heading, margin)) continue;
      chosen_ = std::move(tr);
      braking_ = false;
      break;
    }
    if (!braking_ || margin == 0.0) break;
  }
  if (!braking_) record_.path = tracked(chosen_.points, route);
  if (record_.path.points.size() < 2) record_.path = route;
  since_plan_ = 0.0;
  record_.latencies_us.push_back(microseconds_since(t0));
  record_.candidates = all.size();
}

Command FrenetAgent::step(const Observation& obs) {
  Command cmd = steer(obs);
  if (braking_) {
    cmd.brake = vehicle_.decel_max;
    cmd.speed_reason = SpeedReason::fallback;
    cmd.steer_reason = SteerReason::fallback;
  } else {
    // The trajectory's speed and acceleration one control step on, fed forward.
    const double u = std::min((since_plan_ + dt_) / p_.sample_step,
                              static_cast<double>(chosen_.speed.size() - 1));
    const std::size_t k = static_cast<std::size_t>(u);
    const std::size_t k1 = std::min(k + 1, chosen_.speed.size() - 1);
    const double w = u - static_cast<double>(k);
    const double v_ref =
        std::max(0.0, chosen_.speed[k] + w * (chosen_.speed[k1] - chosen_.speed[k]));
    const double a_ref = k1 == k ? 0.0 : chosen_.accel[k1];
    cmd.v_cmd = v_ref;
    cmd.speed = std::max(0.0, v_ref + a_ref / vehicle_.speed_gain);
  }
  since_plan_ += dt_;
  ++steps_;
  return cmd;
}

}  // namespace tentacles
