#include "tentacles/sim/world.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <numbers>

#include "tentacles/base/error.hpp"

namespace tentacles {

bool Obstacle::present_at(double t) const {
  if (present.empty()) return true;
  for (const auto& w : present)
    if (t >= w[0] && t <= w[1]) return true;
  return false;
}

Obstacle Obstacle::at(double t) const {
  Obstacle o = *this;
  move_to(t, o);
  return o;
}

Obstacle Obstacle::snapshot(double t) const {
  Obstacle o;
  o.shape = shape;
  o.center = center;
  o.radius = radius;
  o.length = length;
  o.width = width;
  o.heading = heading;
  o.points = points;
  o.label = label;
  move_to(t, o);
  return o;
}

void Obstacle::move_to(double t, Obstacle& o) const {
  Vec2 d = velocity * t;
  if (!waypoints.empty()) {
    // Displacement of the centre from where the file put it, interpolated in time.
    auto at_wp = [&](std::size_t i) { return Vec2(waypoints[i][1], waypoints[i][2]); };
    const bool turns = waypoint_headings.size() == waypoints.size();
    Vec2 pos = at_wp(0);
    if (turns) o.heading = waypoint_headings.front();
    if (t >= waypoints.back()[0]) {
      pos = at_wp(waypoints.size() - 1);
      if (turns) o.heading = waypoint_headings.back();
    } else {
      // Binary search: recorded trajectories have hundreds of states.
      const auto it = std::upper_bound(waypoints.begin(), waypoints.end(), t,
                                       [](double v, const auto& w) { return v < w[0]; });
      if (it != waypoints.begin()) {
        const std::size_t i = static_cast<std::size_t>(it - waypoints.begin()) - 1;
        const double u = (t - waypoints[i][0]) / (waypoints[i + 1][0] - waypoints[i][0]);
        pos = at_wp(i) + u * (at_wp(i + 1) - at_wp(i));
        if (turns) o.heading = lerp_angle(waypoint_headings[i], waypoint_headings[i + 1], u);
      }
    }
    const Vec2 base = shape == Shape::polygon ? points.front() : center;
    d = pos - base;
  }
  o.center += d;
  for (Vec2& p : o.points) p += d;
}

std::vector<Vec2> Obstacle::outline() const {
  if (shape == Shape::polygon) return points;
  if (shape == Shape::circle) return {};
  const Vec2 u(std::cos(heading), std::sin(heading)), v(-u.y(), u.x());
  const double hl = 0.5 * length, hw = 0.5 * width;
  return {center + hl * u + hw * v, center - hl * u + hw * v, center - hl * u - hw * v,
          center + hl * u - hw * v};
}

bool Obstacle::contains(const Vec2& p) const {
  if (shape == Shape::circle) return (p - center).norm() <= radius;
  return point_in_polygon(outline(), p);
}

double Obstacle::distance(const Vec2& p) const {
  if (shape == Shape::circle) return std::max(0.0, (p - center).norm() - radius);
  const std::vector<Vec2> poly = outline();
  if (point_in_polygon(poly, p)) return 0.0;
  double d = INFINITY;
  for (std::size_t i = 0; i < poly.size(); ++i)
    d = std::min(d, distance_to_segment(p, poly[i], poly[(i + 1) % poly.size()]));
  return d;
}

std::size_t Road::segment_count() const {
  if (centerline.size() < 2) return 0;
  return closed ? centerline.size() : centerline.size() - 1;
}

// An open road goes on beyond its ends, straight, for kOpenRoadExtension: its ends are where the
// scenario stops, not walls (a car starting at the first point overhangs it with its rear).
constexpr double kOpenRoadExtension = 50.0;  // [m]

static Road extended(const Road& r) {
  if (r.closed || r.centerline.size() < 2) return r;
  Road e = r;
  const std::size_t n = r.centerline.size();
  const Vec2 d0 = (r.centerline[0] - r.centerline[1]).normalized();
  const Vec2 d1 = (r.centerline[n - 1] - r.centerline[n - 2]).normalized();
  e.centerline.insert(e.centerline.begin(), r.centerline[0] + kOpenRoadExtension * d0);
  e.width_left.insert(e.width_left.begin(), r.width_left.front());
  e.width_right.insert(e.width_right.begin(), r.width_right.front());
  e.centerline.push_back(r.centerline[n - 1] + kOpenRoadExtension * d1);
  e.width_left.push_back(r.width_left.back());
  e.width_right.push_back(r.width_right.back());
  return e;
}

namespace {

// Offset of the centerline by `side` (+1 left, −1 right) times the per-point widths, along the
// mitred vertex normal; the mitre is limited to twice the width at sharp corners.
std::vector<Vec2> offset_boundary(const Road& road, double side) {
  const auto& c = road.centerline;
  const std::size_t n = c.size();
  std::vector<Vec2> out(n);
  auto seg_normal = [&](std::size_t i) {  // normal of segment i → i+1 (wrapping when closed)
    const Vec2 d = (c[(i + 1) % n] - c[i]).normalized();
    return Vec2(-d.y(), d.x());
  };
  for (std::size_t i = 0; i < n; ++i) {
    Vec2 normal;
    const bool has_prev = road.closed || i > 0;
    const bool has_next = road.closed || i + 1 < n;
    const Vec2 prev = has_prev ? seg_normal((i + n - 1) % n) : seg_normal(i);
    const Vec2 next = has_next ? seg_normal(i % n) : prev;
    normal = (prev + next);
    double scale = 1.0;
    if (normal.norm() < 1e-9)
      normal = next;
    else {
      normal.normalize();
      scale = std::min(2.0, 1.0 / std::max(0.5, normal.dot(next)));
    }
    const double w = side > 0 ? road.width_left[i] : road.width_right[i];
    out[i] = c[i] + side * w * scale * normal;
  }
  return out;
}

// floor((v − origin) / resolution), the index of the cell holding v, clamped to [−1, n] so that
// far geometry cannot overflow the int conversion.
int cell_floor(double v, double origin, double resolution, int n) {
  return static_cast<int>(
      std::clamp(std::floor((v - origin) / resolution), -1.0, static_cast<double>(n)));
}

void mark_cell(OccupancyGrid& grid, const Vec2& p, Cell value, const CellBox& roi) {
  const GridSpec& s = grid.spec;
  const double fx = std::floor((p.x() - s.origin_x) / s.resolution);
  const double fy = std::floor((p.y() - s.origin_y) / s.resolution);
  if (!(fx >= roi.ix0 && fx <= roi.ix1 && fy >= roi.iy0 && fy <= roi.iy1)) return;
  grid.at(static_cast<int>(fx), static_cast<int>(fy)) = value;
}

// Row iy's cells of roi whose centres x satisfy x0 <= x < x1. Centres grow along the row: the
// first and the end are estimated (inv = 1/resolution: a product may round to the next cell, a
// cell from where the first centre can lie, which the tests of the centres then settle), and the
// cells are filled at once.
void fill_span(OccupancyGrid& grid, int iy, double x0, double x1, double inv, Cell value,
               const CellBox& roi) {
  const GridSpec& s = grid.spec;
  auto estimate = [&](double x) {
    return static_cast<int>(
        std::clamp(std::floor((x - s.origin_x) * inv), -1.0, static_cast<double>(s.nx)));
  };
  int ix = std::max(roi.ix0, estimate(x0) - 1);
  while (ix <= roi.ix1 && !(s.centre_x(ix) >= x0)) ++ix;
  int end = std::clamp(estimate(x1) + 1, ix, std::max(ix, roi.ix1 + 1));
  while (end > ix && !(s.centre_x(end - 1) < x1)) --end;
  while (end <= roi.ix1 && s.centre_x(end) < x1) ++end;
  if (end > ix) std::fill_n(&grid.at(ix, iy), end - ix, value);
}

// One edge of a polygon, for the row crossings: a row's centre y crosses it when exactly one end
// lies above y, that is when lo <= y < hi.
struct CrossingEdge {
  double ax, ay, dx, dy;  // from a = poly[i] to b = poly[j]: b − a
  double lo, hi;          // min and max of the ends' y
};

}  // namespace

// Row by row: point_in_polygon()'s crossing test, evaluated once per edge and row instead of once
// per cell, with the same arithmetic (so the same cells).
void fill_polygon(OccupancyGrid& grid, const std::vector<Vec2>& poly, Cell value,
                  const CellBox& roi) {
  const GridSpec& s = grid.spec;
  // Kept by each thread: the closed loop fills a few dozen polygons every cycle.
  thread_local std::vector<CrossingEdge> edges;
  thread_local std::vector<double> xs;
  edges.clear();
  double ymin = INFINITY, ymax = -INFINITY;
  for (std::size_t i = 0, j = poly.size() - 1; i < poly.size(); j = i++) {
    const Vec2& a = poly[i];
    const Vec2& b = poly[j];
    ymin = std::min(ymin, a.y());
    ymax = std::max(ymax, a.y());
    if (a.y() != b.y())  // a level edge is never crossed
      edges.push_back({a.x(), a.y(), b.x() - a.x(), b.y() - a.y(), std::min(a.y(), b.y()),
                       std::max(a.y(), b.y())});
  }
  const int iy0 = std::max(roi.iy0, cell_floor(ymin, s.origin_y, s.resolution, s.ny));
  const int iy1 = std::min(roi.iy1, cell_floor(ymax, s.origin_y, s.resolution, s.ny));
  const double inv = 1.0 / s.resolution;
  for (int iy = iy0; iy <= iy1; ++iy) {
    const double y = s.centre_y(iy);
    xs.clear();
    for (const CrossingEdge& e : edges)
      if (e.lo <= y && y < e.hi) xs.push_back(e.dx * (y - e.ay) / e.dy + e.ax);
    if (xs.size() == 2) {
      if (xs[1] < xs[0]) std::swap(xs[0], xs[1]);
    } else {
      std::sort(xs.begin(), xs.end());
    }
    // A centre x is inside when an odd number of crossings lie at x' > x: in [xs[2k], xs[2k+1]).
    for (std::size_t k = 0; k + 1 < xs.size(); k += 2)
      fill_span(grid, iy, xs[k], xs[k + 1], inv, value, roi);
  }
}

std::vector<Vec2> Road::left_boundary() const {
  return offset_boundary(extended(*this), +1.0);
}
std::vector<Vec2> Road::right_boundary() const {
  return offset_boundary(extended(*this), -1.0);
}

World World::at(double t) const {
  World w = *this;
  w.obstacles.clear();
  for (const Obstacle& o : obstacles)
    if (o.present_at(t)) w.obstacles.push_back(o.at(t));
  return w;
}

bool World::map_blocked(const Vec2& p) const {
  if (!map) return false;
  const GridSpec& g = map->spec;
  const int ix = static_cast<int>(std::floor((p.x() - g.origin_x) / g.resolution));
  const int iy = static_cast<int>(std::floor((p.y() - g.origin_y) / g.resolution));
  return !g.contains(ix, iy) || map->at(ix, iy) != Cell::free;
}

std::vector<std::vector<Vec2>> World::free_area() const {
  std::vector<std::vector<Vec2>> out = has_road ? road.quads() : std::vector<std::vector<Vec2>>{};
  out.insert(out.end(), lanes.begin(), lanes.end());
  return out;
}

void validate(const World& world) {
  if (world.has_road) {
    const Road& r = world.road;
    if (r.centerline.size() < 2)
      throw InputError("road centerline has " + std::to_string(r.centerline.size()) +
                       " points, needs at least 2");
    if (r.width_left.size() != r.centerline.size() || r.width_right.size() != r.centerline.size())
      throw InputError("road widths: one [left, right] pair per centerline point is needed");
    for (std::size_t i = 0; i < r.centerline.size(); ++i) {
      require_finite("road centerline[" + std::to_string(i) + "].x", r.centerline[i].x());
      require_finite("road centerline[" + std::to_string(i) + "].y", r.centerline[i].y());
      require_positive("road width_left[" + std::to_string(i) + "]", r.width_left[i]);
      require_positive("road width_right[" + std::to_string(i) + "]", r.width_right[i]);
      if (i + 1 < r.centerline.size() && (r.centerline[i + 1] - r.centerline[i]).norm() < 1e-9)
        throw InputError("road centerline points " + std::to_string(i) + " and " +
                         std::to_string(i + 1) + " coincide");
    }
  }
  for (std::size_t k = 0; k < world.lanes.size(); ++k) {
    if (world.lanes[k].size() < 3)
      throw InputError("lane polygon " + std::to_string(k) + " has " +
                       std::to_string(world.lanes[k].size()) + " points, needs at least 3");
    for (const Vec2& p : world.lanes[k])
      if (!p.allFinite())
        throw InputError("lane polygon " + std::to_string(k) + ": non-finite point");
  }
  for (std::size_t k = 0; k < world.obstacles.size(); ++k) {
    const Obstacle& o = world.obstacles[k];
    const std::string name = o.label.empty() ? "obstacles[" + std::to_string(k) + "]" : o.label;
    require_finite(name + ".center.x", o.center.x());
    require_finite(name + ".center.y", o.center.y());
    require_finite(name + ".velocity.x", o.velocity.x());
    require_finite(name + ".velocity.y", o.velocity.y());
    for (std::size_t w = 0; w < o.waypoints.size(); ++w) {
      for (int c = 0; c < 3; ++c)
        require_finite(name + ".waypoints[" + std::to_string(w) + "][" + std::to_string(c) + "]",
                       o.waypoints[w][c]);
      if (w > 0 && !(o.waypoints[w][0] > o.waypoints[w - 1][0]))
        fail_value(name + ".waypoints[" + std::to_string(w) + "][0]", o.waypoints[w][0],
                   "must be later than the waypoint before");
    }
    if (!o.waypoint_headings.empty() && o.waypoint_headings.size() != o.waypoints.size())
      throw InputError(name + ": one heading per waypoint is needed");
    for (double h : o.waypoint_headings) require_finite(name + " waypoint heading", h);
    for (const auto& w : o.present)
      if (!std::isfinite(w[0]) || !std::isfinite(w[1]) || w[1] < w[0])
        throw InputError(name + ": bad presence window [" + show(w[0]) + ", " + show(w[1]) + "]");
    switch (o.shape) {
      case Obstacle::Shape::circle:
        require_positive(name + ".radius", o.radius);
        break;
      case Obstacle::Shape::rectangle:
        require_positive(name + ".length", o.length);
        require_positive(name + ".width", o.width);
        require_finite(name + ".heading", o.heading);
        break;
      case Obstacle::Shape::polygon:
        if (o.points.size() < 3)
          throw InputError(name + ".points has " + std::to_string(o.points.size()) +
                           " points, needs at least 3");
        for (std::size_t i = 0; i < o.points.size(); ++i) {
          require_finite(name + ".points[" + std::to_string(i) + "].x", o.points[i].x());
          require_finite(name + ".points[" + std::to_string(i) + "].y", o.points[i].y());
        }
        break;
    }
  }
}

void add_obstacle(OccupancyGrid& grid, const Obstacle& o, const Pose2& vehicle,
                  const CellBox& region) {
  const GridSpec& s = grid.spec;
  const CellBox roi = region.clipped(s);
  if (o.shape == Obstacle::Shape::circle) {
    const Vec2 c = vehicle.to_local(o.center);
    const int ix0 = std::max(roi.ix0, cell_floor(c.x() - o.radius, s.origin_x, s.resolution, s.nx));
    const int ix1 = std::min(roi.ix1, cell_floor(c.x() + o.radius, s.origin_x, s.resolution, s.nx));
    const int iy0 = std::max(roi.iy0, cell_floor(c.y() - o.radius, s.origin_y, s.resolution, s.ny));
    const int iy1 = std::min(roi.iy1, cell_floor(c.y() + o.radius, s.origin_y, s.resolution, s.ny));
    for (int iy = iy0; iy <= iy1; ++iy)
      for (int ix = ix0; ix <= ix1; ++ix)
        if ((Vec2(s.centre_x(ix), s.centre_y(iy)) - c).norm() <= o.radius)
          grid.at(ix, iy) = Cell::occupied;
    mark_cell(grid, c, Cell::occupied, roi);  // an obstacle smaller than a cell still occupies one
    return;
  }
  std::vector<Vec2> poly;
  const PoseFrame frame(vehicle);
  for (const Vec2& p : o.outline()) poly.push_back(frame.to_local(p));
  fill_polygon(grid, poly, Cell::occupied, roi);
  for (const Vec2& p : poly) mark_cell(grid, p, Cell::occupied, roi);
}

void add_obstacle(OccupancyGrid& grid, const Obstacle& o, const Pose2& vehicle) {
  add_obstacle(grid, o, vehicle, CellBox::all(grid.spec));
}

std::vector<std::vector<Vec2>> Road::quads() const {
  const std::vector<Vec2> left = left_boundary(), right = right_boundary();
  std::vector<std::vector<Vec2>> out;
  const std::size_t segments = extended(*this).segment_count();
  for (std::size_t i = 0; i < segments; ++i) {
    const std::size_t j = (i + 1) % left.size();
    out.push_back({left[i], left[j], right[j], right[i]});
  }
  return out;
}

}  // namespace tentacles
