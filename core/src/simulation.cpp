#include "tentacles/simulation.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <map>
#include <tuple>

#include "tentacles/collision.hpp"
#include "tentacles/drivable_area.hpp"
#include "tentacles/error.hpp"
#include "tentacles/fallback_brake.hpp"
#include "tentacles/lane_prediction.hpp"
#include "tentacles/reference_tracker.hpp"
#include "tentacles/speed_policy.hpp"

namespace tentacles {

const FieldTable<SimConfig>& simulation_fields() {
  using P = SimConfig;
  using R = Rule;
  static const FieldTable<P> t{
      "simulation",
      {field("plan_period", &P::plan_period, "s", "between planning cycles", R::positive()),
       field("snapshot_every", &P::snapshot_every, "", "keep every n-th fan for the plots",
             R::range(0, 1e9)),
       field("rasterize_full", &P::rasterize_full, "", "fill the whole ego grid each cycle")}};
  return t;
}

void validate(const SimConfig& c) {
  validate(c.fan);
  validate(c.planner);
  validate(c.vehicle);
  validate(c.controller);
  validate(c.sensor);
  validate(c.prediction);
  validate(c.speed);
  validate(c.offset);
  check_fields(simulation_fields(), c);
  if (c.controller.period < c.vehicle.step)
    fail_value("controller period", c.controller.period,
               "must be >= the vehicle step " + show(c.vehicle.step));
}

std::shared_ptr<FanTables> make_tables(const SimConfig& c) {
  if (c.engine.engine == Engine::reference) return nullptr;
  return std::make_shared<FanTables>(c.family, c.fan, c.planner.sample_step, ego_grid(c.sensor),
                                     c.engine.bins);
}

std::string tables_key(const SimConfig& c) {
  return FanTables::key(c.family, c.fan, c.planner.sample_step, ego_grid(c.sensor), c.engine.bins);
}

namespace {

// The loop's three periods: vehicle step, control step, plan period.
struct Clock {
  int steps_per_control;
  int controls_per_plan;
  double dt;             // [s] one control step
  std::size_t controls;  // control steps in the run
};

Clock make_clock(const Scenario& sc, const SimConfig& cfg) {
  Clock k{};
  k.steps_per_control =
      std::max(1, static_cast<int>(std::lround(cfg.controller.period / cfg.vehicle.step)));
  k.controls_per_plan =
      std::max(1, static_cast<int>(std::lround(cfg.plan_period / cfg.controller.period)));
  k.dt = k.steps_per_control * cfg.vehicle.step;
  // With a goal window the last control step is at the scenario's end, inclusive.
  k.controls = static_cast<std::size_t>(std::ceil(sc.duration / k.dt - 1e-9)) + (sc.goal ? 1 : 0);
  return k;
}

// What one planning cycle leaves for the control steps until the next.
struct Plan {
  Decision decision;
  TrackedPath path;      // the chosen tentacle, world frame
  double brake{0.0};     // [m/s²]
  SpeedCommand speed;    // what the speed command moves toward (the adaptive policy)
  bool searched{false};  // the tentacle came from the speed search
  Fan fan;               // the decision's fan, where cycles are recorded
};

// The blocked cells of a box as run lengths, row by row, free first (CycleRecord).
std::vector<int> blocked_runs(const BitGrid& bits, const CellBox& box) {
  std::vector<int> runs;
  bool blocked = false;
  int run = 0;
  for (int iy = box.iy0; iy <= box.iy1; ++iy)
    for (int ix = box.ix0; ix <= box.ix1; ++ix) {
      if (bits.blocked(ix, iy) != blocked) {
        runs.push_back(run);
        blocked = !blocked;
        run = 0;
      }
      ++run;
    }
  runs.push_back(run);
  return runs;
}

CycleRecord cycle_record(double t, const VehicleState& st, const Plan& p, const BitGrid& bits,
                         const CellBox& box, const World& world) {
  CycleRecord r;
  r.t = t;
  r.pose = {st.x, st.y, st.psi};
  r.v = st.vx;
  r.steer = st.steer;
  r.decision = p.decision;
  r.fan = p.fan;
  r.box = box;
  if (!box.empty()) r.blocked_runs = blocked_runs(bits, box);
  r.obstacles = world.at(t).obstacles;
  return r;
}

PlannedSnapshot snapshot(double t, const Pose2& pose, const Decision& d, const Fan& fan) {
  PlannedSnapshot snap{t, pose, d.selected, d.fallback, {}};
  for (const Tentacle& tt : fan.tentacles) {
    std::vector<Vec2> pts;
    const SampledPath sp = sample(tt.path, 2.0);
    for (std::size_t k = 0; k < sp.size(); ++k) pts.push_back(pose.to_world({sp.x[k], sp.y[k]}));
    snap.tentacles.push_back(std::move(pts));
  }
  return snap;
}

// The tentacles chosen so far, sampled every 0.25 m for tracking: a run keeps choosing the same
// few tentacles of the same bins, and sampling one costs more than the rest of its cycle. A fan
// is a function of its speed and steering within a run (one family and parameter set).
class TentacleSamples {
 public:
  const SampledPath& get(const Fan& fan, int index) {
    const Key key{fan.speed, fan.steer, index};
    auto it = cache_.find(key);
    if (it != cache_.end()) return it->second;
    if (cache_.size() >= kMaxEntries) cache_.clear();
    return cache_.emplace(key, sample(fan.tentacles[index].path, 0.25)).first->second;
  }

