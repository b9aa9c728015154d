#include "tentacles/perception/lanelet.hpp"

#include <cmath>

#include "tentacles/geometry/geometry.hpp"

namespace tentacles {

double Lanelet::length() const {
  return polyline_length(center);
}

std::vector<Vec2> Lanelet::polygon() const {
  std::vector<Vec2> p = left;
  p.insert(p.end(), right.rbegin(), right.rend());
  return p;
}

double heading_at(const std::vector<Vec2>& p, std::size_t i) {
  const std::size_t a = std::min(i, p.size() - 2);
  const Vec2 d = p[a + 1] - p[a];
  return std::atan2(d.y(), d.x());
}

CentreDistance to_center(const Lanelet& l, const Vec2& p) {
  const SegmentHit h = nearest_on_segments(l.center, p, {0, l.center.size() - 1, false, false});
  if (!std::isfinite(h.distance2)) return {INFINITY, 0.0};
  return {std::sqrt(h.distance2), heading_at(l.center, h.segment)};
}

}  // namespace tentacles
