#include "tentacles/sim/traffic.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "tentacles/agent/idm.hpp"
#include "tentacles/agent/idm.hpp"
#include "tentacles/sim/sensing.hpp"

namespace tentacles {

const FieldTable<TrafficParams>& traffic_fields() {
  using P = TrafficParams;
  using R = Rule;
  static const FieldTable<P> t{
      "traffic",
      {field("mode", &P::mode, "", "the other road users: replayed, or reacting by IDM"),
       field("min_gap", &P::min_gap, "m", "IDM standstill gap s0", R::positive()),
       field("headway", &P::headway, "s", "IDM time gap T", R::non_negative()),
       field("accel_max", &P::accel_max, "m/s^2", "IDM acceleration a, and its clamp",
             R::positive()),
       field("decel_max", &P::decel_max, "m/s^2", "IDM deceleration b, and its clamp",
             R::positive()),
       field("lookahead", &P::lookahead, "m", "how far ahead on its path a vehicle looks",
             R::positive()),
       field("period", &P::period, "s", "between traffic updates", R::positive())}};
  return t;
}

void validate(const TrafficParams& p) {
  check_fields(traffic_fields(), p);
}

namespace {

constexpr double kSampleStep = 0.5;  // [m] between the path points a leader is sought at
constexpr double kProjection = 5.0;  // [s] the straight run beyond the next update
constexpr double kAligned = 0.5;     // cos 60°: a vehicle ahead counts when it heads this way

}  // namespace

struct Traffic::Candidate {
  Obstacle shape;       // where it is at the update's time
  Vec2 velocity;        // [m/s]
  std::size_t vehicle;  // its index in vehicles_, or npos for the ego
  bool deviated;        // the ego, or a vehicle off its recording
  double radius;        // [m] around shape.center, for a quick reject
};

namespace {

// Where along the recording the vehicle is at t: segment and fraction, in time.
std::pair<std::size_t, double> recorded_segment(const std::vector<double>& times, double t) {
  if (t <= times.front()) return {0, 0.0};
  if (t >= times.back()) return {times.size() - 2, 1.0};
  const auto it = std::upper_bound(times.begin(), times.end(), t);
  const std::size_t i = static_cast<std::size_t>(it - times.begin()) - 1;
  return {i, (t - times[i]) / (times[i + 1] - times[i])};
}

IdmParams idm_of(const TrafficParams& p) {
  return {p.min_gap, p.headway, p.accel_max, p.decel_max};
}

}  // namespace

Pose2 Traffic::Vehicle::pose(double at) const {
  const double s = std::clamp(at, arc.front(), arc.back());
  auto it = std::upper_bound(arc.begin(), arc.end(), s);
  std::size_t i = it == arc.begin() ? 0 : static_cast<std::size_t>(it - arc.begin()) - 1;
  if (i + 1 >= arc.size()) i = arc.size() - 2;
  // Skip back over standing segments, whose length is zero.
  while (i > 0 && arc[i + 1] - arc[i] <= 0.0) --i;
  const double len = arc[i + 1] - arc[i];
  const double u = len > 0.0 ? std::clamp((s - arc[i]) / len, 0.0, 1.0) : 0.0;
  const Vec2 a = path[i], b = path[i + 1];
  const Vec2 p = a + u * (b - a);
  const double psi = headings.empty() ? std::atan2(b.y() - a.y(), b.x() - a.x())
                                      : lerp_angle(headings[i], headings[i + 1], u);
  return {p.x(), p.y(), psi};
}

Traffic::Traffic(const World& world, const TrafficParams& p, double duration)
    : p_(p), world_(world) {
  validate(p);
  if (p.mode == TrafficMode::recorded) return;
  for (std::size_t i = 0; i < world_.obstacles.size(); ++i) {
    Obstacle& o = world_.obstacles[i];
    if (!o.moving() || o.shape == Obstacle::Shape::polygon) continue;
    if (o.waypoints.empty()) {  // a constant velocity: a straight recording over the run
      const Vec2 end = o.center + o.velocity * duration;
      o.waypoints = {{0.0, o.center.x(), o.center.y()}, {duration, end.x(), end.y()}};
      if (o.shape == Obstacle::Shape::rectangle) o.waypoint_headings = {o.heading, o.heading};
    }
    if (o.waypoints.size() < 2) continue;
    Vehicle v;
    v.index = i;
    for (std::size_t k = 0; k < o.waypoints.size(); ++k) {
      const Vec2 q(o.waypoints[k][1], o.waypoints[k][2]);
      v.arc.push_back(v.path.empty() ? 0.0 : v.arc.back() + (q - v.path.back()).norm());
      v.path.push_back(q);
      v.times.push_back(o.waypoints[k][0]);
    }
    if (v.arc.back() < kSampleStep) continue;  // it stands: nothing to react with
    if (o.waypoint_headings.size() == o.waypoints.size()) v.headings = o.waypoint_headings;
    const bool circle = o.shape == Obstacle::Shape::circle;
    v.half_length = circle ? o.radius : 0.5 * o.length;
    v.half_width = circle ? o.radius : 0.5 * o.width;
    vehicles_.push_back(std::move(v));
  }
}

bool Traffic::due(double t) const {
  if (vehicles_.empty()) return false;
  const double k = t / p_.period;
  return std::abs(k - std::round(k)) < 1e-6;
}

int Traffic::reacting() const {
  return static_cast<int>(std::count_if(vehicles_.begin(), vehicles_.end(),
                                        [](const Vehicle& v) { return v.reacting; }));
}

std::vector<Traffic::Candidate> Traffic::candidates(double t, const EgoOutline& ego) const {
  std::vector<Candidate> out;
  Obstacle e;
  e.shape = Obstacle::Shape::polygon;
  e.points = ego.footprint;
  e.center = centroid(ego.footprint);
  double r = 0.0;
  for (const Vec2& q : ego.footprint) r = std::max(r, (q - e.center).norm());
  out.push_back({e, ego.velocity, static_cast<std::size_t>(-1), true, r});
  for (std::size_t k = 0; k < vehicles_.size(); ++k) {
    const Obstacle& o = world_.obstacles[vehicles_[k].index];
    if (!o.present_at(t)) continue;
    const Obstacle now = o.snapshot(t);
    const double radius = std::hypot(vehicles_[k].half_length, vehicles_[k].half_width);
    out.push_back({now, current_velocity(o, t), k, vehicles_[k].reacting, radius});
  }
  return out;
}

// The nearest candidate ahead on a vehicle's path from its front, within the lookahead: one
// whose shape comes within the vehicle's half width of the path. The ego counts whatever its
// heading; another vehicle when it heads along the path (crossing traffic is left to the
// recording), and only a deviated one when `deviated_only`.
Traffic::Leader Traffic::leader(const Vehicle& v, const std::vector<Candidate>& around,
                                bool deviated_only) const {
  const std::size_t self = static_cast<std::size_t>(&v - vehicles_.data());
  const Pose2 here = v.pose(v.s);
  std::vector<const Candidate*> near;
  for (const Candidate& c : around) {
    if (c.vehicle == self || (deviated_only && !c.deviated)) continue;
    if ((c.shape.center - Vec2(here.x, here.y)).norm() <= p_.lookahead + v.half_length + c.radius)
      near.push_back(&c);
  }
  if (near.empty()) return {};
  const double front = v.s + v.half_length, end = std::min(front + p_.lookahead, v.arc.back());
  for (double q = front; q <= end + 1e-9; q += kSampleStep) {
    const Pose2 at = v.pose(q);
    const Vec2 tangent(std::cos(at.psi), std::sin(at.psi));
    for (const Candidate* c : near) {
      const bool is_ego = c->vehicle == static_cast<std::size_t>(-1);
      if (!is_ego && c->shape.shape == Obstacle::Shape::rectangle &&
          std::cos(c->shape.heading - at.psi) < kAligned)
        continue;
      if (c->shape.distance({at.x, at.y}) <= v.half_width)
        return {q - front, c->velocity.dot(tangent)};
    }
  }
  return {};
}

void Traffic::advance(Vehicle& v, double t, const std::vector<Candidate>& around) {
  const std::vector<double>& T = v.times;
  const auto [i, u] = recorded_segment(T, t);
  const double rec_speed = (v.arc[i + 1] - v.arc[i]) / (T[i + 1] - T[i]);
  if (!v.reacting) {
    v.s = v.arc[i] + u * (v.arc[i + 1] - v.arc[i]);
    v.v = rec_speed;
    const Leader l = leader(v, around, true);
    if (!(l.gap < idm_desired_gap(idm_of(p_), v.v, v.v - l.speed))) return;
    v.reacting = true;  // from here on IDM drives it: its recording ends at t
    truncate(v, t);
  }
  const Leader l = leader(v, around, false);
  // Past its recording's end (it lags) it keeps the last recorded speed as its desired one.
  const double a = idm_accel(idm_of(p_), v.v, rec_speed, l.gap, l.speed);
  // nuPlan's forward Euler: progress by the current speed, then the speed by the acceleration.
  v.s = std::min(v.s + p_.period * v.v, v.arc.back());
  v.v = std::max(0.0, v.v + p_.period * a);
  rewrite(v, t + p_.period);
}

namespace {

// Drops an obstacle's waypoints after t.
void drop_after(Obstacle& o, double t) {
  const bool turns = o.waypoint_headings.size() == o.waypoints.size();
  while (!o.waypoints.empty() && o.waypoints.back()[0] > t + 1e-9) {
    o.waypoints.pop_back();
    if (turns) o.waypoint_headings.pop_back();
  }
}

}  // namespace

// Ends a vehicle's recording at t, where it is then (arc v.s).
void Traffic::truncate(const Vehicle& v, double t) {
  Obstacle& o = world_.obstacles[v.index];
  drop_after(o, t);
  if (o.waypoints.empty() || o.waypoints.back()[0] < t - 1e-9) push(v, t, v.s);
}

void Traffic::push(const Vehicle& v, double t, double s) {
  Obstacle& o = world_.obstacles[v.index];
  const bool turns = o.waypoint_headings.size() == o.waypoints.size();
  const Pose2 q = v.pose(s);
  o.waypoints.push_back({t, q.x, q.y});
  if (turns) o.waypoint_headings.push_back(q.psi);
}

// A reacting vehicle's waypoints: its past, where it is at t_next, and a straight run at its
// speed for kProjection seconds beyond; present until it reaches its path's end.
void Traffic::rewrite(const Vehicle& v, double t_next) {
  Obstacle& o = world_.obstacles[v.index];
  drop_after(o, t_next - p_.period);
  push(v, t_next, v.s);
  if (v.v > 0.0 && v.s < v.arc.back()) push(v, t_next + kProjection, v.s + v.v * kProjection);
  const double end = v.s < v.arc.back() - 0.05 ? t_next + p_.period : t_next;
  if (!o.present.empty()) o.present.back()[1] = std::max(o.present.back()[1], end);
}

void Traffic::update(double t, const EgoOutline& ego) {
  if (p_.mode == TrafficMode::recorded) return;
  const std::vector<Candidate> around = candidates(t, ego);
  for (Vehicle& v : vehicles_) {
    const Obstacle& o = world_.obstacles[v.index];
    if (t < v.times.front() - 1e-9 || !o.present_at(t)) continue;
    advance(v, t, around);
  }
}

}  // namespace tentacles
