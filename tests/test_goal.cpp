// Goal regions (sim/goal.hpp): the window, the areas, the speed and the heading modulo 2π.
#include <gtest/gtest.h>

#include <numbers>

#include "tentacles/sim/goal.hpp"

using namespace tentacles;

namespace {

VehicleState at(double x, double y, double psi = 0.0, double v = 5.0) {
  VehicleState s;
  s.x = x;
  s.y = y;
  s.psi = psi;
  s.vx = v;
  return s;
}

GoalState square(double t0, double t1) {
  GoalState g;
  g.t_start = t0;
  g.t_end = t1;
  g.areas = {{{10, -2}, {14, -2}, {14, 2}, {10, 2}}};
  return g;
}

}  // namespace

TEST(Goal, InsideTheAreaOnlyWithinTheWindow) {
  const GoalState g = square(2.0, 4.0);
  EXPECT_TRUE(g.reached(3.0, at(12, 0)));
  EXPECT_FALSE(g.reached(1.9, at(12, 0)));     // too early
  EXPECT_FALSE(g.reached(4.1, at(12, 0)));     // too late
  EXPECT_FALSE(g.reached(3.0, at(15, 0)));     // outside the area
  EXPECT_TRUE(g.reached(2.0, at(10.5, 1.9)));  // the window's ends count
  GoalState anywhere;
  EXPECT_TRUE(anywhere.reached(100.0, at(-50, 7)));  // no area, no window: anywhere, any time
}

TEST(Goal, SpeedAndHeadingRangesModulo2Pi) {
  GoalState g = square(0.0, 10.0);
  g.has_speed = true;
  g.speed_lo = 3.0;
  g.speed_hi = 6.0;
  EXPECT_TRUE(g.reached(1.0, at(12, 0, 0.0, 4.0)));
  EXPECT_FALSE(g.reached(1.0, at(12, 0, 0.0, 7.0)));
  g.has_heading = true;
  g.heading_lo = -0.2;
  g.heading_hi = 0.2;
  const double two_pi = 2.0 * std::numbers::pi;
  EXPECT_TRUE(g.reached(1.0, at(12, 0, 0.1, 4.0)));
  EXPECT_TRUE(g.reached(1.0, at(12, 0, 0.1 + two_pi, 4.0)));  // one turn more
  EXPECT_TRUE(g.reached(1.0, at(12, 0, -0.1 - two_pi, 4.0)));
  EXPECT_FALSE(g.reached(1.0, at(12, 0, 0.3, 4.0)));
}

TEST(Goal, ARegionIsReachedByAnyOfItsStatesAndEndsWithTheLatest) {
  GoalRegion r;
  r.any_of = {square(0.0, 2.0), square(5.0, 8.0)};
  r.any_of[1].areas = {{{20, -2}, {24, -2}, {24, 2}, {20, 2}}};
  EXPECT_TRUE(r.reached(1.0, at(12, 0)));
  EXPECT_TRUE(r.reached(6.0, at(22, 0)));
  EXPECT_FALSE(r.reached(6.0, at(12, 0)));
  EXPECT_EQ(r.t_end(), 8.0);
}
