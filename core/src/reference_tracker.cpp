#include "tentacles/reference_tracker.hpp"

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
  ReferencePath out;
  const std::size_t n = line_.points().size();
  const bool closed = line_.closed();
  const double here = line_.arc(index_);
  auto arc = [&](std::size_t i) { return line_.arc(i % n); };
  // Walk back, then forward, wrapping on closed references.
  std::size_t start = index_;
  for (std::size_t k = 0; k < n; ++k) {
    if (start == 0 && !closed) break;
    const std::size_t prev = (start + n - 1) % n;
    double back = here - arc(prev);
    if (back < 0) back += length();
    if (back > behind) break;
    start = prev;
  }
  std::size_t i = start;
  for (std::size_t k = 0; k <= n; ++k) {
    out.points.push_back(pose.to_local(line_.point(i)));
    double fwd = arc(i) - here;
    if (fwd < -1e-9) fwd += length();
    if (fwd > ahead && out.points.size() >= 2) break;
    if (!closed && i + 1 >= n) break;
    i = (i + 1) % n;
  }
  if (out.points.size() < 2) out.points.push_back(pose.to_local(line_.point(index_ + 1)));
  return out;
}

}  // namespace tentacles
