// The adaptive speed policy: its limits, the speed search in place of the dead stop, and the
// restart once a way is free; the constant policy leaves the paper's runs as they were.
#include <gtest/gtest.h>

#include <cmath>

#include "tentacles/agent/speed_policy.hpp"
#include "tentacles/formats/scenario_reader.hpp"
#include "tentacles/sim/simulation.hpp"
#include "test_support.hpp"

namespace tentacles {
namespace {

Decision one_tentacle() {
  Decision d;
  d.selected = 0;
  d.records.resize(1);
  return d;
}

TrackedPath straight_path() {
  TrackedPath p;
  p.kappa = {0.0, 0.0};
  p.s = {0.0, 10.0};
  return p;
}

TEST(SpeedPolicy, CommandIsTheLowestLimitAndAtLeastCreep) {
  SpeedPolicyParams p;
  p.lateral_accel_max = 3.0;
  Decision d = one_tentacle();
  const TrackedPath straight = straight_path();
  const ReferencePath line{{{-10, 0}, {200, 0}}};
  EXPECT_EQ(adaptive_speed(p, {8.0, INFINITY}, d, straight, line, 8.0, 3.0).speed,
            8.0);  // nothing limits
  // v_stop: v·t + v²/(2·2) = 9, the brake's onset t = 2/(2·brake_jerk_max) = 0.1 s
  d.records[0].obstacle_distance = 2.0 + 9.0;
  SpeedCommand c = adaptive_speed(p, {8.0, INFINITY}, d, straight, line, 8.0, 3.0);
  EXPECT_NEAR(c.speed * 0.1 + c.speed * c.speed / 4.0, 9.0, 1e-12);
  EXPECT_EQ(c.reason, SpeedReason::stop);
  // The vehicle's lag delays the brake further: a lower v_stop (onset 0.4 s).
  c = adaptive_speed(p, {8.0, INFINITY, 0.0, 0.3}, d, straight, line, 8.0, 3.0);
  EXPECT_NEAR(c.speed * 0.4 + c.speed * c.speed / 4.0, 9.0, 1e-12);
  EXPECT_LT(c.speed, 5.3);
  EXPECT_NEAR(braking_speed(9.0, 0.0, 2.0, 0.0), 6.0, 1e-12);  // no onset: sqrt(2·2·9)
  TrackedPath bend;
  bend.kappa = {0.0, 0.12};  // v_curve = sqrt(3/0.12) = 5
  bend.s = {0.0, 10.0};
  c = adaptive_speed(p, {8.0, INFINITY}, d, bend, line, 8.0, 3.0);
  EXPECT_DOUBLE_EQ(c.speed, 5.0);
  EXPECT_EQ(c.reason, SpeedReason::curve);
  d.records[0].obstacle_distance = 2.1;  // almost nothing free, but the tentacle is navigable
  c = adaptive_speed(p, {8.0, INFINITY}, d, straight, line, 8.0, 3.0);
  EXPECT_EQ(c.speed, p.creep_speed);
  EXPECT_EQ(c.reason, SpeedReason::creep);
  d.records[0].obstacle_distance = 2.0 + 6.0;  // v_follow = 6/1.5 = 4 < v_stop = 4.70
  c = adaptive_speed(p, {8.0, INFINITY}, d, straight, line, 8.0, 3.0);
  EXPECT_DOUBLE_EQ(c.speed, 4.0);
  EXPECT_EQ(c.reason, SpeedReason::follow);
  d.records[0].obstacle_distance.reset();
  c = adaptive_speed(p, {8.0, 5.5}, d, straight, line, 8.0, 3.0);  // a speed limit
  EXPECT_DOUBLE_EQ(c.speed, 5.5);
  EXPECT_EQ(c.reason, SpeedReason::limit);
}

TEST(SpeedPolicy, AClosingCarLiftsTheComfortBoundsButNotTheLimitsOrObstacles) {
  SpeedPolicyParams p;  // a car at 8.5 m/s closes in from behind
  Decision d = one_tentacle();
  const TrackedPath straight = straight_path();
  const ReferencePath line{{{-10, 0}, {200, 0}}};
  SpeedCommand c = adaptive_speed(p, {6.0, INFINITY, 8.5}, d, straight, line, 6.0, 3.0);
  EXPECT_DOUBLE_EQ(c.speed, 8.5);  // above the target
  EXPECT_EQ(c.reason, SpeedReason::rear);
  c = adaptive_speed(p, {6.0, 7.0, 8.5}, d, straight, line, 6.0, 3.0);
  EXPECT_EQ(c.reason, SpeedReason::limit);     // never above the limit
  d.records[0].obstacle_distance = 2.0 + 9.0;  // v_stop = 5.80
  c = adaptive_speed(p, {6.0, INFINITY, 8.5}, d, straight, line, 6.0, 3.0);
  EXPECT_NEAR(c.speed, 5.8033, 1e-4);  // nor faster than it can stop for what is ahead
  EXPECT_EQ(c.reason, SpeedReason::stop);
  // After a speed search the floor lifts the speed found, within the limit.
  EXPECT_EQ(searched_speed({4.0, INFINITY, 0.0}).reason, SpeedReason::search);
  EXPECT_DOUBLE_EQ(searched_speed({4.0, INFINITY, 8.5}).speed, 8.5);
  EXPECT_DOUBLE_EQ(searched_speed({4.0, 7.0, 8.5}).speed, 7.0);
}

// Above the speed at which the fan stays navigable the next plan finds nothing and the search
// brakes the car back: the command keeps below it, braking at the obstacle rate, and a faster car
// closing in from behind lifts it as it lifts the target.
TEST(SpeedPolicy, TheCommandKeepsTheFanNavigable) {
  const SpeedPolicyParams p;
  const Decision d = one_tentacle();
  const ReferencePath line{{{-10, 0}, {200, 0}}};
  SpeedBounds b{8.0, INFINITY};
  b.navigable = 5.0;
  SpeedCommand c = adaptive_speed(p, b, d, straight_path(), line, 8.0, 3.0);
  EXPECT_DOUBLE_EQ(c.speed, 5.0);
  EXPECT_EQ(c.reason, SpeedReason::navigable);
  SpeedProfile slow{8.0, 0.0}, comfort{8.0, 0.0};
  slow.step(p, c, 0.01);
  comfort.step(p, {5.0, SpeedReason::target}, 0.01);
  EXPECT_NEAR(slow.accel, -p.brake_jerk_max * 0.01, 1e-12);
  EXPECT_NEAR(comfort.accel, -p.jerk_max * 0.01, 1e-12);
  b.rear = 7.0;
  c = adaptive_speed(p, b, d, straight_path(), line, 8.0, 3.0);
  EXPECT_DOUBLE_EQ(c.speed, 7.0);
  EXPECT_EQ(c.reason, SpeedReason::rear);
}

TEST(SpeedPolicy, ALimitZoneAheadIsEnteredAtItsLimit) {
  SpeedPolicyParams p;  // comfort_decel 2: zones are approached at 1 m/s²
  const std::vector<SpeedZone> zones{{100.0, 150.0, 4.0}};
  EXPECT_DOUBLE_EQ(zone_limit(p, zones, 120.0), 4.0);                           // inside
  EXPECT_DOUBLE_EQ(zone_limit(p, zones, 100.0 - 9.0), std::sqrt(16.0 + 18.0));  // 9 m before
  EXPECT_EQ(zone_limit(p, zones, 150.5), INFINITY);                             // past it
  EXPECT_EQ(zone_limit(p, {}, 0.0), INFINITY);
}

TEST(SpeedPolicy, TheGoalScheduleMakesUpLostTime) {
  // 80 m to a goal whose window is [10, 12] s: 8 m/s at t = 1, 10 m/s at t = 3 after a delay.
  EXPECT_DOUBLE_EQ(schedule_speed(80.0, 1.0, 10.0, 12.0, 0.1), 8.0);
  EXPECT_DOUBLE_EQ(schedule_speed(80.0, 3.0, 10.0, 12.0, 0.1), 10.0);
  // Past the middle of the window it aims at the end.
  EXPECT_DOUBLE_EQ(schedule_speed(3.0, 10.95, 10.0, 12.0, 0.1), 3.0 / 1.05);
  EXPECT_TRUE(std::isnan(schedule_speed(-1.0, 1.0, 10.0, 12.0, 0.1)));  // behind
  EXPECT_TRUE(std::isnan(schedule_speed(80.0, 1.0, 10.0, INFINITY, 0.1)));
}

TEST(SpeedPolicy, ATentacleWithinTheFansLimitDoesNotSlowTheCar) {
  SpeedPolicyParams p;  // lateral_accel_max 2, below the fan's amax 3
  Decision d;
  d.selected = 0;
  d.records.resize(1);
  const ReferencePath line{{{-10, 0}, {200, 0}}};
  TrackedPath sharpest;  // κmax(4 m/s) = 3/16
  sharpest.s = {0.0, 10.0};
  sharpest.kappa = {0.0, 3.0 / 16.0};
  const SpeedCommand c = adaptive_speed(p, {6.0, INFINITY}, d, sharpest, line, 4.0, 3.0);
  EXPECT_DOUBLE_EQ(c.speed, 4.0);  // it holds 4 m/s on it, and does not speed up
  EXPECT_EQ(c.reason, SpeedReason::curve);
}

TEST(SpeedPolicy, OnlyTheTentacleWithinReachBoundsTheSpeed) {
  SpeedPolicyParams p;
  Decision d;
  d.selected = 0;
  d.records.resize(1);
  const ReferencePath line{{{-10, 0}, {200, 0}}};
  // Sharp only beyond 30 m; at 2 m/s the car reaches 1 + 4 = 5 m before it could stop.
  TrackedPath outer;
  outer.s = {0.0, 30.0, 31.0};
  outer.kappa = {0.0, 0.0, 0.2};
  EXPECT_EQ(adaptive_speed(p, {2.0, INFINITY}, d, outer, line, 2.0, 3.0).reason,
            SpeedReason::target);
  // At 8 m/s the reach is 16 + 16 = 32 m: the sharp end counts.
  EXPECT_EQ(adaptive_speed(p, {8.0, INFINITY}, d, outer, line, 8.0, 3.0).reason,
            SpeedReason::curve);
}

TEST(SpeedPolicy, ABendAheadLimitsTheSpeedByTheDistanceToIt) {
  SpeedPolicyParams p;
  p.lateral_accel_max = 3.0;
  // Straight for 40 m, then an arc of radius 12 m (a_lat 3: 6 m/s there).
  ReferencePath r;
  for (double x = -10; x <= 40; x += 1) r.points.push_back({x, 0});
  for (int k = 1; k <= 40; ++k) {
    const double a = k * 0.05;
    r.points.push_back({40 + 12 * std::sin(a), 12 - 12 * std::cos(a)});
  }
  const double v = reference_speed(p, r, 10.0);
  // Reachable from 6 m/s at the bend by braking at 2 m/s² over about 40 m: sqrt(36 + 160) = 14.
  EXPECT_NEAR(v, 14.0, 0.7);
  EXPECT_GT(reference_speed(p, r, 3.0), 6.0);  // at 3 m/s the bend lies beyond the look-ahead
  EXPECT_EQ(reference_speed(p, ReferencePath{{{-10, 0}, {100, 0}}}, 10.0), INFINITY);
}

TEST(SpeedPolicy, TheProfileKeepsComfortRatesAndJerkAndSettlesWithoutOvershoot) {
  SpeedPolicyParams p;
  const double dt = 0.05;
  for (const double goal : {0.0, 3.0, 14.0}) {
    const SpeedCommand cmd{goal, SpeedReason::target};
    SpeedProfile prof{goal > 5.0 ? 2.0 : 10.0, 0.0};
    const bool rising = goal > prof.speed;
    double a_last = 0.0;
    for (int k = 0; k < 400; ++k) {
      prof.step(p, cmd, dt);
      ASSERT_LE(prof.accel, p.comfort_accel + 1e-12);
      ASSERT_GE(prof.accel, -p.comfort_decel - 1e-12);
      ASSERT_LE(std::abs(prof.accel - a_last), p.jerk_max * dt + 1e-12);
      if (rising)
        ASSERT_LE(prof.speed, goal + 1e-9) << "step " << k;
      else
        ASSERT_GE(prof.speed, goal - 1e-9) << "step " << k;
      a_last = prof.accel;
    }
    EXPECT_NEAR(prof.speed, goal, 1e-6);
    EXPECT_NEAR(prof.accel, 0.0, 1e-6);
  }
  // Braking for an obstacle builds up at brake_jerk_max; for a bend at jerk_max.
  SpeedProfile follow{10.0, 0.0}, bend{10.0, 0.0};
  follow.step(p, {5.0, SpeedReason::follow}, dt);
  bend.step(p, {5.0, SpeedReason::curve}, dt);
  EXPECT_DOUBLE_EQ(follow.accel, -p.brake_jerk_max * dt);
  EXPECT_DOUBLE_EQ(bend.accel, -p.jerk_max * dt);
  // A brake is let off at brake_jerk_max too, never in one step.
  SpeedProfile off{5.0, -2.0};
  off.step(p, {8.0, SpeedReason::target}, dt);
  EXPECT_DOUBLE_EQ(off.accel, -2.0 + p.brake_jerk_max * dt);
  // Fed forward, the target leads the profile by accel/gain.
  EXPECT_DOUBLE_EQ((SpeedProfile{5.0, 1.5}.vehicle_target(0.5)), 8.0);
}

// With a faster car closing in, the command rises toward rear_accel at brake_jerk_max, whatever
// binds it (here the limit); without one, toward comfort_accel at jerk_max.
TEST(SpeedPolicy, AClosingCarMakesTheCommandRiseSooner) {
  SpeedPolicyParams p;
  Decision d = one_tentacle();
  const TrackedPath straight = straight_path();
  const ReferencePath line{{{-10, 0}, {200, 0}}};
  const SpeedCommand pressed = adaptive_speed(p, {6.0, 9.0, 12.0}, d, straight, line, 6.0, 3.0);
  EXPECT_EQ(pressed.reason, SpeedReason::limit);
  EXPECT_TRUE(pressed.pressed);
  const SpeedCommand free = adaptive_speed(p, {9.0, 9.0, 0.0}, d, straight, line, 6.0, 3.0);
  EXPECT_FALSE(free.pressed);
  EXPECT_TRUE(searched_speed({4.0, 9.0, 12.0}).pressed);
  SpeedProfile a{6.0, 0.0}, b{6.0, 0.0};
  a.step(p, pressed, 0.05);
  b.step(p, free, 0.05);
  EXPECT_DOUBLE_EQ(a.accel, p.brake_jerk_max * 0.05);
  EXPECT_DOUBLE_EQ(b.accel, p.jerk_max * 0.05);
  for (int k = 0; k < 40; ++k) a.step(p, pressed, 0.05);
  EXPECT_LE(a.speed, 9.0 + 1e-9);  // and settles at the command without overshoot
}

// A 7 m road with a 2 m obstacle leaving a 3.3 m gap: narrower than the clothoid zone at 6 m/s
// (3.44 m), wide enough below about 4 m/s.
const char* kGapRoad = R"({"name": "gap", "duration": 60,
  "road": {"centerline": [[0, 0], [150, 0]], "width_left": 3.5, "width_right": 3.5},
  "obstacles": [{"shape": "circle", "center": [60, -0.8], "radius": 1.0}],
  "ego": {"speed": 6}, "target_speed": 6})";

