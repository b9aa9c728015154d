// The closed loop: vehicle model, controllers, collision checks, scenario files, and the outcome
// of every shipped scenario.
#include <array>
#include <cmath>
#include <fstream>
#include <random>

#include "tentacles/formats/scenario_reader.hpp"
#include "tentacles/sim/collision.hpp"
#include "tentacles/sim/drivable_area.hpp"
#include "tentacles/sim/rasterize.hpp"
#include "tentacles/sim/simulation.hpp"
#include "test_support.hpp"

using namespace tentacles;
using tentacles::testing::expect_input_error;

namespace {

const std::filesystem::path kScenarios =
    std::filesystem::path(TENTACLES_TEST_SOURCE_DIR) / "datasets" / "scenarios";

TEST(Vehicle, SteadyStateYawRateMatchesTheBicycleGain) {
  const VehicleParams p;
  for (const double v : {5.0, 10.0, 15.0}) {
    VehicleState s;
    s.vx = v;
    for (int k = 0; k < 10000; ++k) s = step_vehicle(s, p, 0.02, v);
    SCOPED_TRACE(v);
    EXPECT_NEAR(s.yaw_rate, steady_state_yaw_gain(p, v) * 0.02,
                1e-3 * steady_state_yaw_gain(p, v) * 0.02 + 1e-6);
    EXPECT_NEAR(s.steer, 0.02, 1e-9);
  }
}

namespace {

// The dynamic single track's derivative of (x, y, ψ, vy, r), written as the textbook has it.
std::array<double, 5> single_track(const std::array<double, 5>& q, double vx, double steer,
                                   const VehicleParams& p) {
  const double vy = q[3], r = q[4];
  const double fyf = p.cornering_front * (steer - (vy + p.lf * r) / vx);
  const double fyr = p.cornering_rear * (-(vy - p.lr * r) / vx);
  const double ay = (fyf + fyr) / p.mass;
  return {vx * std::cos(q[2]) - vy * std::sin(q[2]), vx * std::sin(q[2]) + vy * std::cos(q[2]), r,
          ay - vx * r, (p.lf * fyf - p.lr * fyr) / p.yaw_inertia};
}

std::array<double, 5> plus(const std::array<double, 5>& q, const std::array<double, 5>& d,
                           double h) {
  std::array<double, 5> o = q;
  for (int i = 0; i < 5; ++i) o[i] += h * d[i];
  return o;
}

}  // namespace

// step_vehicle() reorders its RK4 (each stage's heading taken before its lateral state) but
// computes a plain RK4 of the single track: the same bits, on seeded states and commands.
TEST(Vehicle, TheDynamicStepIsAPlainRk4) {
  std::mt19937_64 rng(8);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const VehicleParams p;
  for (int trial = 0; trial < 2000; ++trial) {
    VehicleState s;
    s.vx = 4.0 + 10.0 * (u(rng) + 1.0);  // above kinematic_below: the dynamic model
    s.psi = 8.0 * u(rng);
    s.vy = 0.4 * u(rng);
    s.yaw_rate = 0.6 * u(rng);
    s.steer = 0.3 * u(rng);
    s.x = 50.0 * u(rng);
    const VehicleState o = step_vehicle(s, p, 0.5 * u(rng), s.vx + u(rng));
    // The step's own steering and speed, then the RK4 of what they leave.
    const double h = p.step, steer = o.steer, vx = s.vx;
    const std::array<double, 5> q{s.x, s.y, s.psi, s.vy, s.yaw_rate};
    const auto k1 = single_track(q, vx, steer, p);
    const auto k2 = single_track(plus(q, k1, 0.5 * h), vx, steer, p);
    const auto k3 = single_track(plus(q, k2, 0.5 * h), vx, steer, p);
    const auto k4 = single_track(plus(q, k3, h), vx, steer, p);
    std::array<double, 5> sum;
    for (int i = 0; i < 5; ++i) sum[i] = k1[i] + 2 * k2[i] + 2 * k3[i] + k4[i];
    const auto want = plus(q, sum, h / 6.0);
    ASSERT_EQ(o.x, want[0]) << "trial " << trial;
    ASSERT_EQ(o.y, want[1]) << "trial " << trial;
    ASSERT_EQ(o.psi, want[2]) << "trial " << trial;
    ASSERT_EQ(o.vy, want[3]) << "trial " << trial;
    ASSERT_EQ(o.yaw_rate, want[4]) << "trial " << trial;
  }
}

TEST(Vehicle, StandingStillStaysSane) {
  const VehicleParams p;
  VehicleState s;
  for (int k = 0; k < 2000; ++k) s = step_vehicle(s, p, 0.4, 0.0);
  EXPECT_EQ(s.x, 0.0);
  EXPECT_EQ(s.y, 0.0);
  EXPECT_EQ(s.vx, 0.0);
  EXPECT_NEAR(s.steer, 0.4, 1e-9);  // the wheels turn, the car does not move
  EXPECT_TRUE(std::isfinite(s.beta()));
  // Braking never reverses.
  s.vx = 1.0;
  for (int k = 0; k < 2000; ++k) s = step_vehicle(s, p, 0.0, 5.0, 8.0);
  EXPECT_EQ(s.vx, 0.0);
}

TEST(Vehicle, ActuatorLimits) {
  const VehicleParams p;
  VehicleState s;
  s.vx = 10;
  s = step_vehicle(s, p, 10.0, 10.0);  // a huge command: rate-limited, then angle-limited
  EXPECT_NEAR(s.steer, p.steer_rate_max * p.step, 1e-12);
  for (int k = 0; k < 5000; ++k) s = step_vehicle(s, p, 10.0, 30.0);
  EXPECT_LE(s.steer, p.steer_max);
  EXPECT_LE(s.vx, 10.0 + p.accel_max * 5.0 + 1e-9);
}

// The longitudinal actuator lags by accel_time_constant: a braking step reaches 1 − 1/e of
// itself after one time constant, at once without a lag, on both models.
TEST(Vehicle, TheLongitudinalLagIsFirstOrder) {
  for (const VehicleModel model : {VehicleModel::dynamic, VehicleModel::ks}) {
    VehicleParams p;
    p.model = model;
    VehicleState s;
    s.vx = 10.0;
    VehicleState literal = s;
    const int steps = static_cast<int>(std::lround(p.accel_time_constant / p.step));
    for (int k = 0; k < steps; ++k) s = step_vehicle(s, p, 0.0, 10.0, 4.0);
    EXPECT_NEAR(s.accel, -4.0 * (1.0 - std::exp(-1.0)), 1e-3) << to_string(model);
    p.accel_time_constant = 0.0;
    literal = step_vehicle(literal, p, 0.0, 10.0, 4.0);
    EXPECT_DOUBLE_EQ(literal.accel, -4.0) << to_string(model);
  }
}

// The jerk metrics: longitudinal and lateral apart, at the control rate and every plan period.
TEST(RunMetrics, LongitudinalAndLateralJerkApart) {
  VehicleState s;
  MetricsAccumulator acc(s, 0.01, 10);
  RunMetrics m;
  for (int k = 0; k <= 100; ++k) {  // a ramp of 2 m/s³ ahead, a step of 0.5 m/s² sideways
    s.accel = 0.02 * k;
    s.lateral_accel = k >= 50 ? 0.5 : 0.0;
    acc.add({&s, 0.0}, m);
  }
  acc.finish(m);
  EXPECT_NEAR(m.long_jerk.max, 2.0, 1e-9);
  EXPECT_NEAR(m.long_jerk.rms, 2.0, 1e-9);
  EXPECT_NEAR(m.long_jerk.rms_plan, 2.0, 1e-9);
  EXPECT_NEAR(m.lat_jerk.max, 50.0, 1e-9);      // one step of 0.01 s
  EXPECT_NEAR(m.lat_jerk.max_plan, 5.0, 1e-9);  // one plan period of 0.1 s
  EXPECT_NEAR(m.lat_jerk.rms, std::sqrt(2500.0 / 100.0), 1e-9);
}

// Tracking a fixed path from an offset, at 3 to 15 m/s, with both laws.
class Tracking : public ::testing::TestWithParam<std::tuple<std::string, double, bool>> {};

TEST_P(Tracking, ConvergesFromAnOffset) {
  const auto [law, v, circle] = GetParam();
  ControllerParams c;
  c.law = parse_enum<SteeringLaw>(law, "law");
  const VehicleParams vp;
  const double kappa = circle ? 1.0 / 60.0 : 0.0;
  const TrackedPath path =
      TrackedPath::from_tentacle(saturated_clothoid(kappa, 0.0, 800.0, 1.0), Pose2{}, 0.25);
  VehicleState s;
  s.vx = v;
  s.y = -1.0;  // 1 m right of the path
  double last_e = 0.0;
  for (int k = 0; k < 2000; ++k) {  // 20 s
    const double cmd = steering_command(c, vp, s, path);
    for (int i = 0; i < 10; ++i) s = step_vehicle(s, vp, cmd, v);
    last_e = path.project({s.x, s.y}).e;
  }
  // Pure pursuit cuts corners: on a circle it settles about Ld²κ/2 inside (Ld its look-ahead).
  const double ld = std::max(c.lookahead_min, c.lookahead_time * v);
  const double bound = (law == "pure_pursuit" && circle) ? 0.5 * ld * ld * kappa : 0.05;
  EXPECT_LT(std::abs(last_e), bound) << law << " v " << v << (circle ? " circle" : " line");
}

INSTANTIATE_TEST_SUITE_P(Laws, Tracking,
                         ::testing::Combine(::testing::Values("ii", "pure_pursuit"),
                                            ::testing::Values(3.0, 6.0, 10.0, 15.0),
                                            ::testing::Bool()));

TEST(Collision, ContactsAndNearMisses) {
  const VehicleParams vp;
  const std::vector<Vec2> fp =
      footprint(vp, Pose2{0, 0, 0});  // x in [-2.39, 1.86], y in [-0.9, 0.9]
  Obstacle c;
  c.center = {3.0, 0.0};
  c.radius = 1.0;
  EXPECT_NEAR(footprint_distance(fp, c), 3.0 - 1.0 - (vp.lf + 0.5 * (vp.length - vp.wheelbase())),
              1e-9);
  c.center = {2.8, 0.0};
  EXPECT_EQ(footprint_distance(fp, c), 0.0);  // touching
  Obstacle r;
  r.shape = Obstacle::Shape::rectangle;
  r.center = {0.0, 2.0};
  r.length = 2.0;
  r.width = 2.0;
  EXPECT_NEAR(footprint_distance(fp, r), 0.1, 1e-9);  // 1 m half-width: 1.0 − 0.9
  r.center = {0.0, 1.85};
  EXPECT_EQ(footprint_distance(fp, r), 0.0);
  // The road-edge check is the one the closed loop runs (DrivableArea).
  World w;
  w.has_road = true;
  w.road.centerline = {{-50, 0}, {50, 0}};
  w.road.width_left = {1.0, 1.0};
  w.road.width_right = {1.0, 1.0};
  EXPECT_TRUE(DrivableArea(w).covers(fp));
  w.road.width_left = {0.85, 0.85};
  EXPECT_FALSE(DrivableArea(w).covers(fp));
}

RunResult run(const std::string& file, Family family, SimConfig cfg = SimConfig{}) {
  cfg.family = family;
  cfg.engine.engine = Engine::fast;
  cfg.engine.off_bin = OffBin::nearest;
  const Scenario sc = load_scenario(kScenarios / file, cfg);
  return simulate(sc, cfg);
}

struct Outcome {
  const char* file;
  Family family;
  bool completed, collision;
};

// The measured outcome of every shipped scenario (see datasets/README.md).
class Shipped : public ::testing::TestWithParam<Outcome> {};

TEST_P(Shipped, RunsWithTheRecordedOutcome) {
  const Outcome o = GetParam();
  const RunResult r = run(o.file, o.family);
  EXPECT_EQ(r.metrics.completed, o.completed) << o.file << " " << to_string(o.family);
  EXPECT_EQ(r.metrics.collision, o.collision)
      << o.file << " " << to_string(o.family) << " " << r.metrics.collision_with;
  EXPECT_TRUE(std::isfinite(r.metrics.rms_lateral_error));
  EXPECT_GT(r.metrics.plan_cycles, 0);
}

INSTANTIATE_TEST_SUITE_P(
    Scenarios, Shipped,
    ::testing::Values(
        Outcome{"obstacle_avoidance_6mps.json", Family::clothoid, true, false},
        Outcome{"obstacle_avoidance_6mps.json", Family::circular, false, false},
        Outcome{"narrow_gate_10mps.json", Family::clothoid, true, false},
        Outcome{"narrow_gate_10mps.json", Family::circular, false, false},
        Outcome{"narrow_gate_15mps.json", Family::clothoid, true, false},
        Outcome{"narrow_gate_15mps.json", Family::circular, false, false},
        Outcome{"winding_road_6mps.json", Family::clothoid, true, false},
        // Adaptive (the default policy, with the default reference offset "avoid"): every one
        // completes, the oncoming block's too (the car lets it pass, then drives on).
        Outcome{"obstacle_avoidance_6mps_adaptive.json", Family::clothoid, true, false},
        Outcome{"narrow_gate_10mps_adaptive.json", Family::clothoid, true, false},
        Outcome{"narrow_gate_15mps_adaptive.json", Family::clothoid, true, false},
        Outcome{"winding_road_6mps_adaptive.json", Family::clothoid, true, false},
        Outcome{"slalom_6mps.json", Family::clothoid, true, false},
        Outcome{"crossing_6mps.json", Family::clothoid, true, false},
        Outcome{"oncoming_6mps.json", Family::clothoid, true, false},
        Outcome{"s_bend_12mps.json", Family::clothoid, true, false},
        Outcome{"stopped_car_two_lane_10mps.json", Family::clothoid, true, false},
        Outcome{"slow_lead_car_10mps.json", Family::clothoid, true, false},
        Outcome{"map_tsudanuma_corridor_robot.json", Family::clothoid, true, false}),
    [](const ::testing::TestParamInfo<Outcome>& i) {
      std::string n = std::string(i.param.file).substr(0, std::string(i.param.file).find('.')) +
                      "_" + to_string(i.param.family);
      return n;
    });

// The oncoming block on the three-lane road: with the reference offset (the default) the car
// stands aside, the block goes by at a gap and the car drives on to the end; on the paper's
// reference it drives into it.
TEST(Simulation, TheOncomingBlockPassesBesideTheCarThatStoodAside) {
  const RunResult aside = run("oncoming_6mps.json", Family::clothoid);
  EXPECT_FALSE(aside.metrics.collision);
  ASSERT_EQ(aside.metrics.lateral_security_distance.size(), 1u);
  EXPECT_GT(aside.metrics.lateral_security_distance[0], 0.2);  // [m] measured as it went by
  EXPECT_TRUE(aside.metrics.completed);
  SimConfig paper;
  paper.offset.mode = OffsetMode::none;
  EXPECT_TRUE(run("oncoming_6mps.json", Family::clothoid, paper).metrics.collision);
}

// In adaptive mode the speed command is jerk-limited and the car lags: the shipped obstacle
// avoidance's longitudinal jerk stays within brake_jerk_max at the control rate.
TEST(Simulation, AdaptiveLongitudinalJerkIsBounded) {
  const RunResult r = run("obstacle_avoidance_6mps_adaptive.json", Family::clothoid);
  EXPECT_LE(r.metrics.long_jerk.max, SpeedPolicyParams{}.brake_jerk_max + 0.5);
  EXPECT_LT(r.metrics.long_jerk.rms, 2.0);
  const RunResult paper = run("obstacle_avoidance_6mps.json", Family::clothoid);
  EXPECT_GT(paper.metrics.long_jerk.max, 100.0);  // the paper's constant speed brakes at once
}

// Behind a slower car in a lane too narrow to pass, the command keeps the fan navigable: the car
// settles behind it at the lead's speed instead of sawing between the speed search and v_stop
// (rms jerk 3.3 m/s³ and 4.4–5.8 m/s before), and its longitudinal jerk stays within the issue's
// bounds.
TEST(Simulation, ALeadCarIsFollowedWithoutASpeedSearch) {
  const RunResult r = run("slow_lead_car_10mps.json", Family::clothoid);
  EXPECT_TRUE(r.metrics.completed);
  EXPECT_FALSE(r.metrics.collision);
  EXPECT_LT(r.metrics.long_jerk.rms, 2.0);
  EXPECT_LE(r.metrics.long_jerk.max, 10.0);
  int searched = 0, rows = 0;
  double v_min = INFINITY, v_max = 0.0;
  for (const TrajectoryRow& row : r.rows) {
    if (row.t < 15.0 || row.t > 60.0) continue;
    searched += row.reason == SpeedReason::search;
    ++rows;
    v_min = std::min(v_min, row.v);
    v_max = std::max(v_max, row.v);
  }
  EXPECT_LT(searched, rows / 20);  // 53 % of the control steps before, 1.3 % now
  EXPECT_GT(v_min, 4.6);           // the lead drives 5 m/s
  EXPECT_LT(v_max, 5.4);
}

TEST(Simulation, SeededRunsAreDeterministic) {
  SimConfig cfg;
  cfg.sensor.mode = SensorMode::lidar;
  cfg.sensor.lidar.noise_std = 0.05;
  cfg.seed = 11;
  const RunResult a = run("obstacle_avoidance_6mps.json", Family::clothoid, cfg);
  const RunResult b = run("obstacle_avoidance_6mps.json", Family::clothoid, cfg);
  ASSERT_EQ(a.rows.size(), b.rows.size());
  for (std::size_t i = 0; i < a.rows.size(); ++i) {
    ASSERT_EQ(a.rows[i].x, b.rows[i].x);
    ASSERT_EQ(a.rows[i].y, b.rows[i].y);
    ASSERT_EQ(a.rows[i].selected, b.rows[i].selected);
  }
}

// Recording the cycles for the viewer changes no decision; each record is the cycle's: its
// decision equals the trajectory row at its time, and its blocked runs cover its box.
TEST(Simulation, RecordedCyclesAreTheRunsOwn) {
  for (const char* name :
       {"obstacle_avoidance_6mps.json", "crossing_6mps.json", "narrow_gate_10mps_adaptive.json"}) {
    SCOPED_TRACE(name);
    SimConfig cfg;
    const RunResult plain = run(name, Family::clothoid, cfg);
    cfg.record_cycles = true;
    const RunResult rec = run(name, Family::clothoid, cfg);
    EXPECT_TRUE(plain.cycles.empty());
    ASSERT_EQ(plain.rows.size(), rec.rows.size());
    for (std::size_t i = 0; i < rec.rows.size(); ++i) {
      ASSERT_EQ(plain.rows[i].x, rec.rows[i].x);
      ASSERT_EQ(plain.rows[i].selected, rec.rows[i].selected);
    }
    ASSERT_EQ(static_cast<int>(rec.cycles.size()), rec.metrics.plan_cycles);
    std::size_t row = 0;
    for (const CycleRecord& c : rec.cycles) {
      while (row < rec.rows.size() && rec.rows[row].t < c.t - 1e-9) ++row;
      ASSERT_LT(row, rec.rows.size());
      EXPECT_EQ(c.decision.selected, rec.rows[row].selected);
      EXPECT_EQ(c.decision.fallback, rec.rows[row].fallback);
      EXPECT_EQ(c.v_cmd, rec.rows[row].v_cmd);
      EXPECT_EQ(c.fan.tentacles.size(), c.decision.records.size());
      long cells = 0;
      for (const int n : c.blocked_runs) cells += n;
      EXPECT_EQ(cells, long(c.box.ix1 - c.box.ix0 + 1) * (c.box.iy1 - c.box.iy0 + 1));
    }
  }
}

TEST(ScenarioFiles, BadInputNamesPointerAndValue) {
  const auto dir = tentacles::testing::temp_dir("scenarios");
  auto check = [&](const std::string& text, const std::string& fragment) {
    std::ofstream(dir / "s.json") << text;
    SimConfig cfg;
    expect_input_error([&] { load_scenario(dir / "s.json", cfg); }, fragment);
  };
  const std::string road =
      R"("road": {"centerline": [[0, 0], [100, 0]], "width_left": 3.5, "width_right": 3.5})";
  check("{" + road + R"(, "speed": 3})", "/speed = 3: unknown key");
  check("{" + road + R"(, "obstacles": [{"shape": "circle", "center": [10, 0], "radius": -1}]})",
        "/obstacles/0/radius = -1: must be > 0");
  check("{" + road + R"(, "obstacles": [{"shape": "blob"}]})", "/obstacles/0/shape");
  check("{" + road + R"(, "obstacles": [{"shape": "circle", "center": [10], "radius": 1}]})",
        "/obstacles/0/center");
  check("{" + road + R"(, "duration": "long"})", "/duration = \"long\": must be a number");
  check("{" + road + R"(, "duration": 5, "duration": 6})", "duplicate key 'duration'");
  check("{" + road + R"(, "duration": NaN})", "malformed JSON");
  check(R"({"road": {"centerline": [[0, 0], [0, 0]]}})", "/road/centerline/1");
  check(R"({"road": {"centerline": [[0, 0]]}})", "needs at least 2 points");
  check("{" + road + R"(, "planner": {"a0": -1}})", "a0 = -1");
  check("{" + road + R"(, "vehicle": {"mass": "heavy"}})", "/vehicle/mass");
  check("{" + road + R"(, "controller": {"law": "mpc"}})", "/controller/law");
  check("{" + road + R"(, "ego": {"speed": 40}})", "/ego/speed = 40");
  check(R"({"road": {"track_csv": "racetracks/tracks/Nowhere.csv"}})", "/road/track_csv");
  check("", "empty file");
  check("[1, 2]", "must be an object");
  SimConfig cfg;
  expect_input_error([&] { load_scenario(dir / "missing.json", cfg); }, "file not found");
}

TEST(ScenarioFiles, TheFormatExampleIsAcceptedAsWritten) {
  const std::string text = R"({
  "name": "obstacle_avoidance_6mps",
  "duration": 40.0,
  "road": {"centerline": [[0, 0], [100, 0], [200, 20]], "width_left": 3.5, "width_right": 3.5, "closed": false},
  "obstacles": [
    {"shape": "circle", "center": [60, 0.3], "radius": 1.0},
    {"shape": "rectangle", "center": [120, -1.5], "length": 4.5, "width": 1.8, "heading": 0.0},
    {"shape": "polygon", "points": [[150, 1], [152, 1], [152, 3]]},
    {"shape": "circle", "center": [180, 10], "radius": 0.5, "velocity": [0.0, -1.5]}
  ],
  "ego": {"x": 0, "y": 0, "heading": 0, "speed": 6.0},
  "target_speed": 6.0
})";
  SimConfig cfg;
  const Scenario s = parse_scenario(text, "example", cfg, ".");
  EXPECT_EQ(s.world.obstacles.size(), 4u);
  EXPECT_EQ(s.world.obstacles[3].velocity.y(), -1.5);
  EXPECT_EQ(s.reference.points.size(), 3u);
  EXPECT_EQ(s.target_speed, 6.0);
  const RunResult r = simulate(s, cfg);
  EXPECT_GT(r.metrics.plan_cycles, 10);
}