 private:
  using Key = std::tuple<double, double, int>;
  static constexpr std::size_t kMaxEntries = 512;  // at most ~8 MB of samples
  std::map<Key, SampledPath> cache_;
};

// Stages 1 and 2: sense and plan at control step c.
struct Cycle {
  const Scenario& sc;
  const SimConfig& cfg;
  Sensor& sensor;
  Planner& planner;
  const ReferenceTracker& ref;
  const LanePredictor& lanes;  // the "lane_following" prediction's lanelets
  double goal_s;        // [m] the goal area's centroid along the reference; NAN: no goal area
  BitGrid last_bits{};  // the packed grid of the last call to grid()
  RunMetrics::Stages& stages;
  StageTimer& timer;
  ReferenceOffset& offset;
  TentacleSamples chosen_samples{};

  // s [m]: the car's place along the reference.
  Plan run(std::size_t c, double t, double s, const VehicleState& st, MetricsAccumulator& acc) {
    const Pose2 pose{st.x, st.y, st.psi};
    const double v = std::clamp(st.vx, 0.0, cfg.fan.speed_max);
    const double steer = std::clamp(st.steer, -cfg.fan.steer_max, cfg.fan.steer_max);
    // The grid is filled only where the planner reads it (the decision is the same, tested).
    const CellBox reach = planner.reach(v, steer);
    const CellBox region = cfg.rasterize_full ? CellBox::all(sensor.spec()) : reach;
    Plan p;
    const BitGrid& bits = grid(c, t, pose, region, v);
    // The offset reads the planner's cells only, however much of the grid was filled.
    const ReferencePath local =
        offset.apply(ref.local_window(pose, 10.0, cfg.fan.t0 * 15.0 + 20.0), bits, reach, sc.world,
                     t, pose, zone_dc(cfg.family, cfg.fan, v), tentacle_length(cfg.fan, v));
    p.decision = timed(acc, [&] { return planner.plan(bits, v, steer, local); });
    if (cfg.record_cycles) p.fan = planner.fan();
    const bool adaptive = cfg.speed.mode == "adaptive";
    p.path = chosen_path(st, p.decision);
    double searched = INFINITY;  // the speed the search found navigable
    if (adaptive && p.decision.fallback)
      searched = search(c, t, st, v, steer, region, local, acc, p);
    p.brake = fallback_brake(p.decision, cfg.vehicle);
    if (!adaptive)
      p.speed = {sc.target_speed, SpeedReason::target};
    else if (p.decision.fallback)
      p.speed = {0.0, SpeedReason::fallback};
    else if (p.searched)
      p.speed = searched_speed(bounds(t, s, pose, v, searched));
    else
      p.speed = adaptive_speed(cfg.speed, bounds(t, s, pose, v, INFINITY), p.decision, p.path,
                               local, v, cfg.fan.lateral_accel_max);
    timer.lap(stages.policy);
    return p;
  }

