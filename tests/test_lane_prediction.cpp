// Traffic predicted along its lane: a car in a bend is carried round it, not straight across the
// lanes inside; off any lanelet heading its way it goes straight on; and, like the straight
// model, the prediction reads nothing of the recording's future.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "tentacles/agent/lane_prediction.hpp"
#include "tentacles/sim/sensing.hpp"

namespace tentacles {
namespace {

constexpr double kR = 30.0;  // [m] radius of the bend's centre line

// A lanelet 4 m wide whose centre line is an arc of radius kR about (0, kR), from angle a0 to
// a1 [rad], counter-clockwise from the origin.
Lanelet bend(long id, double a0, double a1) {
  Lanelet l;
  l.id = id;
  for (int k = 0; k <= 40; ++k) {
    const double a = a0 + (a1 - a0) * k / 40.0;
    const Vec2 out(std::sin(a), -std::cos(a));  // away from the bend's centre
    const Vec2 c = Vec2(0, kR) + kR * out;
    l.center.push_back(c);
    l.left.push_back(c - 2.0 * out);
    l.right.push_back(c + 2.0 * out);
  }
  return l;
}

// A straight lanelet 4 m wide from `a` to `b`.
Lanelet straight(long id, Vec2 a, Vec2 b) {
  Lanelet l;
  l.id = id;
  const Vec2 d = (b - a).normalized(), n(-d.y(), d.x());
  for (int k = 0; k <= 10; ++k) {
    const Vec2 c = a + (b - a) * (k / 10.0);
    l.center.push_back(c);
    l.left.push_back(c + 2.0 * n);
    l.right.push_back(c - 2.0 * n);
  }
  return l;
}

Obstacle car_at(Vec2 c, double heading) {
  Obstacle o;
  o.shape = Obstacle::Shape::rectangle;
  o.center = c;
  o.length = 4.0;
  o.width = 2.0;
  o.heading = heading;
  return o;
}

TEST(LanePrediction, PoseAtFollowsThePolylineAndGoesOnStraight) {
  const Polyline p({{0, 0}, {10, 0}, {10, 10}});
  const Pose2 a = p.pose_at(4.0);
  EXPECT_NEAR(a.x, 4.0, 1e-12);
  EXPECT_NEAR(a.psi, 0.0, 1e-12);
  const Pose2 b = p.pose_at(15.0);
  EXPECT_NEAR(b.x, 10.0, 1e-12);
  EXPECT_NEAR(b.y, 5.0, 1e-12);
  EXPECT_NEAR(b.psi, 0.5 * std::numbers::pi, 1e-12);
  const Pose2 c = p.pose_at(25.0);  // beyond the end, on along the last segment
  EXPECT_NEAR(c.y, 15.0, 1e-12);
}

TEST(LanePrediction, ACarInABendIsCarriedRoundIt) {
  const LanePredictor lanes({bend(1, -0.1, 1.5)});
  const double v = 10.0;
  const LaneTrack t = lanes.track({0.0, 0.5}, {v, 0.0}, 30.0);  // 0.5 m left of the centre
  ASSERT_EQ(t.branches.size(), 1u);
  const Obstacle now = car_at({0.0, 0.5}, 0.0);
  for (double tau : {1.0, 2.0, 3.0}) {
    const std::vector<Obstacle> at = t.at(now, tau);
    ASSERT_EQ(at.size(), 1u);
    const double a = v * tau / kR;  // the angle run along the centre line
    const Vec2 expect = Vec2(0, kR) + (kR - 0.5) * Vec2(std::sin(a), -std::cos(a));
    EXPECT_NEAR((at[0].center - expect).norm(), 0.0, 0.05) << tau;  // chords of 1.1 m
    EXPECT_NEAR(at[0].heading, a, 0.03) << tau;
  }
  // Straight on, it would be 30 m along x at τ = 3, across the inside of the bend.
  EXPECT_GT((t.at(now, 3.0)[0].center - Vec2(30.0, 0.5)).norm(), 10.0);
}

TEST(LanePrediction, EveryBranchAheadIsTakenAndNoneOffTheLanes) {
  Lanelet in = straight(1, {0, 0}, {20, 0});
  in.successors = {2, 3};
  const LanePredictor lanes({in, straight(2, {20, 0}, {60, 0}), straight(3, {20, 0}, {48, 28})});
  const LaneTrack t = lanes.track({10.0, 0.0}, {8.0, 0.0}, 24.0);
  ASSERT_EQ(t.branches.size(), 2u);
  const std::vector<Obstacle> at = t.at(car_at({10.0, 0.0}, 0.0), 3.0);
  ASSERT_EQ(at.size(), 2u);
  EXPECT_NEAR(at[0].center.x(), 34.0, 1e-6);                   // 24 m on: straight ahead
  EXPECT_NEAR(at[1].center.y(), 14.0 / std::sqrt(2.0), 1e-6);  // or 14 m up the branch
  EXPECT_TRUE(lanes.track({10.0, 5.0}, {8.0, 0.0}, 24.0).branches.empty());   // off the lanes
  EXPECT_TRUE(lanes.track({10.0, 0.0}, {-8.0, 0.0}, 24.0).branches.empty());  // wrong way
  EXPECT_TRUE(lanes.track({10.0, 0.0}, {0.3, 0.0}, 24.0).branches.empty());   // standing
}

// The grid at t is the same whatever the recording does after t; the "recorded" oracle differs.
TEST(LanePrediction, DecidesNothingFromTheFuture) {
  const LanePredictor lanes({bend(1, -0.5, 1.5)});
  auto grid = [&](double late_y, const std::string& model) {
    Obstacle o = car_at({0.0, 0.0}, 0.0);
    o.waypoints = {{0.0, -5.0, 0.4}, {0.5, 0.0, 0.0}, {1.0, 5.0, late_y}};
    PredictionParams p;
    p.enabled = true;
    p.model = parse_enum<PredictionModel>(model, "model");
    World w;
    w.obstacles = {o};
    const GridSpec spec = GridSpec::ego_centred(400, 400, 0.25);
    OccupancyGrid g(spec, Cell::free);
    add_predicted_obstacles(g, w, 0.5, Pose2{-20.0, 0.0, 0.0}, CellBox::all(spec), p, {}, &lanes);
    return g.cells;
  };
  EXPECT_EQ(grid(0.4, "lane_following"), grid(-6.0, "lane_following"));
  EXPECT_NE(grid(0.4, "recorded"), grid(-6.0, "recorded"));
}

}  // namespace
}  // namespace tentacles
