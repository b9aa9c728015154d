#include "tentacles/geometry/geometry.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "tentacles/geometry/nearest_batch.hpp"

namespace tentacles {

PoseFrame::PoseFrame(const Pose2& p) : x(p.x), y(p.y), c(std::cos(p.psi)), s(std::sin(p.psi)) {}

Vec2 Pose2::to_world(const Vec2& l) const {
  return PoseFrame(*this).to_world(l);
}
Vec2 Pose2::to_local(const Vec2& w) const {
  return PoseFrame(*this).to_local(w);
}

bool point_in_polygon(const std::vector<Vec2>& poly, const Vec2& p) {
  bool inside = false;
  for (std::size_t i = 0, j = poly.size() - 1; i < poly.size(); j = i++) {
    const Vec2& a = poly[i];
    const Vec2& b = poly[j];
    if ((a.y() > p.y()) != (b.y() > p.y()) &&
        p.x() < (b.x() - a.x()) * (p.y() - a.y()) / (b.y() - a.y()) + a.x())
      inside = !inside;
  }
  return inside;
}

double distance_to_segment(const Vec2& p, const Vec2& a, const Vec2& b) {
  const Vec2 ab = b - a;
  const double len2 = ab.squaredNorm();
  const double t = len2 > 0 ? std::clamp((p - a).dot(ab) / len2, 0.0, 1.0) : 0.0;
  return (a + t * ab - p).norm();
}

bool segments_intersect(const Vec2& a, const Vec2& b, const Vec2& c, const Vec2& d) {
  auto cross = [](const Vec2& o, const Vec2& p, const Vec2& q) {
    return (p.x() - o.x()) * (q.y() - o.y()) - (p.y() - o.y()) * (q.x() - o.x());
  };
  const double d1 = cross(c, d, a), d2 = cross(c, d, b), d3 = cross(a, b, c), d4 = cross(a, b, d);
  return ((d1 > 0) != (d2 > 0)) && ((d3 > 0) != (d4 > 0));
}

double polygon_distance(const std::vector<Vec2>& a, const std::vector<Vec2>& b) {
  if (point_in_polygon(a, b[0]) || point_in_polygon(b, a[0])) return 0.0;
  double d = INFINITY;
  for (std::size_t i = 0; i < a.size(); ++i)
    for (std::size_t j = 0; j < b.size(); ++j) {
      const Vec2 &a0 = a[i], &a1 = a[(i + 1) % a.size()], &b0 = b[j], &b1 = b[(j + 1) % b.size()];
      if (segments_intersect(a0, a1, b0, b1)) return 0.0;
      d = std::min({d, distance_to_segment(a0, b0, b1), distance_to_segment(a1, b0, b1),
                    distance_to_segment(b0, a0, a1), distance_to_segment(b1, a0, a1)});
    }
  return d;
}

double lerp_angle(double a, double b, double u) {
  return a + u * std::remainder(b - a, 2.0 * std::numbers::pi);
}

Vec2 centroid(const std::vector<Vec2>& poly) {
  Vec2 c(0, 0);
  for (const Vec2& p : poly) c += p / static_cast<double>(poly.size());
  return c;
}

double polyline_length(const std::vector<Vec2>& p) {
  double l = 0.0;
  for (std::size_t i = 1; i < p.size(); ++i) l += (p[i] - p[i - 1]).norm();
  return l;
}

SegmentHit nearest_on_segments_reference(const std::vector<Vec2>& points, const Vec2& p,
                                         const SegmentRange& range) {
  const std::size_t n = points.size();
  const std::size_t segments = range.closed ? n : n - 1;
  SegmentHit best{range.first, 0.0, INFINITY, points.front()};
  double best_d = INFINITY;
  // The segment index wraps by subtraction, not `%`: two integer divisions a segment cost more
  // than the rest of the test.
  std::size_t i = range.first % segments;
  for (std::size_t k = 0; k < range.count; ++k, i = i + 1 == segments ? 0 : i + 1) {
    const SegmentHit h = segment_nearest(points, i, p, range);
    // Compared as distances, not squares: at a shared vertex the two segments' squares differ
    // by rounding, and the distance keeps the earlier one.
    if (h.distance2 > best.distance2) continue;  // then sqrt(d2) >= best_d too: no root needed
    const double d = std::sqrt(h.distance2);
    if (d < best_d) {
      best = h;
      best_d = d;
    }
  }
  return best;
}

SegmentHit nearest_on_segments(const std::vector<Vec2>& points, const Vec2& p,
                               const SegmentRange& range) {
  if (range.count >= kSimdSegments && simd_segment_search())
    return nearest_on_segments_simd(points, p, range);
  return nearest_on_segments_reference(points, p, range);
}

Polyline::Polyline(std::vector<Vec2> points, bool closed)
    : points_(std::move(points)), closed_(closed) {
  arc_.reserve(points_.size());
  arc_.push_back(0.0);
  for (std::size_t i = 1; i < points_.size(); ++i)
    arc_.push_back(arc_.back() + (points_[i] - points_[i - 1]).norm());
}

std::size_t Polyline::segments() const {
  return closed_ ? points_.size() : points_.size() - 1;
}

double Polyline::length() const {
  return closed_ ? arc_.back() + (points_.front() - points_.back()).norm() : arc_.back();
}

Pose2 Polyline::pose_at(double s) const {
  if (points_.size() < 2) return points_.empty() ? Pose2{} : Pose2{points_[0].x(), points_[0].y()};
  if (closed_) s = std::fmod(std::fmod(s, length()) + length(), length());
  const auto it = std::upper_bound(arc_.begin(), arc_.end(), s);
  std::size_t i = it == arc_.begin() ? 0 : static_cast<std::size_t>(it - arc_.begin()) - 1;
  if (!closed_) i = std::min(i, points_.size() - 2);
  while (i > 0 && point(i + 1) == points_[i]) --i;  // a zero-length segment has no heading
  const Vec2 a = points_[i], d = point(i + 1) - a;
  const double len = d.norm();
  const Vec2 q = len > 0.0 ? Vec2(a + d * ((s - arc_[i]) / len)) : a;
  return {q.x(), q.y(), std::atan2(d.y(), d.x())};
}

Polyline::Projection Polyline::finish(const Vec2& p, const SegmentHit& hit) const {
  Projection out;
  out.segment = hit.segment;
  out.t = hit.t;
  out.point = hit.point;
  out.distance = std::sqrt(hit.distance2);
  if (!std::isfinite(hit.distance2)) return out;
  const Vec2 ab = point(hit.segment + 1) - points_[hit.segment];
  out.heading = std::atan2(ab.y(), ab.x());
  out.s = arc_[hit.segment] + hit.t * std::sqrt(ab.squaredNorm());
  const Vec2 d = p - hit.point;
  out.offset = ab.x() * d.y() - ab.y() * d.x() >= 0 ? out.distance : -out.distance;
  return out;
}

Polyline::Projection Polyline::project(const Vec2& p) const {
  return finish(p, nearest_on_segments(points_, p, {0, segments(), closed_, false}));
}

Polyline::Projection Polyline::project(const Vec2& p, std::size_t hint, std::size_t window) const {
  const std::size_t n = segments();
  if (n <= 2 * window) return project(p);
  // The window wraps around the segment indices (on an open line too).
  return finish(
      p, nearest_on_segments(points_, p, {(hint + n - window) % n, 2 * window, closed_, false}));
}

}  // namespace tentacles