  // The target (lowered to the speed searched), the limit at s, and the speed of a faster car
  // closing in from behind, which the command keeps up with.
  SpeedBounds bounds(double t, double s, const Pose2& pose, double v, double searched) const {
    SpeedBounds b;
    b.limit = std::min(sc.speed_limit, zone_limit(cfg.speed, sc.speed_zones, s));
    b.target = sc.target_speed;
    if (std::isfinite(goal_s)) {  // a goal area: the target re-timed to reach it in its window
      const GoalState& g = sc.goal->any_of.front();
      const double v_goal = schedule_speed(goal_s - s, t, g.t_start, g.t_end, cfg.plan_period);
      if (std::isfinite(v_goal)) b.target = v_goal;
    }
    if (cfg.speed.rear_range > 0.0)
      b.rear = closing_from_behind(sc.world, t, pose, v, cfg.speed.rear_range);
    b.target = std::min(b.target, searched);
    return b;
  }

  // The packed ego grid at time t inside `region`, predicted obstacles added (valid until the
  // next call). Only the rows of this region and the last one changed: only they are repacked.
  const BitGrid& grid(std::size_t c, double t, const Pose2& pose, const CellBox& region, double v) {
    timer.lap(stages.policy);
    CellBox rows = sensor.filled();  // the last call's cells, and below this one's
    OccupancyGrid& g = sensor.sense(sc.world, t, pose, region, cfg.seed + c,
                                    gates_moving(cfg.prediction, cfg.sensor));
    timer.lap(stages.sense);
    const EgoReach reach{v, cfg.vehicle.accel_max, cfg.prediction.reach_margin};
    add_predicted_obstacles(g, sc.world, t, pose, region, cfg.prediction, reach, &lanes);
    timer.lap(stages.predict);
    if (last_bits.words.empty()) {
      last_bits = pack(g);
    } else {
      rows.include(sensor.filled());
      repack_rows(g, rows.iy0, rows.iy1, last_bits);
    }
    timer.lap(stages.pack);
    return last_bits;
  }

  // Runs one planning call, its time added to the planning latency.
  template <class F>
  Decision timed(MetricsAccumulator& acc, F&& plan) {
    timer.lap(stages.policy);
    const auto t0 = std::chrono::steady_clock::now();
    Decision d = plan();
    acc.add_latency(
        std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t0).count());
    timer.lap(stages.plan);
    return d;
  }

  // Nothing navigable at v: the lower speeds, highest first, down to the creep speed, on a grid
  // that holds every one of their reaches. The first navigable one is taken, and the speed
  // command falls toward it (the speed returned); none leaves the fallback decision and its path
  // (the paper's brake) and returns INFINITY.
  double search(std::size_t c, double t, const VehicleState& st, double v, double steer,
                CellBox region, const ReferencePath& local, MetricsAccumulator& acc, Plan& p) {
    const Pose2 pose{st.x, st.y, st.psi};
    const SpeedPolicyParams& sp = cfg.speed;
    std::vector<double> speeds;
    for (double s = v - sp.search_step; s > sp.creep_speed + 1e-9; s -= sp.search_step)
      speeds.push_back(s);
    if (v > sp.creep_speed + 1e-9) speeds.push_back(sp.creep_speed);
    if (speeds.empty()) return INFINITY;
    for (const double s : speeds) region.include(planner.reach(s, steer));
    const BitGrid& wide = grid(c, t, pose, region, v);  // the reach of the fastest: a superset
    for (const double s : speeds) {
      Decision d = timed(acc, [&] { return planner.plan(wide, s, steer, local); });
      if (d.fallback) continue;
      p.decision = std::move(d);
      p.path = chosen_path(st, p.decision);
      p.searched = true;
      if (cfg.record_cycles) p.fan = planner.fan();
      return s;
    }
    return INFINITY;
  }

