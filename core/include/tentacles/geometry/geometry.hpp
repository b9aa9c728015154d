// Planar geometry every stage shares: points, poses, polygons and distances, and one polyline
// with one projection (arc length, signed offset, heading, a search from a hint). Whatever
// projects a point onto a path (the reference critic, the reference tracker, the tracked
// tentacle, the CommonRoad route) goes through Polyline::project or nearest_on_segments.
#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <vector>

namespace tentacles {

using Vec2 = Eigen::Vector2d;

// A planar pose: position and heading ψ [rad] in the world frame.
struct Pose2 {
  double x{0.0}, y{0.0}, psi{0.0};
  Vec2 to_world(const Vec2& local) const;  // vehicle frame → world
  Vec2 to_local(const Vec2& world) const;  // world → vehicle frame
};

// A pose with its cosine and sine computed once, for turning many points (Pose2's arithmetic,
// so the same results).
struct PoseFrame {
  explicit PoseFrame(const Pose2& p);
  double x, y, c, s;  // [m], cos ψ, sin ψ
  Vec2 to_world(const Vec2& l) const {
    return {x + c * l.x() - s * l.y(), y + s * l.x() + c * l.y()};
  }
  Vec2 to_local(const Vec2& w) const {
    const double dx = w.x() - x, dy = w.y() - y;
    return {c * dx + s * dy, -s * dx + c * dy};
  }
};

// Even-odd rule; points on an edge may fall either way.
bool point_in_polygon(const std::vector<Vec2>& poly, const Vec2& p);
double distance_to_segment(const Vec2& p, const Vec2& a, const Vec2& b);
// Proper crossing of segments ab and cd (touching at an end does not count).
bool segments_intersect(const Vec2& a, const Vec2& b, const Vec2& c, const Vec2& d);
// Distance between two closed polygons; 0 when they touch or overlap.
double polygon_distance(const std::vector<Vec2>& a, const std::vector<Vec2>& b);
Vec2 centroid(const std::vector<Vec2>& poly);  // the mean of the vertices
// The heading a fraction u of the way from a to b [rad], the short way round.
double lerp_angle(double a, double b, double u);
double polyline_length(const std::vector<Vec2>& points);

// The nearest point to p on segments first, first + 1, … (count of them, indices taken modulo
// the segment count of a closed line) of the polyline through `points`. Zero-length segments are
// skipped; with `extend_end` the last segment of an open line goes on straight beyond its end.
// Ties in distance keep the earlier segment.
struct SegmentHit {
  std::size_t segment{0};  // the segment from points[segment] to points[segment + 1]
  double t{0.0};           // fraction along it: [0, 1], beyond 1 only on an extended end
  double distance2{0.0};   // squared distance [m²]; INFINITY when no segment has a length
  Vec2 point{0.0, 0.0};    // the nearest point
};
struct SegmentRange {
  std::size_t first{0};
  std::size_t count{0};
  bool closed{false};
  bool extend_end{false};
};
// With AVX-512, ranges of kSimdSegments or more are searched eight segments at a time
// (nearest_batch.hpp); the result is nearest_on_segments_reference's to the last bit (tested).
SegmentHit nearest_on_segments(const std::vector<Vec2>& points, const Vec2& p,
                               const SegmentRange& range);
inline constexpr std::size_t kSimdSegments = 16;
// The plain loop over the range, one segment after the other: the reference of the SIMD search.
SegmentHit nearest_on_segments_reference(const std::vector<Vec2>& points, const Vec2& p,
                                         const SegmentRange& range);

// Segment i's nearest point to p, as both searches compute it (distance2 INFINITY when the
// segment has no length).
inline SegmentHit segment_nearest(const std::vector<Vec2>& points, std::size_t i, const Vec2& p,
                                  const SegmentRange& range) {
  const std::size_t n = points.size();
  const Vec2& a = points[i];
  const Vec2 ab = points[i + 1 == n ? 0 : i + 1] - a;
  const double len2 = ab.squaredNorm();
  if (len2 <= 0.0) return {i, 0.0, INFINITY, a};
  const double u = (p - a).dot(ab) / len2;
  const bool open_end = range.extend_end && !range.closed && i + 2 == n;
  const double t = open_end ? std::max(u, 0.0) : std::clamp(u, 0.0, 1.0);
  const Vec2 q = a + t * ab;
  return {i, t, (q - p).squaredNorm(), q};
}

// A polyline with its cumulative arc length, open or closed.
class Polyline {
 public:
  Polyline() = default;
  explicit Polyline(std::vector<Vec2> points, bool closed = false);

  const std::vector<Vec2>& points() const { return points_; }
  bool closed() const { return closed_; }
  std::size_t segments() const;
  double length() const;                               // with the closing segment [m]
  double arc(std::size_t i) const { return arc_[i]; }  // at vertex i [m]
  const Vec2& point(std::size_t i) const { return points_[i % points_.size()]; }

  struct Projection {
    std::size_t segment{0};
    double t{0.0};         // fraction along the segment
    double distance{0.0};  // unsigned [m]
    double offset{0.0};    // signed, positive to the left of the line [m]
    double s{0.0};         // arc length of the nearest point [m]
    double heading{0.0};   // of the segment [rad]
    Vec2 point{0.0, 0.0};
  };
  // The point at arc length s [m] and the heading of its segment; an open line goes on straight
  // beyond its ends.
  Pose2 pose_at(double s) const;
  // Over every segment.
  Projection project(const Vec2& p) const;
  // Over the `window` segments on either side of segment `hint` (every segment when the line has
  // no more than 2·window of them): a moving point's next projection, found in bounded time.
  Projection project(const Vec2& p, std::size_t hint, std::size_t window) const;

 private:
  Projection finish(const Vec2& p, const SegmentHit& hit) const;

  std::vector<Vec2> points_;
  std::vector<double> arc_;
  bool closed_{false};
};

}  // namespace tentacles
