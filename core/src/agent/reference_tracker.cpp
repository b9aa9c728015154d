#include "tentacles/agent/reference_tracker.hpp"

#include <cmath>

namespace tentacles {

ReferenceTracker::ReferenceTracker(const ReferencePath& reference, bool closed)
    : line_(reference.points, closed) {}

Polyline::Projection ReferenceTracker::project(const Vec2& p) {
  const Polyline::Projection proj =
      initialised_ ? line_.project(p, index_, kWindow) : line_.project(p);
  if (std::isfinite(proj.distance)) index_ = proj.segment;
  initialised_ = true;
  return proj;
}

ReferencePath ReferenceTracker::local_window(const Pose2& pose, double behind, double ahead) const {
  const std::size_t n = line_.points().size();
  const bool closed = line_.closed();
  auto step = [&](std::size_t i) {  // the length from vertex i to the next
    return (line_.point(i + 1) - line_.point(i)).norm();
  };
  // Walk back from the projection's vertex up to `behind` metres, wrapping on a closed line.
  std::size_t start = index_;
  double back = 0.0;
  for (std::size_t k = 0; k < n; ++k) {
    if (start == 0 && !closed) break;
    const std::size_t prev = (start + n - 1) % n;
    if (back + step(prev) > behind) break;
    back += step(prev);
    start = prev;
  }
  // Then forward from there until `ahead` metres past the vertex (at least two points).
  ReferencePath out;
  double along = -back;  // of vertex i, from the projection's vertex [m]
  std::size_t i = start;
  for (std::size_t k = 0; k <= n; ++k) {
    out.points.push_back(pose.to_local(line_.point(i)));
    if (along > ahead && out.points.size() >= 2) break;
    if (!closed && i + 1 >= n) break;
    along += step(i);
    i = (i + 1) % n;
  }
  if (out.points.size() < 2) out.points.push_back(pose.to_local(line_.point(index_ + 1)));
  return out;
}

}  // namespace tentacles