  // The decision's tentacle, fixed in the world frame at the car (from the fan planned last).
  TrackedPath chosen_path(const VehicleState& st, const Decision& d) {
    const double slip = cfg.controller.path_frame == "velocity" ? st.beta() : 0.0;
    const Fan& fan = planner.fan();
    return TrackedPath::from_samples(chosen_samples.get(fan, d.selected),
                                     {st.x, st.y, st.psi + slip});
  }
};

// Stage 5: progress along the reference and whether the run is over (sets completed, goal).
struct Progress {
  const Scenario& sc;
  double lap;  // [m] the distance that completes a closed reference
  double total{0.0}, last_s;

  void advance(double s, double reference_length) {
    double ds = s - last_s;
    if (sc.reference_closed) {
      if (ds < -0.5 * reference_length) ds += reference_length;
      if (ds > 0.5 * reference_length) ds -= reference_length;
    }
    total += ds;
    last_s = s;
  }
  bool over(double t, const VehicleState& st, RunMetrics& m) const {
    if (m.collision) return true;
    if (sc.goal) {
      // A goal region decides: done when reached, failed once its window has passed.
      if (sc.goal->reached(t, st)) {
        m.goal_reached = m.completed = true;
        m.goal_time = t;
        return true;
      }
      return t > sc.goal->t_end() + 1e-9;
    }
    const bool done = sc.reference_closed
                          ? total >= lap
                          : (Vec2(st.x, st.y) - sc.reference.points.back()).norm() <= 5.0;
    if (done) m.completed = true;
    return done;
  }
};

// [m] where the first goal state's first area lies along the reference (NAN: none), for the
// adaptive policy's schedule. The goal's other states and areas are met as well, but the
// schedule aims at one.
double goal_place(const Scenario& sc) {
  if (!sc.goal || sc.goal->any_of.empty() || sc.goal->any_of.front().areas.empty()) return NAN;
  return Polyline(sc.reference.points).project(centroid(sc.goal->any_of.front().areas.front())).s;
}

void record(const CollisionEvent& e, RunMetrics& m) {
  m.collision = true;
  m.collision_with = e.with;
  m.collision_time = e.time;
  m.collision_speed = e.speed;
  m.collision_side = e.side;
  m.collision_moving = e.moving;
}

}  // namespace

