// The agents by name (sim/agents.hpp) and the idm_lane peer: the lane centre with IDM on the
// lead, no avoidance.
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <tuple>

#include "tentacles/peers/frenet.hpp"
#include "tentacles/peers/idm_lane.hpp"
#include "tentacles/peers/polynomial.hpp"
#include "tentacles/peers/route.hpp"
#include "tentacles/sim/agents.hpp"
#include "test_support.hpp"

namespace tentacles {
namespace {

// A straight road; a box across the lane at x = 60, and a car ahead at 5 m/s in the next lane.
const char* kBoxInLane = R"({"name": "box_in_lane", "duration": 30,
    "road": {"centerline": [[0, 0], [300, 0]], "width_left": 5, "width_right": 2},
    "obstacles": [{"shape": "rectangle", "center": [60, 0], "length": 2, "width": 3},
                  {"shape": "rectangle", "center": [40, 3.5], "length": 4.5, "width": 1.8,
                   "velocity": [5, 0]}],
    "ego": {"speed": 8}, "target_speed": 8})";

// A lead car at 5 m/s, 30 m ahead in the ego's lane.
const char* kLeadCar = R"({"name": "lead_car", "duration": 40,
    "road": {"centerline": [[0, 0], [400, 0]], "width_left": 2, "width_right": 2},
    "obstacles": [{"shape": "rectangle", "center": [30, 0], "length": 4.5, "width": 1.8,
                   "velocity": [5, 0]}],
    "ego": {"speed": 10}, "target_speed": 10})";

TEST(Agents, EveryAgentIsNamedAndUnknownNamesListThem) {
  for (const char* name : {"clothoid", "circular", "vh2008", "idm_lane"})
    EXPECT_TRUE(is_agent(name)) << name;
  SimConfig c;
  set_agent(c, "circular");
  EXPECT_EQ(c.family, Family::circular);
  EXPECT_EQ(agent_name(c), "circular");
  testing::expect_input_error([&] { set_agent(c, "nope"); }, "idm_lane");
}

TEST(Agents, AnAddedAgentRunsUntilRemoved) {
  int made = 0;
  add_agent({"test_added", "stands still", [&made](const AgentContext& ctx) {
               ++made;
               IdmLaneParams p;
               Mission m = ctx.mission;
               m.target_speed = 0.001;
               return std::make_unique<IdmLaneAgent>(p, ctx.config.vehicle, ctx.config.controller,
                                                     ctx.config.speed,
                                                     control_steps_per_plan(ctx.config), m);
             }});
  testing::expect_input_error([] { add_agent({"test_added", "", nullptr}); }, "taken");
  const RunResult r =
      testing::run_scenario_text(kLeadCar, [](SimConfig& c) { set_agent(c, "test_added"); });
  EXPECT_EQ(made, 1);
  EXPECT_LT(r.metrics.distance, 60.0);  // it slowed from 10 m/s toward a standstill
  remove_agent("test_added");
  EXPECT_FALSE(is_agent("test_added"));
}

TEST(IdmLane, StopsBehindABoxInItsLaneAndIgnoresTheNextLane) {
  const RunResult r =
      testing::run_scenario_text(kBoxInLane, [](SimConfig& c) { set_agent(c, "idm_lane"); });
  EXPECT_FALSE(r.metrics.collision);
  EXPECT_FALSE(r.metrics.completed);  // no avoidance: it waits behind the box
  const TrajectoryRow& last = r.rows.back();
  EXPECT_LT(last.v, 0.05);
  const double front = last.x + 0.5 * (VehicleParams{}.lf - VehicleParams{}.lr) + 0.5 * 4.25;
  EXPECT_NEAR(59.0 - front, IdmLaneParams{}.min_gap, 0.3);  // s0 from the box's face
  EXPECT_LT(std::abs(last.y), 0.05);                        // on the lane centre
}

TEST(IdmLane, FollowsALeadCarAtItsSpeed) {
  const RunResult r =
      testing::run_scenario_text(kLeadCar, [](SimConfig& c) { set_agent(c, "idm_lane"); });
  EXPECT_FALSE(r.metrics.collision);
  const TrajectoryRow& last = r.rows.back();
  EXPECT_NEAR(last.v, 5.0, 0.1);
  // At 5 m/s IDM's equilibrium gap is s*/sqrt(1 − (v/v0)^4): 8.5 m / 0.968.
  const double lead_rear = 30.0 + 5.0 * last.t - 2.25;
  const double front = last.x + 0.5 * (VehicleParams{}.lf - VehicleParams{}.lr) + 2.125;
  EXPECT_NEAR(lead_rear - front, 8.5 / std::sqrt(1.0 - std::pow(0.5, 4.0)), 0.5);
}

