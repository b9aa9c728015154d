#include "tentacles/sim/simulation.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>

#include "tentacles/agent/reference_tracker.hpp"
#include "tentacles/base/error.hpp"
#include "tentacles/sim/agents.hpp"
#include "tentacles/sim/collision.hpp"
#include "tentacles/sim/drivable_area.hpp"

namespace tentacles {

const FieldTable<SimConfig>& simulation_fields() {
  using P = SimConfig;
  using R = Rule;
  static const FieldTable<P> t{"simulation",
                               {field<P, double>("plan_period", &P::plan_period, "s",
                                                 "between planning cycles", R::positive()),
                                field("snapshot_every", &P::snapshot_every, "",
                                      "keep every n-th fan for the plots", R::range(0, 1e9)),
                                field<P, bool>("rasterize_full", &P::rasterize_full, "",
                                               "fill the whole ego grid each cycle")}};
  return t;
}

void validate(const SimConfig& c) {
  validate(static_cast<const AgentParams&>(c));
  validate(c.sensor);
  validate(c.traffic);
  validate(c.idm_lane);
  validate(c.frenet);
  check_fields(simulation_fields(), c);
}

std::shared_ptr<FanTables> make_tables(const SimConfig& c) {
  // Only the tentacle agent reads them.
  if (c.engine.engine == Engine::reference || !c.agent.empty()) return nullptr;
  return std::make_shared<FanTables>(c.family, c.fan, c.planner.sample_step, ego_grid(c.sensor),
                                     c.engine.bins);
}

std::string tables_key(const SimConfig& c) {
  if (!c.agent.empty()) return "agent " + c.agent;  // none (make_tables)
  return FanTables::key(c.family, c.fan, c.planner.sample_step, ego_grid(c.sensor), c.engine.bins);
}

namespace {

// The loop's periods: vehicle step and control step (the agent plans every plan period).
struct Clock {
  int steps_per_control;
  double dt;             // [s] one control step
  std::size_t controls;  // control steps in the run
};

Clock make_clock(const Scenario& sc, const SimConfig& cfg) {
  Clock k{};
  k.steps_per_control = vehicle_steps_per_control(cfg);
  k.dt = control_period(cfg);
  // With a goal window the last control step is at the scenario's end, inclusive.
  k.controls = static_cast<std::size_t>(std::ceil(sc.duration / k.dt - 1e-9)) + (sc.goal ? 1 : 0);
  return k;
}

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

CycleRecord cycle_record(double t, const VehicleState& st, const Driver& agent, const CellBox& box,
                         const World& world) {
  CycleRecord r;
  r.t = t;
  r.pose = {st.x, st.y, st.psi};
  r.v = st.vx;
  r.steer = st.steer;
  r.decision = agent.record().decision;
  r.fan = agent.record().fan;
  r.box = box;
  const auto* tentacles = dynamic_cast<const Agent*>(&agent);
  if (tentacles && !box.empty()) r.blocked_runs = blocked_runs(tentacles->grid(), box);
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

// The simulator's sensor as the agent's grid source: the sensing begun at each planning step.
class SensedGrid : public GridSource {
 public:
  SensedGrid(Sensor& sensor, const World& world, bool skip_moving)
      : sensor_(sensor), world_(world), skip_moving_(skip_moving) {}
  void begin(double t, const Pose2& pose, std::uint64_t seed) {
    sensor_.begin(world_, t, pose, seed, skip_moving_);
  }
  const GridSpec& spec() const override { return sensor_.spec(); }
  OccupancyGrid& sense(const CellBox& region) override { return sensor_.sense(region); }
  const CellBox& filled() const override { return sensor_.filled(); }

 private:
  Sensor& sensor_;
  const World& world_;
  bool skip_moving_;
};

// What the car is told of the scenario: its route, speeds and goal.
Mission mission_of(const Scenario& sc) {
  Mission m;
  m.reference = sc.reference;
  m.closed = sc.reference_closed;
  m.target_speed = sc.target_speed;
  m.speed_limit = sc.speed_limit;
  m.speed_zones = sc.speed_zones;
  // Where the first goal state's first area lies along the reference (NAN: none), for the
  // adaptive policy's schedule. The goal's other states and areas are met as well, but the
  // schedule aims at one.
  if (sc.goal && !sc.goal->any_of.empty() && !sc.goal->any_of.front().areas.empty()) {
    const GoalState& g = sc.goal->any_of.front();
    m.goal_s = Polyline(sc.reference.points).project(centroid(g.areas.front())).s;
    m.goal_t_start = g.t_start;
    m.goal_t_end = g.t_end;
  }
  if (sc.goal)
    for (const GoalState& g : sc.goal->any_of)
      m.goal_areas.insert(m.goal_areas.end(), g.areas.begin(), g.areas.end());
  m.lanelets = sc.lanelets;
  return m;
}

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
  bool on_grid(double t) const {
    if (sc.time_step <= 0.0) return true;
    const double k = t / sc.time_step;
    return std::abs(k - std::round(k)) < 1e-6;
  }
  bool over(double t, const VehicleState& st, RunMetrics& m) const {
    if (m.collision) return on_grid(t);
    if (sc.goal) {
      // A goal region decides: done when reached, failed once its window has passed.
      if (on_grid(t) && sc.goal->reached(t, st)) {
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

// The agent's step in the metrics: its planning calls' latencies and, when it planned, the
// cycle's time, candidates and outcome.
void count_step(const AgentRecord& rec, bool planned, double step_us, MetricsAccumulator& acc,
                RunMetrics& m) {
  double planning_us = 0.0;
  for (const double us : rec.latencies_us) {
    acc.add_latency(us);
    planning_us += us;
  }
  if (!planned) return;
  acc.add_cycle(step_us, rec.candidates, planning_us);
  m.fallback_cycles += rec.decision.fallback;
  m.search_cycles += rec.searched;
  ++m.plan_cycles;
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
  Traffic traffic(sc.world, cfg.traffic, sc.duration);
  const World& world = traffic.world();  // the obstacles as they drive
  Sensor sensor(world, cfg.sensor, sc.source);
  SensedGrid source(sensor, world, gates_moving(cfg.prediction, cfg.sensor));
  const std::unique_ptr<Driver> agent = make_agent({cfg, mission_of(sc), sensor.spec(), tables});
  const auto* tentacles = dynamic_cast<const Agent*>(agent.get());
  ReferenceTracker ref(sc.reference, sc.reference_closed);
  const DrivableArea area(sc.world, sc.source);
  const Clock clock = make_clock(sc, cfg);
  out.rows.reserve(clock.controls);  // one a control step: no regrowth copies
  VehicleState st = sc.ego;
  Progress progress{sc, sc.goal_distance > 0 ? sc.goal_distance : ref.length(), 0.0,
                    ref.project({st.x, st.y}).s};
  MetricsAccumulator acc(st, clock.dt, control_steps_per_plan(cfg));
  StageTimer timer(cfg.time_stages);
  agent->time_stages(&timer, &m.stages);
  const bool lidar = cfg.sensor.mode == SensorMode::lidar;
  const bool oracle = cfg.prediction.enabled && cfg.prediction.model == PredictionModel::recorded;
  Observation obs;
  obs.grid = &source;
  for (std::size_t c = 0; c < clock.controls; ++c) {
    const double t = static_cast<double>(c) * clock.dt;
    const Pose2 pose{st.x, st.y, st.psi};
    // Where the car is along the reference, for progress.
    const Polyline::Projection near = ref.project({st.x, st.y});
    // 1. sense: the observation; the grid is filled where the agent asks for it.
    obs.t = t;
    obs.ego = st;
    const bool planned_now = agent->plans_next();
    if (planned_now) {
      source.begin(t, pose, cfg.seed + c);
      obs.objects = observe_objects(world, t, lidar ? &sensor.seen() : nullptr);
      if (oracle) obs.oracle_future = recorded_future(world, t, cfg.prediction);
    }
    timer.lap(m.stages.measure);
    // 2, 3. plan and track: the agent
    const auto step0 = std::chrono::steady_clock::now();
    const Command cmd = agent->step(obs);
    const AgentRecord& rec = agent->record();
    count_step(rec, planned_now, microseconds_since(step0), acc, m);
    if (planned_now) {
      if (tentacles && cfg.snapshot_every > 0 && (m.plan_cycles - 1) % cfg.snapshot_every == 0)
        out.snapshots.push_back(snapshot(t, pose, rec.decision, tentacles->fan()));
      if (cfg.record_cycles)
        out.cycles.push_back(cycle_record(t, st, *agent, sensor.filled(), world));
    }
    timer.lap(m.stages.measure);
    // 4. check
    const std::vector<Vec2> fp = footprint(cfg.vehicle, pose);
    const std::vector<ObstacleGap> gaps = obstacle_gaps(world, fp, pose, t);
    record_gaps(gaps, cfg.vehicle, m);
    if (!m.collision)
      if (const auto hit = first_collision(gaps, area, world, fp, st, t, cfg.vehicle))
        record(*hit, m);
    timer.lap(m.stages.check);
    // 5. measure
    progress.advance(near.s, ref.length());
    acc.add({&st, near.distance}, m);
    out.rows.push_back({t, st.x, st.y, st.psi, st.vx, st.yaw_rate, st.beta(), st.steer,
                        rec.tracking_error, rec.decision.selected, rec.decision.fallback, cmd.v_cmd,
                        cmd.speed_reason});
    if (cfg.record_cycles && planned_now) {
      CycleRecord& r = out.cycles.back();
      r.v_cmd = cmd.v_cmd;
      r.reason = cmd.speed_reason;
      r.steer_cmd = cmd.steer;
      r.yaw_rate = st.yaw_rate;
      r.lateral_error = near.offset;
      r.tracking_error = rec.tracking_error;
    }
    m.time = t;
    if (progress.over(t, st, m)) break;
    timer.lap(m.stages.measure);
    // 6. step: the traffic to its next update, then the car
    if (traffic.due(t))
      traffic.update(t, {fp, Vec2(std::cos(st.psi) * st.vx - std::sin(st.psi) * st.vy,
                                  std::sin(st.psi) * st.vx + std::cos(st.psi) * st.vy)});
    const double x0 = st.x, y0 = st.y;
    for (int k = 0; k < clock.steps_per_control; ++k)
      st = step_vehicle(st, cfg.vehicle, cmd.steer, cmd.speed, cmd.brake, cmd.reverse);
    m.distance += std::hypot(st.x - x0, st.y - y0);
    m.time = t + clock.dt;
    timer.lap(m.stages.step);
  }
  acc.finish(m);
  m.reacting_vehicles = traffic.reacting();
  if (cfg.traffic.mode == TrafficMode::reactive) out.traffic = world.obstacles;
  m.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  return out;
}

}  // namespace tentacles
