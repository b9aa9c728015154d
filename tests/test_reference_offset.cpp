// The reference moved around what blocks it (reference_offset.hpp).
#include <gtest/gtest.h>

#include "tentacles/agent/reference_offset.hpp"
#include "tentacles/sim/rasterize.hpp"
#include "tentacles/sim/sensing.hpp"

using namespace tentacles;

namespace {

const GridSpec kSpec = GridSpec::ego_centred(400, 400, 0.25);

// A 10.5 m road along x with a car-sized block at (x, y), moving at vx; the car at the origin.
World road_with_block(double x, double y, double vx) {
  World w;
  w.has_road = true;
  w.road.centerline = {{-50, 0}, {250, 0}};
  w.road.width_left = {5.25, 5.25};
  w.road.width_right = {5.25, 5.25};
  Obstacle o;
  o.shape = Obstacle::Shape::rectangle;
  o.center = {x, y};
  o.length = 4.5;
  o.width = 1.8;
  o.velocity = {vx, 0.0};
  w.obstacles = {o};
  return w;
}

struct Result {
  double offset;
  ReferencePath path;
};

Result offset_for(const World& w, const OffsetParams& p, double dc = 1.7) {
  ReferenceOffset offset(p);
  const BitGrid bits = pack(rasterize(w, Pose2{}, kSpec));
  const ReferencePath local{{{-10, 0}, {100, 0}}};
  ReferencePath out =
      offset.apply(local, bits, CellBox::all(kSpec), observe_objects(w, 0.0), Pose2{}, dc, 37.0);
  return {offset.offset(), out};
}

OffsetParams avoid() {
  OffsetParams p;
  p.mode = OffsetMode::avoid;
  return p;
}

}  // namespace

// A standing block 30 m ahead, 0.4 m left of the reference: the least offset to the right whose
// corridor of ±dc clears it. Its lowest cell centre is at y = −0.375; 1.7 m further is −2.075,
// so −2.25 on the 0.25 m steps (the road edge at −5.25 is further than dc).
TEST(ReferenceOffset, AStandingBlockMovesTheReferenceTheLeastDistanceAwayFromIt) {
  const Result r = offset_for(road_with_block(30.0, 0.4, 0.0), avoid());
  EXPECT_DOUBLE_EQ(r.offset, -2.25);
  ASSERT_EQ(r.path.points.size(), 2u);
  EXPECT_DOUBLE_EQ(r.path.points[0].y(), -2.25);
  EXPECT_DOUBLE_EQ(r.path.points[1].y(), -2.25);
}

TEST(ReferenceOffset, NothingMovesWithoutABlockerOrInThePapersMode) {
  // Mode "none": the reference as given.
  OffsetParams none;
  none.mode = OffsetMode::none;
  EXPECT_EQ(offset_for(road_with_block(30.0, 0.4, 0.0), none).offset, 0.0);
  // Behind the car, or beyond a tentacle length, or beside the reference by more than dc.
  EXPECT_EQ(offset_for(road_with_block(-8.0, 0.4, 0.0), avoid()).offset, 0.0);
  EXPECT_EQ(offset_for(road_with_block(60.0, 0.4, 0.0), avoid()).offset, 0.0);
  EXPECT_EQ(offset_for(road_with_block(30.0, 3.5, 0.0), avoid()).offset, 0.0);
  // A car going the same way is followed, not avoided.
  EXPECT_EQ(offset_for(road_with_block(30.0, 0.4, 4.0), avoid()).offset, 0.0);
}

// Oncoming traffic counts from where it will be `horizon` s later: at 3 m/s and 6 s, a block
// 47 m ahead (beyond the 37 m tentacle) already moves the reference.
TEST(ReferenceOffset, OncomingTrafficCountsFromFurther) {
  EXPECT_NE(offset_for(road_with_block(47.0, 0.4, -3.0), avoid()).offset, 0.0);
  OffsetParams p = avoid();
  p.horizon = 0.0;
  EXPECT_EQ(offset_for(road_with_block(47.0, 0.4, -3.0), p).offset, 0.0);
}

// No corridor fits (a block in the middle of a road too narrow to pass): the reference stays.
TEST(ReferenceOffset, NoFittingCorridorLeavesTheReference) {
  World w = road_with_block(30.0, 0.0, 0.0);
  w.road.width_left = {2.5, 2.5};
  w.road.width_right = {2.5, 2.5};
  EXPECT_EQ(offset_for(w, avoid()).offset, 0.0);
}