RunResult run_text(const std::string& text, const std::string& mode) {
  return testing::run_scenario_text(
      text, [&](SimConfig& c) { c.speed.mode = parse_enum<SpeedMode>(mode, "mode"); });
}

TEST(SpeedSearch, SlowsToPassInsteadOfBrakingInFallback) {
  const RunResult constant = run_text(kGapRoad, "constant");
  EXPECT_GT(constant.metrics.fallback_cycles, 0);  // the paper's behaviour: it brakes to slow
  const RunResult adaptive = run_text(kGapRoad, "adaptive");
  EXPECT_TRUE(adaptive.metrics.completed);
  EXPECT_FALSE(adaptive.metrics.collision);
  EXPECT_EQ(adaptive.metrics.fallback_cycles, 0);  // the lower speeds always had a way
  EXPECT_GT(adaptive.metrics.search_cycles, 0);
  double v_min = INFINITY;  // it slowed down to pass, without stopping
  for (const TrajectoryRow& r : adaptive.rows) v_min = std::min(v_min, r.v);
  EXPECT_LT(v_min, 4.5);
  EXPECT_GT(v_min, 1.0);
}

TEST(SpeedSearch, AStoppedCarRestartsOnceTheWayIsFree) {
  // A box across the whole lane 6.5 m ahead until t = 6 s; then it leaves sideways.
  const char* text = R"({"name": "restart", "duration": 40,
    "road": {"centerline": [[0, 0], [120, 0]], "width_left": 2.5, "width_right": 2.5},
    "obstacles": [{"shape": "rectangle", "center": [7.5, 0], "length": 2, "width": 5,
                   "waypoints": [[0, 7.5, 0], [6, 7.5, 0], [9, 7.5, 30]]}],
    "ego": {"speed": 0}, "target_speed": 5})";
  const RunResult r = run_text(text, "adaptive");
  EXPECT_TRUE(r.metrics.completed);
  EXPECT_FALSE(r.metrics.collision);
  bool stopped_while_blocked = false;
  double x_at_6 = 0.0;
  for (const TrajectoryRow& row : r.rows) {
    if (row.t > 1.0 && row.t < 6.0 && row.v < 0.05 && row.fallback) stopped_while_blocked = true;
    if (std::abs(row.t - 6.0) < 1e-6) x_at_6 = row.x;
  }
  EXPECT_TRUE(stopped_while_blocked);  // it crept up, then waited in front of the box ...
  EXPECT_LT(x_at_6 + 1.86, 6.5);       // ... without touching it ...
  EXPECT_GT(r.rows.back().x, 100.0);   // ... and went on once it had gone
}