TEST(ScenarioFiles, RaceTrackFromTheDataRoot) {
  SimConfig cfg;
  const Scenario s =
      load_scenario(kScenarios / "track_monza_10mps.json", cfg, TENTACLES_TEST_DATA_ROOT);
  EXPECT_TRUE(s.world.road.closed);
  EXPECT_GT(s.world.road.centerline.size(), 1000u);
  EXPECT_TRUE(s.reference_closed);
}

// A ROS map as the world: every ego cell takes the map cell under its centre, and the footprint
// collides with the map's blocked cells.
TEST(MapWorld, RasterisesTheMapCellForCell) {
  SimConfig cfg;
  const Scenario sc = load_scenario(kScenarios / "map_tsudanuma_corridor_robot.json", cfg);
  ASSERT_TRUE(sc.world.map);
  const GridSpec& m = sc.world.map->spec;
  // An ego grid aligned with the map's cells, 40 m square around a point of the corridor.
  const Pose2 pose{m.origin_x + 2300 * m.resolution, m.origin_y + 1990 * m.resolution, 0.0};
  const GridSpec spec = GridSpec::ego_centred(800, 800, m.resolution);
  const OccupancyGrid g = rasterize(sc.world, pose, spec);
  int blocked = 0;
  for (int iy = 0; iy < spec.ny; ++iy)
    for (int ix = 0; ix < spec.nx; ++ix) {
      const bool map_free = sc.world.map->at(2300 + ix - 400, 1990 + iy - 400) == Cell::free;
      ASSERT_EQ(g.at(ix, iy) == Cell::free, map_free) << ix << " " << iy;
      blocked += !map_free;
    }
  EXPECT_GT(blocked, 0);
  EXPECT_LT(blocked, 800 * 800);
  EXPECT_TRUE(sc.world.map_blocked({m.origin_x - 1.0, 0.0}));  // outside the map
  // A car-sized footprint against the corridor's upper wall (y ≈ 61.1 m) collides with the map.
  Scenario car = sc;
  car.reference.points = {{91.0, 61.0}, {117.5, 61.0}};
  car.ego.y = 61.0;
  SimConfig car_cfg;
  car_cfg.snapshot_every = 0;
  const RunResult r = simulate(car, car_cfg);
  EXPECT_TRUE(r.metrics.collision);
  EXPECT_EQ(r.metrics.collision_with, "map");
}

}  // namespace
