#include "passability.hpp"

#include <algorithm>
#include <utility>
#include <vector>

#include "tentacles/geometry/geometry.hpp"

namespace tentacles::studies {

namespace {

// An obstacle's extent in the road frame: along [s0, s1] and across [d0, d1].
struct Extent {
  double s0, s1, d0, d1;
};

Extent extent(const Polyline& road, const Obstacle& o) {
  std::vector<Vec2> pts = o.outline();
  if (o.shape == Obstacle::Shape::circle)
    for (int k = 0; k < 16; ++k)
      pts.push_back(o.center + o.radius * Vec2(std::cos(k * 0.3927), std::sin(k * 0.3927)));
  Extent e{INFINITY, -INFINITY, INFINITY, -INFINITY};
  for (const Vec2& p : pts) {
    const Polyline::Projection q = road.project(p);
    e.s0 = std::min(e.s0, q.s);
    e.s1 = std::max(e.s1, q.s);
    e.d0 = std::min(e.d0, q.offset);
    e.d1 = std::max(e.d1, q.offset);
  }
  return e;
}

// The widest free gap across [lo, hi] left by the blocked intervals.
double widest_gap(std::vector<std::pair<double, double>> blocked, double lo, double hi) {
  std::sort(blocked.begin(), blocked.end());
  double widest = 0.0, at = lo;
  for (const auto& [a, b] : blocked) {
    widest = std::max(widest, std::min(a, hi) - at);
    at = std::max(at, b);
  }
  return std::max(widest, hi - at);
}

}  // namespace

Passability passability(const Scenario& sc, double dc_min, double cell) {
  Passability p;
  const Road& r = sc.world.road;
  if (r.centerline.size() < 2 || r.width_left.empty() || r.width_right.empty()) return p;
  p.known = true;
  p.needed = 2.0 * dc_min + cell;
  const Polyline road(r.centerline);
  const double left = *std::min_element(r.width_left.begin(), r.width_left.end());
  const double right = *std::min_element(r.width_right.begin(), r.width_right.end());
  std::vector<Extent> ext;
  for (const Obstacle& o : sc.world.obstacles) ext.push_back(extent(road, o));
  for (const Extent& e : ext) {
    std::vector<std::pair<double, double>> blocked;
    for (const Extent& f : ext)  // every obstacle beside this one
      if (f.s0 <= e.s1 && f.s1 >= e.s0) blocked.push_back({f.d0, f.d1});
    p.narrowest = std::min(p.narrowest, widest_gap(blocked, -right, left));
  }
  p.passable = p.narrowest >= p.needed;
  return p;
}

}  // namespace tentacles::studies
