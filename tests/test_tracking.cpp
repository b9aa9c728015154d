// The reference tracker and the tracked tentacle: projections, windows and the steering laws.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "tentacles/agent/reference_tracker.hpp"
#include "tentacles/agent/tracking.hpp"
#include "tentacles/geometry/clothoid.hpp"

namespace tentacles {
namespace {

// A closed square reference of side 100 m, a point every metre.
ReferencePath square() {
  ReferencePath r;
  const Vec2 corners[] = {{0, 0}, {100, 0}, {100, 100}, {0, 100}};
  for (int side = 0; side < 4; ++side)
    for (int k = 0; k < 100; ++k)
      r.points.push_back(corners[side] + (corners[(side + 1) % 4] - corners[side]) * (k / 100.0));
  return r;
}

TEST(ReferenceTracker, FollowsAMovingPointAroundAClosedReference) {
  ReferenceTracker t(square(), true);
  EXPECT_NEAR(t.length(), 400.0, 1e-9);
  double last = t.project({0.5, 0.4}).s;
  for (double x = 1; x < 99; x += 0.7) {  // along the first side, 0.4 m to its left
    const Polyline::Projection p = t.project({x, 0.4});
    EXPECT_NEAR(p.s, x, 1e-9);
    EXPECT_NEAR(p.offset, 0.4, 1e-9);
    EXPECT_GT(p.s, last);
    last = p.s;
  }
  // Past the last corner the arc length wraps to the start.
  for (double y = 99; y > 0.5; y -= 0.9) t.project({-1, y});
  const Polyline::Projection end = t.project({-1, 0.5});
  EXPECT_NEAR(end.s, 399.5, 1e-9);
}

TEST(ReferenceTracker, LocalWindowIsInTheVehicleFrameAndWrapsForward) {
  ReferenceTracker t(square(), true);
  // Along the last side, heading −y, 20 m before the closing corner (0, 0).
  for (double y = 99.5; y >= 20.0; y -= 0.5) t.project({0, y});
  const Pose2 pose{0, 20, -std::numbers::pi / 2};
  const ReferencePath w = t.local_window(pose, 10.0, 30.0);
  ASSERT_GE(w.points.size(), 2u);
  // The projection's segment starts at (0, 21), 1 m behind the car. The window starts 10 m
  // before that and runs on across the corner onto the first side, to the first vertex more
  // than 30 m past it.
  EXPECT_NEAR(w.points.front().x(), -11.0, 1e-9);
  EXPECT_NEAR(w.points.front().y(), 0.0, 1e-9);
  EXPECT_NEAR(w.points.back().x(), 20.0, 1e-9);  // the corner, 20 m ahead ...
  EXPECT_NEAR(w.points.back().y(), 10.0, 1e-9);  // ... and 10 m along the first side (left)
  EXPECT_EQ(w.points.size(), 42u);  // every metre from 11 m behind to 30 m past the vertex
}

TEST(ReferenceTracker, LocalWindowOnAnOpenLineStopsAtItsEnds) {
  ReferencePath r;
  for (int k = 0; k <= 200; ++k) r.points.push_back({double(k), 0.0});
  ReferenceTracker t(r, false);
  t.project({50.3, 0.2});
  ReferencePath w = t.local_window(Pose2{50.3, 0.2, 0}, 10.0, 30.0);
  EXPECT_NEAR(w.points.front().x(), 40.0 - 50.3, 1e-9);  // 10 m before vertex 50
  EXPECT_NEAR(w.points.back().x(), 81.0 - 50.3, 1e-9);   // the first vertex past 80
  t.project({198.5, 0});
  w = t.local_window(Pose2{198.5, 0, 0}, 10.0, 30.0);
  EXPECT_NEAR(w.points.back().x(), 1.5, 1e-9);  // the line's end
  t.project({2, 0});  // a hint far back: the window search runs from there
  t.project({0.5, 0});
  w = t.local_window(Pose2{0.5, 0, 0}, 10.0, 30.0);
  EXPECT_NEAR(w.points.front().x(), -0.5, 1e-9);  // the line's start
}

TEST(TrackedPath, ProjectsWithSignAndInterpolatesBeyondTheEnd) {
  // A straight tentacle of 20 m from a pose heading +x at (5, 5).
  const TrackedPath path =
      TrackedPath::from_tentacle(saturated_clothoid(0.0, 0.0, 20.0, 1.0), Pose2{5, 5, 0}, 0.25);
  TrackedPath::Projection p = path.project({10, 6});
  EXPECT_NEAR(p.e, 1.0, 1e-9);
  EXPECT_NEAR(p.s, 5.0, 1e-9);
  EXPECT_NEAR(p.heading, 0.0, 1e-12);
  p = path.project({10, 3});
  EXPECT_NEAR(p.e, -2.0, 1e-9);
  p = path.project({40, 5});  // beyond the end: the last segment goes on
  EXPECT_NEAR(p.s, 35.0, 1e-9);
  EXPECT_NEAR(p.e, 0.0, 1e-9);
  const Vec2 q = path.point_at(30.0);
  EXPECT_NEAR(q.x(), 35.0, 1e-9);
  EXPECT_NEAR(q.y(), 5.0, 1e-9);
}

TEST(TrackedPath, CurvatureAlongAClothoid) {
  // κ(s) = 0.01·s up to its saturation: kappa_at reads it back, and the last value beyond.
  const TrackedPath path =
      TrackedPath::from_tentacle(saturated_clothoid(0.0, 0.01, 10.0, 1.0), Pose2{}, 0.25);
  EXPECT_NEAR(path.kappa_at(5.0), 0.05, 1e-9);
  EXPECT_NEAR(path.kappa_at(50.0), 0.1, 1e-9);
  EXPECT_NEAR(path.kappa_at(-1.0), 0.0, 1e-12);
}

TEST(Steering, BothLawsSteerTowardThePath) {
  const TrackedPath path =
      TrackedPath::from_tentacle(saturated_clothoid(0.0, 0.0, 50.0, 1.0), Pose2{}, 0.25);
  const VehicleParams v;
  VehicleState s;
  s.vx = 6.0;
  s.y = -1.0;  // right of the path: steer left (positive)
  ControllerParams ii;
  EXPECT_GT(steering_command(ii, v, s, path), 0.0);
  ControllerParams pp;
  pp.law = SteeringLaw::pure_pursuit;
  EXPECT_GT(steering_command(pp, v, s, path), 0.0);
  s.y = 1.0;
  EXPECT_LT(steering_command(ii, v, s, path), 0.0);
  EXPECT_LT(steering_command(pp, v, s, path), 0.0);
}

}  // namespace
}  // namespace tentacles
