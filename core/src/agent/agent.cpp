#include "tentacles/agent/agent.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <map>
#include <numbers>
#include <tuple>

#include "tentacles/agent/fallback_brake.hpp"
#include "tentacles/base/error.hpp"
#include "tentacles/base/stage_timer.hpp"

namespace tentacles {

const FieldTable<ReferenceWindow>& window_fields() {
  using P = ReferenceWindow;
  using R = Rule;
  static const FieldTable<P> t{
      "reference_window",
      {field("behind", &P::behind, "m", "the reference window reaches this far back",
             R::non_negative()),
       field("ahead_speed", &P::ahead_speed, "m/s",
             "and ahead t0 times this (the tentacle length at this speed) ...", R::positive()),
       field("ahead_margin", &P::ahead_margin, "m", "... plus this", R::non_negative())}};
  return t;
}

void validate(const AgentParams& p) {
  validate(p.fan);
  validate(p.planner);
  validate(p.vehicle);
  validate(p.controller);
  validate(p.prediction);
  validate(p.speed);
  validate(p.offset);
  validate(p.recovery);
  check_fields(window_fields(), p.window);
  if (!(p.plan_period > 0.0)) fail_value("plan_period", p.plan_period, "must be > 0");
  if (p.controller.period < p.vehicle.step)
    fail_value("controller period", p.controller.period,
               "must be >= the vehicle step " + show(p.vehicle.step));
}

// The tentacles chosen so far, sampled every 0.25 m for tracking: a run keeps choosing the same
// few tentacles of the same bins, and sampling one costs more than the rest of its cycle. A fan
// is a function of its speed and steering within a run (one family and parameter set).
struct Agent::Samples {
  const SampledPath& get(const Fan& fan, int index) {
    const Key key{fan.speed, fan.steer, index};
    auto it = cache.find(key);
    if (it != cache.end()) return it->second;
    if (cache.size() >= kMaxEntries) cache.clear();
    return cache.emplace(key, sample(fan.tentacles[index].path, 0.25)).first->second;
  }

