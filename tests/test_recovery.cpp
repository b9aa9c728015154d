// The recovery (recovery.hpp): a car standing with nothing navigable reverses along a clear arc
// that turns it toward the reference, and drives on; the vehicle reverses only in reverse gear.
#include <cmath>

#include "tentacles/agent/recovery.hpp"
#include "tentacles/formats/scenario_reader.hpp"
#include "tentacles/sim/simulation.hpp"
#include "test_support.hpp"

using namespace tentacles;
using tentacles::testing::set_cell;

namespace {

GridSpec small_grid() {
  GridSpec g;
  g.nx = g.ny = 160;
  g.origin_x = g.origin_y = -20.0;
  g.resolution = 0.25;
  return g;
}

// A wall across the way back, `behind` metres behind the reference point.
BitGrid wall_behind(double behind) {
  OccupancyGrid g(small_grid(), Cell::free);
  for (double y = -3.0; y <= 3.0; y += 0.25) set_cell(g, -behind, y, Cell::occupied);
  return pack(g);
}

}  // namespace

TEST(Recovery, TheWayBackIsCheckedAgainstTheBodySwept) {
  const VehicleParams car;  // rear 2.14 m behind the CoG
  const double rear = car.body_rear();
  EXPECT_TRUE(reverse_clear(pack(OccupancyGrid(small_grid(), Cell::free)), car, 0.3, 4.0, 0.3));
  // A wall 1 m behind the bumper: reversing 0.5 m is clear, 1 m is not, nor with the clearance.
  const BitGrid wall = wall_behind(rear + 1.0);
  EXPECT_TRUE(reverse_clear(wall, car, 0.0, 0.5, 0.3));
  EXPECT_FALSE(reverse_clear(wall, car, 0.0, 1.0, 0.0));
  EXPECT_FALSE(reverse_clear(wall, car, 0.0, 0.8, 0.3));
  // A cell beside the car, within the clearance where it stands: reversing straight away from
  // it is allowed, turning the body into it is not.
  OccupancyGrid side(small_grid(), Cell::free);
  set_cell(side, 0.0, 0.5 * car.width + 0.15, Cell::occupied);
  EXPECT_TRUE(reverse_clear(pack(side), car, 0.0, 4.0, 0.3));
  EXPECT_FALSE(reverse_clear(pack(side), car, -car.steer_max, 4.0, 0.3));
}

// Reversing at the wheel angle chosen turns the heading toward the reference, on the vehicle
// model itself.
TEST(Recovery, ReversingTurnsTheHeadingTowardTheReference) {
  VehicleParams car;
  for (const double error : {-0.8, -0.2, 0.2, 0.8}) {
    VehicleState s;
    const double steer = reverse_steer(error, car.steer_max);
    for (int i = 0; i < 3000; ++i) s = step_vehicle(s, car, steer, -1.0, 0.0, true);
    EXPECT_LT(s.vx, -0.5);
    EXPECT_GT(s.psi * error, 0.0) << error;  // the heading moved the way the error asks
  }
  EXPECT_EQ(reverse_steer(0.0, car.steer_max), 0.0);
  EXPECT_EQ(reverse_steer(-2.0, car.steer_max), car.steer_max);
}

// Out of reverse gear a speed target below zero brakes to a stop and no further (the speed
// command fed forward dips below zero while it brakes); in it the car backs, and a brake there
// slows the backing car.
TEST(Recovery, OnlyTheReverseGearDrivesBackward) {
  for (const VehicleModel model : {VehicleModel::dynamic, VehicleModel::ks}) {
    VehicleParams car;
    car.model = model;
    VehicleState s;
    s.vx = 1.0;
    for (int i = 0; i < 3000; ++i) s = step_vehicle(s, car, 0.0, -2.0);
    EXPECT_EQ(s.vx, 0.0);
    for (int i = 0; i < 3000; ++i) s = step_vehicle(s, car, 0.0, -1.0, 0.0, true);
    EXPECT_NEAR(s.vx, -1.0, 0.05);
    for (int i = 0; i < 3000; ++i) s = step_vehicle(s, car, 0.0, 0.0, 3.0);
    EXPECT_EQ(s.vx, 0.0);
  }
}

// The issue's case, small: a car standing 0.7 m from the road edge and facing it at 46°. Every
// tentacle starts inside the edge's zone, so under the paper's rule it stands for ever; with the
// recovery it backs out, turned toward the road, and drives to the end. The paper's constant
// mode keeps its stop.
TEST(Recovery, ACarFacingTheRoadEdgeBacksOutAndDrivesOn) {
  const std::string text = R"({"name": "facing_the_edge", "duration": 40.0,
    "road": {"centerline": [[0, 0], [120, 0]], "width_left": 3.5, "width_right": 3.5},
    "obstacles": [], "ego": {"x": 10, "y": 1.0, "heading": 0.8, "speed": 0.0},
    "target_speed": 6.0})";
  auto run = [&](bool recovery, SpeedMode mode) {
    SimConfig cfg;
    const Scenario sc = parse_scenario(text, "facing_the_edge", cfg, ".");
    cfg.recovery.enabled = recovery;
    cfg.speed.mode = mode;
    return simulate(sc, cfg);
  };
  const RunResult off = run(false, SpeedMode::adaptive);
  EXPECT_FALSE(off.metrics.completed);
  EXPECT_LT(off.metrics.distance, 0.1);
  const RunResult on = run(true, SpeedMode::adaptive);
  EXPECT_TRUE(on.metrics.completed);
  EXPECT_FALSE(on.metrics.collision);
  int reversing = 0;
  double v_min = 0.0;
  for (const TrajectoryRow& row : on.rows) {
    reversing += row.reason == SpeedReason::recovery;
    v_min = std::min(v_min, row.v);
  }
  EXPECT_GT(reversing, 100);
  EXPECT_GE(v_min, -RecoveryParams{}.speed - 0.05);
  EXPECT_LT(v_min, -0.5);
  const RunResult paper = run(true, SpeedMode::constant);
  for (const TrajectoryRow& row : paper.rows) ASSERT_GE(row.v, 0.0);
}
