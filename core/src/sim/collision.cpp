#include "tentacles/sim/collision.hpp"

#include <algorithm>
#include <cmath>

namespace tentacles {

std::vector<Vec2> footprint(const VehicleParams& v, const Pose2& pose) {
  const double front = v.body_front(), rear = v.body_rear(), hw = 0.5 * v.width;
  return {pose.to_world({front, hw}), pose.to_world({-rear, hw}), pose.to_world({-rear, -hw}),
          pose.to_world({front, -hw})};
}

double footprint_distance(const std::vector<Vec2>& poly, const Obstacle& o) {
  if (o.shape == Obstacle::Shape::circle) {
    if (point_in_polygon(poly, o.center)) return 0.0;
    double d = INFINITY;
    for (std::size_t i = 0; i < poly.size(); ++i)
      d = std::min(d, distance_to_segment(o.center, poly[i], poly[(i + 1) % poly.size()]));
    return std::max(0.0, d - o.radius);
  }
  return polygon_distance(poly, o.outline());
}

std::vector<ObstacleGap> obstacle_gaps(const World& world, const std::vector<Vec2>& fp,
                                       const Pose2& pose, double t) {
  std::vector<ObstacleGap> out;
  const Vec2 cog(pose.x, pose.y);
  for (std::size_t k = 0; k < world.obstacles.size(); ++k) {
    if (!world.obstacles[k].present_at(t)) continue;
    Obstacle o = world.obstacles[k].at(t);
    if ((o.center - cog).norm() > kGapRadius && o.shape != Obstacle::Shape::polygon) continue;
    const double d = footprint_distance(fp, o);
    const Vec2 rel = pose.to_local(o.center);
    out.push_back({k, std::move(o), d, rel});
  }
  return out;
}

namespace {

// The footprint, sampled at the map's resolution (at most 0.1 m), against its blocked cells.
bool touches_map(const World& world, const std::vector<Vec2>& fp, const VehicleParams& v) {
  const double step = std::min(0.1, world.map->spec.resolution);
  const int nl = static_cast<int>(std::ceil(v.length / step)),
            nw = static_cast<int>(std::ceil(v.width / step));
  const Vec2 rear = (fp[1] + fp[2]) / 2.0;  // the rear edge's midpoint
  const Vec2 along = (fp[0] - fp[1]) / nl, across = (fp[3] - fp[0]) / nw;
  for (int a = 0; a <= nl; ++a)
    for (int b = 0; b <= nw; ++b)
      if (world.map_blocked(rear + a * along + (b - 0.5 * nw) * across)) return true;
  return false;
}

}  // namespace

std::optional<CollisionEvent> first_collision(const std::vector<ObstacleGap>& gaps,
                                              const DrivableArea& area, const World& world,
                                              const std::vector<Vec2>& fp, const VehicleState& st,
                                              double t, const VehicleParams& v) {
  for (const ObstacleGap& g : gaps) {
    if (g.distance > 0.0) continue;
    const double half = 0.5 * v.length;
    const double x = g.relative.x();
    return CollisionEvent{
        g.obstacle.label.empty() ? "obstacle " + std::to_string(g.index) : g.obstacle.label, t,
        st.vx,
        x > half    ? "front"
        : x < -half ? "rear"
                    : "side",
        g.obstacle.moving()};
  }
  if (area.bounded() && !area.covers(fp)) return CollisionEvent{"road edge", t, st.vx, "", false};
  if (world.map && touches_map(world, fp, v)) return CollisionEvent{"map", t, st.vx, "", false};
  return std::nullopt;
}

}  // namespace tentacles