  using Key = std::tuple<double, double, int>;
  static constexpr std::size_t kMaxEntries = 512;  // at most ~8 MB of samples
  std::map<Key, SampledPath> cache;
};

int control_steps_per_plan(const AgentParams& p) {
  return std::max(1, static_cast<int>(std::lround(p.plan_period / p.controller.period)));
}

int vehicle_steps_per_control(const AgentParams& p) {
  return std::max(1, static_cast<int>(std::lround(p.controller.period / p.vehicle.step)));
}

double control_period(const AgentParams& p) {
  return vehicle_steps_per_control(p) * p.vehicle.step;
}

Agent::Agent(const AgentParams& params, const Mission& mission, const GridSpec& grid,
             std::shared_ptr<FanTables> tables)
    : p_((validate(params), params)),
      mission_(mission),
      planner_(p_.family, p_.fan, p_.planner, grid, p_.engine, std::move(tables)),
      reference_(mission_.reference, mission_.closed),
      offset_(p_.offset),
      lanes_(mission_.lanelets),
      adaptive_(p_.speed.mode == SpeedMode::adaptive),
      velocity_frame_(p_.controller.path_frame == PathFrame::velocity),
      controls_per_plan_(control_steps_per_plan(p_)),
      dt_(control_period(p_)),
      samples_(std::make_shared<Samples>()) {}

void Agent::time_stages(StageTimer* timer, StageSeconds* stages) {
  timer_ = timer ? timer : &own_timer_;
  stages_ = stages ? stages : &own_stages_;
}

Command Agent::step(const Observation& obs) {
  if (!obs.grid) throw std::invalid_argument("Agent::step: the observation has no grid");
  const VehicleState& st = obs.ego;
  if (steps_ == 0) profile_ = {st.vx, 0.0};  // the speed command starts from the car's speed
  // Where the car is along the reference: for the speed policy's limits and the window.
  const Polyline::Projection near = reference_.project({st.x, st.y});
  record_.latencies_us.clear();
  record_.candidates = 0;
  record_.planned = plans_next();
  if (record_.planned) plan(obs, near);
  timer_->lap(stages_->measure);
  const TrackedPath::Projection proj = record_.path.project({st.x, st.y});
  Command cmd;
  cmd.steer = steering_command(p_.controller, p_.vehicle, st, record_.path, proj);
  record_.tracking_error = proj.e;
  timer_->lap(stages_->track);
  const Decision& d = record_.decision;
  cmd.brake = fallback_brake(d, p_.vehicle);
  if (d.fallback && adaptive_) {
    // The brake leads, its onset jerk-limited; the profile goes on from where it leaves the car
    // (standing, after a reverse).
    profile_.speed = std::max(0.0, st.vx);
    const double ramp = emergency_ ? INFINITY : p_.speed.brake_jerk_max * dt_;
    profile_.accel = std::max(profile_.accel - ramp, -brake_);
    cmd.brake = std::max(0.0, -profile_.accel);
  } else if (!d.fallback) {
    profile_.step(p_.speed, record_.speed, dt_);
  }
  cmd.v_cmd = adaptive_ ? profile_.speed : mission_.target_speed;
  cmd.speed = adaptive_ ? profile_.vehicle_target(p_.vehicle.speed_gain) : cmd.v_cmd;
  cmd.speed_reason = d.fallback ? SpeedReason::fallback : record_.speed.reason;
  cmd.steer_reason = d.fallback ? SteerReason::fallback : SteerReason::tentacle;
  if (phase_ != RecoveryPhase::none) reverse(st, cmd);
  ++steps_;
  return cmd;
}

// Plans at the car's place `near` on the reference.
void Agent::plan(const Observation& obs, const Polyline::Projection& near) {
  const double s = near.s;
  const VehicleState& st = obs.ego;
  const Pose2 pose{st.x, st.y, st.psi};
  const double v = std::clamp(st.vx, 0.0, p_.fan.speed_max);
  const double steer = std::clamp(st.steer, -p_.fan.steer_max, p_.fan.steer_max);
  // The grid is asked for only where the planner reads it (the decision is the same, tested).
  const CellBox reach = planner_.reach(v, steer);
  const CellBox region = p_.rasterize_full ? CellBox::all(obs.grid->spec()) : reach;
  const BitGrid& bits = sense(obs, region, v);
  // The offset reads the planner's cells only, however much of the grid was filled.
  const ReferenceWindow& w = p_.window;
  const ReferencePath window =
      reference_.local_window(pose, w.behind, p_.fan.t0 * w.ahead_speed + w.ahead_margin);
  const ReferencePath local =
      offset_.apply(window, bits, reach, obs.objects, pose, zone_dc(p_.family, p_.fan, v),
                    tentacle_length(p_.fan, v));
  record_.decision = timed(bits, v, steer, local);
  record_.searched = false;
  if (p_.record_cycles) record_.fan = planner_.fan();
  record_.path = chosen_path(st, record_.decision);
  double searched = INFINITY;  // the speed the search found navigable
  if (adaptive_ && record_.decision.fallback) searched = search(obs, v, steer, region, local);
  if (!adaptive_)
    record_.speed = {mission_.target_speed, SpeedReason::target};
  else if (record_.decision.fallback)
    record_.speed = {0.0, SpeedReason::fallback};
  else if (record_.searched)
    record_.speed = searched_speed(bounds(obs, s, v, searched));
  else {
    SpeedBounds b = bounds(obs, s, v, INFINITY);
    const Decision& d = record_.decision;
    const auto& free = d.chosen_free();
    // The fan stays navigable while Lc fits the chosen tentacle's free length: a command above it
    // blocks the fan and the search below brakes it back, a limit cycle behind a lead car.
    if (free) b.navigable = navigable_speed(p_.fan, *free);
    record_.speed =
        adaptive_speed(p_.speed, b, d, record_.path, local, v, p_.fan.lateral_accel_max);
  }
  if (adaptive_ && record_.decision.fallback) {
    brake_ = planned_brake(record_.decision, v);
    // The paper's brake built up at the jerk limit would not stop in time (or the paper's own is
    // at its cap): brake at once.
    emergency_ = record_.decision.deceleration_capped ||
                 brake_ > fallback_brake(record_.decision, p_.vehicle) + 1e-9;
  }
  if (adaptive_) phase_ = recover(obs, near.heading, region);
  timer_->lap(stages_->policy);
}

// The recovery's phase after this plan: the grid behind the car is sensed only while standing
// blocked or reversing.
RecoveryPhase Agent::recover(const Observation& obs, double heading, CellBox region) {
  const RecoveryParams& rp = p_.recovery;
  const double error = std::remainder(heading - obs.ego.psi, 2.0 * std::numbers::pi);
  bool sensed = false;
  auto clear = [&](double steer, double distance) {
    if (!sensed) {
      region.include(reverse_region(obs.grid->spec(), p_.vehicle, rp.distance, rp.clearance));
      sense(obs, region, std::max(0.0, obs.ego.vx));
      sensed = true;
    }
    return reverse_clear(bits_, p_.vehicle, steer, distance, rp.clearance);
  };
  const Vec2 here(obs.ego.x, obs.ego.y);
  const bool blocked = record_.decision.fallback &&
                       std::none_of(mission_.goal_areas.begin(), mission_.goal_areas.end(),
                                    [&](const auto& a) { return point_in_polygon(a, here); });
  return recovery_.update(rp, obs, blocked, error, p_.vehicle.steer_max, p_.plan_period, clear);
}

// The recovery's command: the wheels to the manoeuvre's angle, standing, then back at its speed.
// The speed command starts again from the car's speed once it ends.
void Agent::reverse(const VehicleState& st, Command& cmd) {
  cmd.steer = recovery_.steer();
  cmd.reverse = phase_ == RecoveryPhase::reverse;
  cmd.speed = cmd.reverse ? -p_.recovery.speed : 0.0;
  cmd.v_cmd = cmd.speed;
  cmd.brake = 0.0;
  cmd.speed_reason = SpeedReason::recovery;
  cmd.steer_reason = SteerReason::recovery;
  profile_ = {std::max(0.0, st.vx), 0.0};
}

// The target (lowered to the speed searched), the limit at s, and the speed of a faster car
// closing in from behind, which the command keeps up with.
SpeedBounds Agent::bounds(const Observation& obs, double s, double v, double searched) const {
  SpeedBounds b;
  b.limit = std::min(mission_.speed_limit, zone_limit(p_.speed, mission_.speed_zones, s));
  b.target = mission_.target_speed;
  if (std::isfinite(
          mission_.goal_s)) {  // a goal area: the target re-timed to reach it in its window
    const double v_goal = schedule_speed(mission_.goal_s - s, obs.t, mission_.goal_t_start,
                                         mission_.goal_t_end, p_.plan_period);
    if (std::isfinite(v_goal)) b.target = v_goal;
  }
  const Pose2 pose{obs.ego.x, obs.ego.y, obs.ego.psi};
  if (p_.speed.rear_range > 0.0)
    b.rear = closing_from_behind(obs.objects, pose, v, p_.speed.rear_range);
  b.target = std::min(b.target, searched);
  b.lag = p_.vehicle.accel_time_constant;
  return b;
}

// The packed ego grid inside `region`, predicted objects added (valid until the next call). Only
// the rows of this region and the last one changed: only they are repacked.
const BitGrid& Agent::sense(const Observation& obs, const CellBox& region, double v) {
  timer_->lap(stages_->policy);
  CellBox rows = obs.grid->filled();  // the last call's cells, and below this one's
  OccupancyGrid& g = obs.grid->sense(region);
  timer_->lap(stages_->sense);
  const Pose2 pose{obs.ego.x, obs.ego.y, obs.ego.psi};
  const EgoReach reach{v, p_.vehicle.accel_max, p_.prediction.reach_margin};
  add_predicted_obstacles(g, obs, pose, region, p_.prediction, reach, lanes_);
  timer_->lap(stages_->predict);
  if (bits_.words.empty()) {
    bits_ = pack(g);
  } else {
    rows.include(obs.grid->filled());
    repack_rows(g, rows.iy0, rows.iy1, bits_);
  }
  timer_->lap(stages_->pack);
  return bits_;
}

// Runs one planning call, its time kept as a planning latency.
Decision Agent::timed(const BitGrid& bits, double v, double steer, const ReferencePath& local) {
  timer_->lap(stages_->policy);
  const auto t0 = std::chrono::steady_clock::now();
  Decision d = planner_.plan(bits, v, steer, local);
  record_.latencies_us.push_back(microseconds_since(t0));
  record_.candidates += planner_.fan().tentacles.size();
  timer_->lap(stages_->plan);
  return d;
}

// Nothing navigable at v: the lower speeds, highest first, down to the creep speed, on a grid
// that holds every one of their reaches. The first navigable one is taken, and the speed command
// falls toward it (the speed returned); none leaves the fallback decision and its path (the
// paper's brake) and returns INFINITY.
double Agent::search(const Observation& obs, double v, double steer, CellBox region,
                     const ReferencePath& local) {
  const SpeedPolicyParams& sp = p_.speed;
  std::vector<double> speeds;
  for (double s = v - sp.search_step; s > sp.creep_speed + 1e-9; s -= sp.search_step)
    speeds.push_back(s);
  if (v > sp.creep_speed + 1e-9) speeds.push_back(sp.creep_speed);
  if (speeds.empty()) return INFINITY;
  for (const double s : speeds) region.include(planner_.reach(s, steer));
  const BitGrid& wide = sense(obs, region, v);  // the reach of the fastest: a superset
  for (const double s : speeds) {
    Decision d = timed(wide, s, steer, local);
    if (d.fallback) continue;
    record_.decision = std::move(d);
    record_.path = chosen_path(obs.ego, record_.decision);
    record_.searched = true;
    if (p_.record_cycles) record_.fan = planner_.fan();
    return s;
  }
  return INFINITY;
}

// The adaptive policy's fallback brake: the paper's, raised for the time it takes to build up
// (the vehicle's lag, the jerk ramp from the command's acceleration now), so that it still
// stops where the paper's would.
double Agent::planned_brake(const Decision& d, double v) const {
  const double paper = fallback_brake(d, p_.vehicle);
  const auto& free = d.chosen_free();
  if (!free) return paper;
  const double onset = p_.vehicle.accel_time_constant +
                       (std::max(0.0, profile_.accel) + 0.5 * paper) / p_.speed.brake_jerk_max;
  return delayed_brake(paper, *free - p_.planner.fallback_margin, v, onset, p_.vehicle);
}

// The decision's tentacle, fixed in the world frame at the car (from the fan planned last).
TrackedPath Agent::chosen_path(const VehicleState& st, const Decision& d) {
  const double slip = velocity_frame_ ? st.beta() : 0.0;
  return TrackedPath::from_samples(samples_->get(planner_.fan(), d.selected),
                                   {st.x, st.y, st.psi + slip});
}

}  // namespace tentacles
