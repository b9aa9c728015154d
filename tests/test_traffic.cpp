// Reactive traffic (traffic.hpp): a recorded vehicle replays its recording until the ego, or a
// vehicle that left its own, is ahead on its path within IDM's desired gap, then follows IDM.
#include <gtest/gtest.h>

#include <cmath>

#include "tentacles/sim/collision.hpp"
#include "tentacles/sim/traffic.hpp"
#include "test_support.hpp"

namespace tentacles {
namespace {

// A car driving along y = lane from x = -40 at 10 m/s, recorded every 0.1 s for 10 s.
Obstacle recorded_car(double lane, double x0 = -40.0) {
  Obstacle o;
  o.shape = Obstacle::Shape::rectangle;
  o.length = 4.5;
  o.width = 1.8;
  for (int k = 0; k <= 100; ++k) {
    o.waypoints.push_back({0.1 * k, x0 + 1.0 * k, lane});
    o.waypoint_headings.push_back(0.0);
  }
  o.center = {x0, lane};
  o.present = {{0.0, 10.0}};
  return o;
}

// The ego standing at the origin, heading +x.
EgoOutline standing_ego() {
  VehicleParams v;
  return {footprint(v, {0.0, 0.0, 0.0}), {0.0, 0.0}};
}

double gap_to_ego(const World& w, double t) {
  const std::vector<Vec2> fp = standing_ego().footprint;
  return footprint_distance(fp, w.obstacles.front().at(t));
}

// The traffic of `cars` driven for 10 s around the standing ego.
Traffic driven(const std::vector<Obstacle>& cars, TrafficMode mode) {
  World w;
  w.obstacles = cars;
  TrafficParams p;
  p.mode = mode;
  Traffic traffic(w, p, 10.0);
  for (int k = 0; k < 100; ++k) traffic.update(0.1 * k, standing_ego());
  return traffic;
}

TEST(Traffic, RecordedTrafficDrivesThroughTheEgo) {
  const Traffic traffic = driven({recorded_car(0.0)}, TrafficMode::recorded);
  EXPECT_EQ(traffic.reacting(), 0);
  EXPECT_DOUBLE_EQ(gap_to_ego(traffic.world(), 4.0), 0.0);  // it passes through the standing ego
}

TEST(Traffic, AReactiveCarStopsBehindTheEgo) {
  const Traffic traffic = driven({recorded_car(0.0)}, TrafficMode::reactive);
  EXPECT_EQ(traffic.reacting(), 1);
  double closest = INFINITY;
  for (double t = 0.0; t <= 10.0; t += 0.05)
    closest = std::min(closest, gap_to_ego(traffic.world(), t));
  EXPECT_GT(closest, TrafficParams{}.min_gap * 0.5);  // never into the ego
  const Obstacle& o = traffic.world().obstacles.front();
  const Vec2 at9 = o.at(9.0).center, at10 = o.at(10.0).center;
  EXPECT_LT((at10 - at9).norm(), 0.05);  // it stands behind the ego, not beside or past it
  EXPECT_LT(at10.x(), -2.25);
  EXPECT_TRUE(o.present_at(10.0));  // and stays, as it has not reached its path's end
}

TEST(Traffic, ACarInAnotherLaneReplaysItsRecording) {
  const Obstacle car = recorded_car(3.5);
  const Traffic traffic = driven({car}, TrafficMode::reactive);
  EXPECT_EQ(traffic.reacting(), 0);
  for (double t = 0.0; t <= 10.0; t += 0.37) {
    EXPECT_EQ(traffic.world().obstacles.front().at(t).center, car.at(t).center);
    EXPECT_EQ(traffic.world().obstacles.front().present_at(t), car.present_at(t));
  }
}

TEST(Traffic, TheCarBehindAReactingCarReactsToo) {
  // The second 15 m behind the first, at the same speed.
  const Traffic traffic =
      driven({recorded_car(0.0, -30.0), recorded_car(0.0, -45.0)}, TrafficMode::reactive);
  EXPECT_EQ(traffic.reacting(), 2);
  for (double t = 0.0; t <= 10.0; t += 0.05)
    EXPECT_GT(footprint_distance(traffic.world().obstacles[0].at(t).outline(),
                                 traffic.world().obstacles[1].at(t)),
              0.0)
        << "t = " << t;
}

// In closed loop: the ego stops before a box across the road; a recorded car closes on it at
// 10 m/s. Replayed, it rear-ends the ego; reactive, it stops behind it. (The speed policy's
// floor behind a faster car is off: the ego is to wait, not to flee.)
const char* kClosingFromBehind = R"({"name": "closing", "duration": 12,
    "road": {"centerline": [[-60, 0], [200, 0]], "width_left": 2.5, "width_right": 2.5},
    "obstacles": [{"shape": "rectangle", "center": [25, 0], "length": 2, "width": 5},
                  {"shape": "rectangle", "center": [-30, 0], "length": 4.5, "width": 1.8,
                   "waypoints": [[0, -30, 0], [12, 90, 0]]}],
    "ego": {"speed": 3}, "target_speed": 3, "speed_policy": {"rear_range": 0}})";

TEST(Traffic, InTheLoopTheReplayRearEndsAndTheReactiveCarFollows) {
  const RunResult replay = testing::run_scenario_text(kClosingFromBehind, [](SimConfig&) {});
  ASSERT_TRUE(replay.metrics.collision);
  EXPECT_EQ(replay.metrics.collision_side, "rear");
  EXPECT_TRUE(replay.traffic.empty());
  const RunResult reactive = testing::run_scenario_text(
      kClosingFromBehind, [](SimConfig& c) { c.traffic.mode = TrafficMode::reactive; });
  EXPECT_FALSE(reactive.metrics.collision);
  EXPECT_GE(reactive.metrics.time, 11.9);  // it waited before the box to the end
  EXPECT_EQ(reactive.metrics.reacting_vehicles, 1);
  ASSERT_EQ(reactive.traffic.size(), 2u);  // the obstacles as they drove, for the verdict
  EXPECT_GT(reactive.traffic.back().waypoints.size(), 2u);
}

TEST(Traffic, BadParametersAreRejected) {
  TrafficParams p;
  p.min_gap = -1.0;
  EXPECT_THROW(validate(p), InputError);
  p = TrafficParams{};
  p.period = 0.0;
  EXPECT_THROW(validate(p), InputError);
}

}  // namespace
}  // namespace tentacles
