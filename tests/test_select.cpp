// Selection of the reference engine (select.cpp): the best navigable tentacle, its ties, the
// normalisation over the fan and the fallback's braking.
#include <cmath>

#include "tentacles/planner/criteria.hpp"
#include "tentacles/planner/planner.hpp"
#include "test_support.hpp"

using namespace tentacles;
using tentacles::testing::plan_reference_on;
using tentacles::testing::set_cell;

namespace {

const FanParams kFan{};
const PlannerParams kPlanner{};
const GridSpec kSpec = GridSpec::paper_simulation();

TEST(Select, EmptyGridEverythingNavigableAndStraightAhead) {
  for (const double v : {0.0, 1.0, 3.0, 6.0, 15.0}) {
    const Decision d = plan_reference_on(OccupancyGrid(kSpec, Cell::free), v, 0.0);
    SCOPED_TRACE(v);
    for (const auto& r : d.records) {
      EXPECT_TRUE(r.navigable);
      EXPECT_EQ(r.clearance, 0.0);
      EXPECT_TRUE(std::isfinite(r.combined));
    }
    EXPECT_EQ(d.selected, 20);
    EXPECT_FALSE(d.fallback);
  }
}

TEST(Select, TrajectoryNormalisedOverTheFan) {
  const Decision d = plan_reference_on(OccupancyGrid(kSpec, Cell::free), 6.0, 0.2);
  double lo = 1, hi = 0;
  for (const auto& r : d.records) {
    lo = std::min(lo, r.trajectory);
    hi = std::max(hi, r.trajectory);
    EXPECT_NEAR(r.combined, 0.1 * r.clearance + 0.2 * r.curvature + 0.5 * r.trajectory, 1e-15);
    EXPECT_DOUBLE_EQ(r.weighted_trajectory, 0.5 * r.trajectory);
  }
  EXPECT_EQ(lo, 0.0);
  EXPECT_EQ(hi, 1.0);
}

TEST(Select, TiesGoToSmallestSharpnessThenLowestIndex) {
  PlannerParams zero = kPlanner;
  zero.a0 = zero.a1 = zero.a2 = 0.0;  // every combined score is 0
  // δ0 = 0.1: the tentacle with the smallest |σ| wins.
  const Fan fan = make_fan(Family::clothoid, kFan, 6.0, 0.1);
  const Decision d =
      plan_reference(fan, pack(OccupancyGrid(kSpec, Cell::free)), ReferencePath::x_axis(), zero);
  int best = 0;
  for (int i = 1; i < 41; ++i)
    if (std::abs(fan.tentacles[i].sharpness) < std::abs(fan.tentacles[best].sharpness)) best = i;
  EXPECT_EQ(d.selected, best);
  // Two tentacles of equal |σ| (count 2, δ0 = 0): the lower index.
  FanParams two = kFan;
  two.count = 2;
  const Fan pair = make_fan(Family::clothoid, two, 6.0, 0.0);
  EXPECT_EQ(
      plan_reference(pair, pack(OccupancyGrid(kSpec, Cell::free)), ReferencePath::x_axis(), zero)
          .selected,
      0);
}

TEST(Select, FallbackBrakesAlongTheFarthestObstacle) {
  // A wall across the road at x = 15 m: at 6 m/s (Lc = 24) nothing is navigable.
  OccupancyGrid g(kSpec, Cell::free);
  for (double y = -60; y <= 60; y += 0.25) set_cell(g, 15.1, y, Cell::occupied);
  const Decision d = plan_reference_on(g, 6.0, 0.0);
  ASSERT_TRUE(d.fallback);
  double farthest = 0;
  for (const auto& r : d.records) {
    EXPECT_FALSE(r.navigable);
    farthest = std::max(farthest, *r.obstacle_distance);
  }
  EXPECT_DOUBLE_EQ(*d.records[d.selected].obstacle_distance, farthest);
  // Among the farthest, the smallest |σ|; the mirrored pair ties on both, so the lower index.
  int expect = -1;
  for (const auto& r : d.records)
    if (*r.obstacle_distance == farthest &&
        (expect < 0 || std::abs(r.sharpness) < std::abs(d.records[expect].sharpness) - 1e-12))
      expect = r.index;
  EXPECT_EQ(d.selected, expect);
  EXPECT_LT(d.selected, 20);
  EXPECT_EQ(*d.records[40 - d.selected].obstacle_distance, farthest);
  EXPECT_NEAR(d.deceleration, 36.0 / (2.0 * (farthest - kPlanner.fallback_margin)), 1e-12);
  EXPECT_FALSE(d.deceleration_capped);
}

TEST(Select, FallbackEverythingOccupiedCapsTheDeceleration) {
  const Decision d = plan_reference_on(OccupancyGrid(kSpec, Cell::occupied), 10.0, 0.3);
  EXPECT_TRUE(d.fallback);
  EXPECT_TRUE(d.deceleration_capped);
  EXPECT_DOUBLE_EQ(d.deceleration, kPlanner.fallback_decel_max);
  // All distances are 0: the smallest |σ| wins.
  const Decision stopped = plan_reference_on(OccupancyGrid(kSpec, Cell::occupied), 0.0, 0.0);
  EXPECT_TRUE(stopped.fallback);
  EXPECT_EQ(stopped.selected, 20);
  EXPECT_EQ(stopped.deceleration, 0.0);
}

TEST(Select, CircularFanSelectsByClearanceAndTrajectory) {
  OccupancyGrid g(kSpec, Cell::free);
  set_cell(g, 20.1, 0.1, Cell::occupied);
  const Decision d = plan_reference_on(g, 6.0, 0.0, Family::circular);
  for (const auto& r : d.records) EXPECT_EQ(r.curvature, 0.0);
  EXPECT_TRUE(d.records[d.selected].navigable);
  EXPECT_NE(d.selected, 20);
}

}  // namespace