TEST(SpeedPolicy, AdaptiveIsTheDefaultAndConstantHoldsTheTarget) {
  EXPECT_EQ(to_string(SimConfig{}.speed.mode), "adaptive");
  EXPECT_EQ(to_string(SimConfig{}.controller.path_frame), "velocity");
  const RunResult r = run_text(kGapRoad, "constant");
  EXPECT_EQ(r.metrics.search_cycles, 0);
  EXPECT_DOUBLE_EQ(r.rows[10].v, 6.0);  // before the obstacle, the target as given
}

// The paper-figure scenarios state the paper's constant speed, body-axis tracking and reference,
// and each has an adaptive twin that differs only there.
TEST(SpeedPolicy, PaperScenariosStateConstantAndHaveAdaptiveTwins) {
  for (const char* name :
       {"obstacle_avoidance_6mps", "narrow_gate_10mps", "narrow_gate_15mps", "winding_road_6mps"}) {
    const std::string dir = std::string(TENTACLES_TEST_SOURCE_DIR) + "/datasets/scenarios/";
    SimConfig paper, twin;
    const Scenario a = load_scenario(dir + name + ".json", paper);
    const Scenario b = load_scenario(dir + name + "_adaptive.json", twin);
    EXPECT_EQ(to_string(paper.speed.mode), "constant") << name;
    EXPECT_EQ(to_string(paper.controller.path_frame), "heading") << name;
    EXPECT_EQ(to_string(paper.offset.mode), "none") << name;    // the paper's reference, as given
    EXPECT_EQ(paper.vehicle.accel_time_constant, 0.0) << name;  // the literal vehicle, no lag
    EXPECT_EQ(to_string(twin.speed.mode), "adaptive") << name;
    EXPECT_EQ(to_string(twin.offset.mode), "avoid") << name;
    EXPECT_EQ(to_string(twin.controller.path_frame), "velocity") << name;
    EXPECT_EQ(b.name, a.name + "_adaptive");
    EXPECT_EQ(a.world.obstacles.size(), b.world.obstacles.size());
    EXPECT_EQ(a.target_speed, b.target_speed);
  }
}

}  // namespace
}  // namespace tentacles