TEST(IdmLane, IdmIsNuPlans) {
  const IdmParams p = idm_of(IdmLaneParams{});
  EXPECT_DOUBLE_EQ(idm_accel(p, 0.0, 10.0, INFINITY, 0.0), p.accel_max);
  EXPECT_DOUBLE_EQ(idm_accel(p, 10.0, 10.0, INFINITY, 0.0), 0.0);
  // Standing s0 behind a standing lead, or nearer (the gap floored at s0): it stays.
  EXPECT_DOUBLE_EQ(idm_accel(p, 0.0, 10.0, p.min_gap, 0.0), 0.0);
  EXPECT_DOUBLE_EQ(idm_accel(p, 0.0, 10.0, 0.5 * p.min_gap, 0.0), 0.0);
  // Closing fast on a standing lead: the clamp, −b.
  EXPECT_DOUBLE_EQ(idm_accel(p, 10.0, 10.0, 5.0, 0.0), -p.decel_max);
  IdmLaneParams bad;
  bad.accel_max = 0.0;
  EXPECT_THROW(validate(bad), InputError);
}

TEST(Frenet, ThePolynomialsMeetTheirEndStates) {
  const Polynomial q = quintic(0.5, 1.0, -0.3, 3.5, 0.0, 0.0, 4.0);
  EXPECT_DOUBLE_EQ(q.x(0.0), 0.5);
  EXPECT_DOUBLE_EQ(q.dx(0.0), 1.0);
  EXPECT_DOUBLE_EQ(q.ddx(0.0), -0.3);
  EXPECT_NEAR(q.x(4.0), 3.5, 1e-12);
  EXPECT_NEAR(q.dx(4.0), 0.0, 1e-12);
  EXPECT_NEAR(q.ddx(4.0), 0.0, 1e-12);
  const Polynomial p = quartic(2.0, 6.0, 0.5, 10.0, 0.0, 3.0);
  EXPECT_DOUBLE_EQ(p.x(0.0), 2.0);
  EXPECT_DOUBLE_EQ(p.dx(0.0), 6.0);
  EXPECT_NEAR(p.dx(3.0), 10.0, 1e-12);
  EXPECT_NEAR(p.ddx(3.0), 0.0, 1e-12);
}

// A box in the lane, room to pass on the left.
const char* kPassBox = R"({"name": "pass_box", "duration": 40,
    "road": {"centerline": [[0, 0], [200, 0]], "width_left": 5.5, "width_right": 2},
    "obstacles": [{"shape": "rectangle", "center": [50, 0], "length": 3, "width": 2.5}],
    "ego": {"speed": 8}, "target_speed": 8})";

TEST(Frenet, PassesABoxAndComesBackToTheRoute) {
  const RunResult r =
      testing::run_scenario_text(kPassBox, [](SimConfig& c) { set_agent(c, "frenet"); });
  EXPECT_FALSE(r.metrics.collision);
  EXPECT_TRUE(r.metrics.completed);
  double beside = 0.0;
  for (const TrajectoryRow& row : r.rows)
    if (std::abs(row.x - 50.0) < 1.0) beside = row.y;
  EXPECT_GT(beside, 1.25 + 0.9);  // it went round on the left
  // and back toward the route (its cost asks for the route; each replan's fresh end time makes
  // the way back slow)
  EXPECT_LT(std::abs(r.rows.back().y), 1.0);
  EXPECT_LE(r.metrics.max_lateral_accel, 3.0 + 0.5);  // the candidates' limit, tracked
}

TEST(Frenet, StopsBeforeABoxAcrossTheRoad) {
  const RunResult r = testing::run_scenario_text(kBoxInLane, [](SimConfig& c) {
    set_agent(c, "frenet");
    c.frenet.max_offset = 1.0;  // no room to pass: 3 m box on a lane it may leave by 1 m
  });
  EXPECT_FALSE(r.metrics.collision);
  EXPECT_FALSE(r.metrics.completed);
  EXPECT_LT(r.rows.back().v, 0.05);
  EXPECT_LT(r.rows.back().x, 59.0 - 2.0);
}

