// The shared geometry: poses, polygons, distances and the one polyline projection.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>

#include "tentacles/geometry/geometry.hpp"

namespace tentacles {
namespace {

TEST(Pose2, LocalAndWorldAreInverse) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-50, 50), a(-4, 4);
  for (int k = 0; k < 200; ++k) {
    const Pose2 pose{u(rng), u(rng), a(rng)};
    const Vec2 p(u(rng), u(rng));
    const Vec2 back = pose.to_world(pose.to_local(p));
    EXPECT_NEAR(back.x(), p.x(), 1e-9);
    EXPECT_NEAR(back.y(), p.y(), 1e-9);
  }
  const Pose2 north{1, 2, std::numbers::pi / 2};
  const Vec2 ahead = north.to_world({3, 0});  // 3 m ahead when heading +y
  EXPECT_NEAR(ahead.x(), 1.0, 1e-12);
  EXPECT_NEAR(ahead.y(), 5.0, 1e-12);
}

TEST(Polygon, InsideDistanceAndOverlap) {
  const std::vector<Vec2> square = {{0, 0}, {2, 0}, {2, 2}, {0, 2}};
  EXPECT_TRUE(point_in_polygon(square, {1, 1}));
  EXPECT_FALSE(point_in_polygon(square, {3, 1}));
  EXPECT_DOUBLE_EQ(distance_to_segment({1, 3}, {0, 0}, {2, 0}), 3.0);
  EXPECT_DOUBLE_EQ(distance_to_segment({5, 4}, {0, 0}, {2, 0}), 5.0);  // to the end point
  EXPECT_DOUBLE_EQ(distance_to_segment({1, 1}, {3, 3}, {3, 3}), std::hypot(2.0, 2.0));
  const std::vector<Vec2> right = {{3, 0}, {4, 0}, {4, 2}, {3, 2}};
  EXPECT_DOUBLE_EQ(polygon_distance(square, right), 1.0);
  const std::vector<Vec2> crossing = {{1, -1}, {1.5, -1}, {1.5, 3}, {1, 3}};  // no vertex inside
  EXPECT_EQ(polygon_distance(square, crossing), 0.0);
  EXPECT_TRUE(segments_intersect({0, 0}, {2, 2}, {0, 2}, {2, 0}));
  EXPECT_FALSE(segments_intersect({0, 0}, {1, 0}, {0, 1}, {1, 1}));
  const Vec2 c = centroid(square);
  EXPECT_DOUBLE_EQ(c.x(), 1.0);
  EXPECT_DOUBLE_EQ(c.y(), 1.0);
  EXPECT_DOUBLE_EQ(polyline_length(square), 6.0);  // open: three sides
}

// An L-shaped line: (0,0) → (10,0) → (10,10).
Polyline ell(bool closed = false) {
  return Polyline({{0, 0}, {10, 0}, {10, 10}}, closed);
}

TEST(Polyline, ProjectionGivesArcLengthSignedOffsetAndHeading) {
  const Polyline l = ell();
  EXPECT_DOUBLE_EQ(l.length(), 20.0);
  Polyline::Projection p = l.project({4, 1});  // left of the first segment
  EXPECT_EQ(p.segment, 0u);
  EXPECT_DOUBLE_EQ(p.s, 4.0);
  EXPECT_DOUBLE_EQ(p.offset, 1.0);
  EXPECT_DOUBLE_EQ(p.heading, 0.0);
  p = l.project({4, -2});  // right of it
  EXPECT_DOUBLE_EQ(p.offset, -2.0);
  EXPECT_DOUBLE_EQ(p.distance, 2.0);
  p = l.project({12, 6});  // right of the second segment (heading +y)
  EXPECT_EQ(p.segment, 1u);
  EXPECT_DOUBLE_EQ(p.s, 16.0);
  EXPECT_DOUBLE_EQ(p.offset, -2.0);
  EXPECT_NEAR(p.heading, std::numbers::pi / 2, 1e-12);
  p = l.project({-3, 4});  // before the start: the start point
  EXPECT_DOUBLE_EQ(p.s, 0.0);
  EXPECT_DOUBLE_EQ(p.distance, 5.0);
}

TEST(Polyline, ClosedLineHasItsClosingSegment) {
  const Polyline l = ell(true);
  EXPECT_NEAR(l.length(), 20.0 + std::hypot(10.0, 10.0), 1e-12);
  const Polyline::Projection p = l.project({4, 6});  // nearest the closing diagonal
  EXPECT_EQ(p.segment, 2u);
  EXPECT_NEAR(p.s, 20.0 + std::hypot(5.0, 5.0), 1e-9);
  EXPECT_NEAR(p.distance, std::hypot(1.0, 1.0), 1e-9);
}

TEST(Polyline, TiesAtAVertexKeepTheEarlierSegment) {
  // (13, -3) is nearest the vertex (10, 0): the end of segment 0 and the start of segment 1.
  const Polyline l = ell();
  const Polyline::Projection p = l.project({13, -3});
  EXPECT_EQ(p.segment, 0u);
  EXPECT_DOUBLE_EQ(p.t, 1.0);
  EXPECT_DOUBLE_EQ(p.heading, 0.0);
}

TEST(Polyline, ZeroLengthSegmentsAreSkipped) {
  const Polyline l({{0, 0}, {5, 0}, {5, 0}, {5, 5}});
  const Polyline::Projection p = l.project({6, 0.5});
  EXPECT_NE(p.segment, 1u);
  EXPECT_NEAR(p.distance, 1.0, 1e-12);
}

TEST(Polyline, HintedSearchEqualsTheFullSearchNearTheHint) {
  // A long sampled circle; the window around the right hint finds what the full search finds.
  std::vector<Vec2> pts;
  for (int k = 0; k < 1000; ++k) {
    const double a = 2 * std::numbers::pi * k / 1000;
    pts.push_back({100 * std::cos(a), 100 * std::sin(a)});
  }
  const Polyline l(pts, true);
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> ang(0, 2 * std::numbers::pi), r(95, 105);
  for (int k = 0; k < 100; ++k) {
    const double a = ang(rng), rad = r(rng);
    const Vec2 p(rad * std::cos(a), rad * std::sin(a));
    const Polyline::Projection full = l.project(p);
    const Polyline::Projection near = l.project(p, (full.segment + 7) % 1000, 60);
    EXPECT_EQ(near.segment, full.segment);
    EXPECT_DOUBLE_EQ(near.s, full.s);
    EXPECT_DOUBLE_EQ(near.offset, full.offset);
  }
  // Far from the hint, the window does not see the nearest segment.
  const Polyline::Projection far = l.project({100, 0}, 500, 60);
  EXPECT_GT(far.distance, 50.0);
}

TEST(Polyline, ExtendedEndGoesOnStraight) {
  const std::vector<Vec2> pts = {{0, 0}, {10, 0}};
  const SegmentHit plain = nearest_on_segments(pts, {15, 1}, {0, 1, false, false});
  const SegmentHit extended = nearest_on_segments(pts, {15, 1}, {0, 1, false, true});
  EXPECT_DOUBLE_EQ(plain.t, 1.0);
  EXPECT_DOUBLE_EQ(plain.distance2, 26.0);
  EXPECT_DOUBLE_EQ(extended.t, 1.5);
  EXPECT_DOUBLE_EQ(extended.distance2, 1.0);
}

}  // namespace
}  // namespace tentacles