RunResult simulate(const Scenario& sc, const SimConfig& cfg, std::shared_ptr<FanTables> tables) {
  validate(cfg);
  validate(sc.world);
  const auto wall0 = std::chrono::steady_clock::now();
  RunResult out;
  RunMetrics& m = out.metrics;
  m.lateral_security_distance.assign(sc.world.obstacles.size(), NAN);
  m.has_goal = sc.goal.has_value();
  Sensor sensor(sc.world, cfg.sensor, sc.source);
  Planner planner(cfg.family, cfg.fan, cfg.planner, sensor.spec(), cfg.engine, std::move(tables));
  ReferenceTracker ref(sc.reference, sc.reference_closed);
  const DrivableArea area(sc.world, sc.source);
  const Clock clock = make_clock(sc, cfg);
  out.rows.reserve(clock.controls);  // one a control step: no regrowth copies
  VehicleState st = sc.ego;
  Progress progress{sc, sc.goal_distance > 0 ? sc.goal_distance : ref.length(), 0.0,
                    ref.project({st.x, st.y}).s};
  MetricsAccumulator acc(st, clock.dt);
  const LanePredictor lanes(sc.commonroad ? sc.commonroad->lanelets : std::vector<Lanelet>{});
  StageTimer timer(cfg.time_stages);
  ReferenceOffset offset(cfg.offset);
  Cycle cycle{sc, cfg, sensor, planner, ref, lanes, goal_place(sc), {}, m.stages, timer, offset};
  Plan plan;
  SpeedProfile profile{st.vx, 0.0};  // the adaptive policy's speed command
  for (std::size_t c = 0; c < clock.controls; ++c) {
    const double t = static_cast<double>(c) * clock.dt;
    const Pose2 pose{st.x, st.y, st.psi};
    // Where the car is along the reference: for the speed policy's limits and for progress.
    const Polyline::Projection near = ref.project({st.x, st.y});
    if (c % static_cast<std::size_t>(clock.controls_per_plan) == 0) {  // 1, 2: sense, plan
      timer.lap(m.stages.measure);
      plan = cycle.run(c, t, near.s, st, acc);
      m.fallback_cycles += plan.decision.fallback;
      m.search_cycles += plan.searched;
      ++m.plan_cycles;
      if (cfg.snapshot_every > 0 && (m.plan_cycles - 1) % cfg.snapshot_every == 0)
        out.snapshots.push_back(snapshot(t, pose, plan.decision, planner.fan()));
      if (cfg.record_cycles)
        out.cycles.push_back(cycle_record(t, st, plan, cycle.last_bits, sensor.filled(), sc.world));
    }
    const bool planned_now = c % static_cast<std::size_t>(clock.controls_per_plan) == 0;
    timer.lap(m.stages.measure);
    // 3. track
    const TrackedPath::Projection proj = plan.path.project({st.x, st.y});
    const double steer_cmd = steering_command(cfg.controller, cfg.vehicle, st, plan.path, proj);
    timer.lap(m.stages.track);
    // 4. check
    const std::vector<Vec2> fp = footprint(cfg.vehicle, pose);
    const std::vector<ObstacleGap> gaps = obstacle_gaps(sc.world, fp, pose, t);
    record_gaps(gaps, cfg.vehicle, m);
    if (const auto hit = first_collision(gaps, area, sc.world, fp, st, t, cfg.vehicle))
      record(*hit, m);
    timer.lap(m.stages.check);
    // 5. measure
    progress.advance(near.s, ref.length());
    acc.add({&st, near.distance}, m);
    if (plan.decision.fallback)
      profile = {st.vx, 0.0};  // the brake leads; the profile restarts from where it leaves the car
    else
      profile.step(cfg.speed, plan.speed, clock.dt);
    const bool adaptive = cfg.speed.mode == "adaptive";
    const double v_cmd = adaptive ? profile.speed : sc.target_speed;
    const double v_target = adaptive ? profile.vehicle_target(cfg.vehicle.speed_gain) : v_cmd;
    out.rows.push_back({t, st.x, st.y, st.psi, st.vx, st.yaw_rate, st.beta(), st.steer, proj.e,
                        plan.decision.selected, plan.decision.fallback, v_cmd,
                        plan.decision.fallback ? SpeedReason::fallback : plan.speed.reason});
    if (cfg.record_cycles && planned_now) {
      out.cycles.back().v_cmd = v_cmd;
      out.cycles.back().reason = out.rows.back().reason;
      out.cycles.back().steer_cmd = steer_cmd;
      out.cycles.back().yaw_rate = st.yaw_rate;
      out.cycles.back().lateral_error = near.offset;
      out.cycles.back().tracking_error = proj.e;
    }
    m.time = t;
    if (progress.over(t, st, m)) break;
    timer.lap(m.stages.measure);
    // 6. step
    const double x0 = st.x, y0 = st.y;
    for (int k = 0; k < clock.steps_per_control; ++k)
      st = step_vehicle(st, cfg.vehicle, steer_cmd, v_target, plan.brake);
    m.distance += std::hypot(st.x - x0, st.y - y0);
    m.time = t + clock.dt;
    timer.lap(m.stages.step);
  }
  acc.finish(m);
  m.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  return out;
}

}  // namespace tentacles