// A circle of radius 25 m as a polygon of 5 m chords: the spline through it passes through every
// vertex and bends as the circle does everywhere, across a closed line's seam too, where the
// polygon's heading turns 0.2 rad at once at each vertex.
TEST(Route, TheSplineThroughAPolygonBendsAsItsCircle) {
  const double R = 25.0;
  const int n = 31;
  std::vector<Vec2> polygon;
  for (int i = 0; i < n; ++i)
    polygon.emplace_back(R * std::cos(2 * M_PI * i / n), R * std::sin(2 * M_PI * i / n));
  const std::vector<Vec2> closed = spline_through(polygon, true, 0.5);
  ASSERT_GT(closed.size(), 300u);
  EXPECT_GT((closed.back() - closed.front()).norm(), 0.4);  // the first point is not repeated
  for (const Vec2& v : polygon)
    EXPECT_TRUE(std::any_of(closed.begin(), closed.end(),
                            [&](const Vec2& q) { return (q - v).norm() < 1e-9; }));
  std::vector<Vec2> loop = closed;
  loop.insert(loop.end(), closed.begin(), closed.begin() + 40);  // across the seam
  const TrackedPath p = path_through(loop);
  for (std::size_t k = 1; k + 1 < p.kappa.size(); ++k)
    EXPECT_NEAR(p.kappa[k], 1.0 / R, 0.1 / R) << k;
  // An open line keeps its ends.
  const std::vector<Vec2> open = spline_through(polygon, false, 0.5);
  EXPECT_NEAR((open.front() - polygon.front()).norm(), 0.0, 1e-12);
  EXPECT_NEAR((open.back() - polygon.back()).norm(), 0.0, 1e-12);
}

// A road given by 5 m points, as the race tracks are: a box to pass, then a hairpin. Each replan
// starts from the plan's own lateral acceleration (Werling), so the way round the box and into
// the bend does not drift off; restarting each from none, it left the road or stopped in these.
std::string hairpin(double speed, double half_width, double box_y, double radius) {
  std::string line = "[[0, 0]";
  for (int i = 1; i <= 12; ++i) line += ", [" + std::to_string(5 * i) + ", 0]";
  for (int i = 1; i <= 16; ++i) {
    const double a = M_PI * i / 16;
    line += ", [" + std::to_string(60 + radius * std::sin(a)) + ", " +
            std::to_string(radius - radius * std::cos(a)) + "]";
  }
  for (int i = 1; i <= 20; ++i)
    line += ", [" + std::to_string(60 - 5 * i) + ", " + std::to_string(2 * radius) + "]";
  const std::string w = std::to_string(half_width), v = std::to_string(speed);
  return R"({"name": "hairpin", "duration": 40, "road": {"centerline": )" + line +
         R"(], "width_left": )" + w + R"(, "width_right": )" + w +
         R"(}, "obstacles": [{"shape": "rectangle", "center": [35, )" + std::to_string(box_y) +
         R"(], "length": 3, "width": 2}], "ego": {"speed": )" + v + R"(}, "target_speed": )" + v +
         "}";
}

TEST(Frenet, PassesABoxAndDrivesAHairpinOfFiveMetrePoints) {
  for (const auto& [speed, box_y, radius] :
       {std::tuple{10.0, -0.5, 25.0}, {10.0, 0.5, 15.0}, {15.0, 0.5, 25.0}, {15.0, 1.5, 15.0}}) {
    const RunResult r = testing::run_scenario_text(hairpin(speed, 3.5, box_y, radius),
                                                   [](SimConfig& c) { set_agent(c, "frenet"); });
    EXPECT_FALSE(r.metrics.collision)
        << speed << " " << box_y << " " << radius << ": " << r.metrics.collision_with;
    EXPECT_TRUE(r.metrics.completed) << speed << " " << box_y << " " << radius;
  }
}

TEST(Frenet, BadParametersAreRejected) {
  FrenetParams p;
  p.offsets = 4;
  EXPECT_THROW(validate(p), InputError);
  p = FrenetParams{};
  p.t_max = 1.0;
  EXPECT_THROW(validate(p), InputError);
}

}  // namespace
}  // namespace tentacles
