#include "tentacles/lidar.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <random>
#include <stdexcept>

#include "tentacles/error.hpp"
#include "tentacles/io.hpp"

namespace tentacles {
namespace {

// Distance along the ray o + t·d (|d| = 1) to segment ab, or INFINITY.
double ray_segment(const Vec2& o, const Vec2& d, const Vec2& a, const Vec2& b) {
  const Vec2 e = b - a;
  const double denom = d.x() * e.y() - d.y() * e.x();
  if (std::abs(denom) < 1e-15) return INFINITY;
  const Vec2 w = a - o;
  const double t = (w.x() * e.y() - w.y() * e.x()) / denom;
  const double u = (w.x() * d.y() - w.y() * d.x()) / denom;
  return (t >= 0.0 && u >= 0.0 && u <= 1.0) ? t : INFINITY;
}

double ray_circle(const Vec2& o, const Vec2& d, const Vec2& c, double r) {
  const Vec2 oc = o - c;
  const double b = oc.dot(d), cc = oc.squaredNorm() - r * r;
  if (cc <= 0.0) return 0.0;  // the sensor is inside
  const double disc = b * b - cc;
  if (disc < 0.0) return INFINITY;
  const double t = -b - std::sqrt(disc);
  return t >= 0.0 ? t : INFINITY;
}

struct Segment {
  Vec2 a, b;
};

int beam_count(const LidarParams& p) {
  return static_cast<int>(std::floor(p.fov / p.angular_resolution + 1e-9)) + 1;
}

}  // namespace

const FieldTable<LidarParams>& lidar_fields() {
  using P = LidarParams;
  using R = Rule;
  static const FieldTable<P> t{
      "lidar",
      {field("fov", &P::fov, "rad", "field of view, centred ahead, <= 2 pi", R::positive()),
       field("angular_resolution", &P::angular_resolution, "rad", "between beams", R::positive()),
       field("range", &P::range, "m", "", R::positive()),
       field("mount_x", &P::mount_x, "m", "ahead of the centre of gravity"),
       field("mount_y", &P::mount_y, "m", "left of the centre of gravity"),
       field("noise_std", &P::noise_std, "m", "Gaussian range noise", R::non_negative())}};
  return t;
}

void validate(const LidarParams& p) {
  check_fields(lidar_fields(), p);
  if (p.fov > 2.0 * std::numbers::pi + 1e-12) fail_value("lidar fov", p.fov, "must be <= 2 pi");
  if (p.fov / p.angular_resolution > 1e6)
    fail_value("lidar angular_resolution", p.angular_resolution, "gives more than 1e6 beams");
}

std::vector<double> cast_beams(const World& world, const Pose2& vehicle, const LidarParams& p) {
  validate(p);
  const Vec2 origin = vehicle.to_world({p.mount_x, p.mount_y});
  // Only the segments that can be within range take part.
  std::vector<Segment> segments;
  auto add_polyline = [&](const std::vector<Vec2>& pts, bool closed) {
    const std::size_t n = pts.size();
    for (std::size_t i = 0; i + (closed ? 0 : 1) < n; ++i) {
      const Vec2& a = pts[i];
      const Vec2& b = pts[(i + 1) % n];
      if (distance_to_segment(origin, a, b) <= p.range) segments.push_back({a, b});
    }
  };
  if (world.has_road) {
    add_polyline(world.road.left_boundary(), world.road.closed);
    add_polyline(world.road.right_boundary(), world.road.closed);
  }
  for (const Obstacle& o : world.obstacles)
    if (o.shape != Obstacle::Shape::circle) add_polyline(o.outline(), true);

  const int beams = beam_count(p);
  std::vector<double> ranges(beams, INFINITY);
  for (int k = 0; k < beams; ++k) {
    const double a = vehicle.psi - 0.5 * p.fov + k * p.angular_resolution;
    const Vec2 d(std::cos(a), std::sin(a));
    double best = INFINITY;
    for (const Segment& s : segments) best = std::min(best, ray_segment(origin, d, s.a, s.b));
    for (const Obstacle& o : world.obstacles)
      if (o.shape == Obstacle::Shape::circle)
        best = std::min(best, ray_circle(origin, d, o.center, o.radius));
    ranges[k] = best <= p.range ? best : INFINITY;
  }
  return ranges;
}

OccupancyGrid simulate_lidar(const World& world, const Pose2& vehicle, const GridSpec& spec,
                             const LidarParams& p, std::uint64_t seed) {
  return simulate_lidar(world, vehicle, spec, p, seed, CellBox::all(spec));
}

LidarCells::LidarCells(const GridSpec& spec, const LidarParams& p, const CellBox& box)
    : box_(box.clipped(spec)) {
  const double half_cell = 0.5 * spec.resolution * std::numbers::sqrt2;
  const double full_circle = 2.0 * std::numbers::pi;
  const bool wraps = p.fov >= full_circle - 1e-9;
  const int beams = beam_count(p);
  const std::size_t n =
      box_.empty() ? 0
                   : static_cast<std::size_t>(box_.ix1 - box_.ix0 + 1) * (box_.iy1 - box_.iy0 + 1);
  beam_.assign(n, -1);
  range_.assign(n, INFINITY);
  for (int iy = box_.iy0; iy <= box_.iy1; ++iy)
    for (int ix = box_.ix0; ix <= box_.ix1; ++ix) {
      const Vec2 c(spec.centre_x(ix) - p.mount_x, spec.centre_y(iy) - p.mount_y);
      const double r = c.norm();
      if (r > p.range + half_cell) continue;
      // Bearing relative to the first beam, in [0, 2π).
      double bearing = std::atan2(c.y(), c.x()) + 0.5 * p.fov;
      bearing = std::fmod(std::fmod(bearing, full_circle) + full_circle, full_circle);
      int k = static_cast<int>(std::lround(bearing / p.angular_resolution));
      if (wraps)
        k %= beams;
      else if (k >= beams) {
        // Beyond the last beam: within half a beam of it, or of the first one across the gap.
        if (bearing - (beams - 1) * p.angular_resolution <= 0.5 * p.angular_resolution)
          k = beams - 1;
        else
          continue;
      }
      beam_[index(ix, iy)] = k;
      range_[index(ix, iy)] = r;
    }
}

OccupancyGrid simulate_lidar(const World& world, const Pose2& vehicle, const GridSpec& spec,
                             const LidarParams& p, std::uint64_t seed, const CellBox& region) {
  return simulate_lidar(world, vehicle, LidarCells(spec, p, region), spec, p, seed, region);
}

OccupancyGrid simulate_lidar(const World& world, const Pose2& vehicle, const LidarCells& cells,
                             const GridSpec& spec, const LidarParams& p, std::uint64_t seed,
                             const CellBox& region) {
  const CellBox roi = region.clipped(spec);
  if (!roi.empty() &&
      !(cells.box().contains(roi.ix0, roi.iy0) && cells.box().contains(roi.ix1, roi.iy1)))
    throw std::logic_error("simulate_lidar: the region is outside the cells computed");
  std::vector<double> ranges = cast_beams(world, vehicle, p);
  if (p.noise_std > 0.0) {
    std::mt19937_64 rng(seed);
    std::normal_distribution<double> noise(0.0, p.noise_std);
    for (double& r : ranges)
      if (std::isfinite(r)) r = std::max(0.0, r + noise(rng));
  }
  OccupancyGrid grid(spec, Cell::unknown);
  const double half_cell = 0.5 * spec.resolution * std::numbers::sqrt2;
  for (int iy = roi.iy0; iy <= roi.iy1; ++iy)
    for (int ix = roi.ix0; ix <= roi.ix1; ++ix) {
      const int k = cells.beam(ix, iy);
      if (k < 0) continue;
      const double r = cells.range(ix, iy), hit = ranges[k];
      if (r < hit - half_cell)
        grid.at(ix, iy) = r <= p.range ? Cell::free : Cell::unknown;
      else if (r <= hit + half_cell)
        grid.at(ix, iy) = Cell::occupied;
    }
  // The exact cell of every hit is occupied, whatever its centre's bearing.
  const Vec2 o(p.mount_x, p.mount_y);
  for (int k = 0; k < static_cast<int>(ranges.size()); ++k) {
    if (!std::isfinite(ranges[k])) continue;
    const double a = -0.5 * p.fov + k * p.angular_resolution;
    const Vec2 h = o + ranges[k] * Vec2(std::cos(a), std::sin(a));
    const int ix = static_cast<int>(std::floor((h.x() - spec.origin_x) / spec.resolution));
    const int iy = static_cast<int>(std::floor((h.y() - spec.origin_y) / spec.resolution));
    if (roi.contains(ix, iy)) grid.at(ix, iy) = Cell::occupied;
  }
  return grid;
}

CloudFormat parse_cloud_format(const std::string& name) {
  if (name == "kitti") return CloudFormat::kitti;
  if (name == "nuscenes") return CloudFormat::nuscenes;
  throw InputError("format = '" + name + "' is not one of kitti, nuscenes");
}

PointCloud read_point_cloud(const std::filesystem::path& path, CloudFormat format) {
  const std::size_t stride = format == CloudFormat::kitti ? 4 : 5;
  const std::size_t point_bytes = stride * sizeof(float);
  const std::string data = read_file(path, std::size_t(1) << 30);
  if (data.empty()) throw InputError(path.string() + ": empty point cloud");
  if (data.size() % point_bytes != 0)
    throw InputError(path.string() + ": size " + std::to_string(data.size()) +
                     " bytes is not a whole number of " + std::to_string(point_bytes) +
                     "-byte points (" + (format == CloudFormat::kitti ? "kitti" : "nuscenes") +
                     "); truncated or wrong --format?");
  const std::size_t n = data.size() / point_bytes;
  PointCloud cloud;
  cloud.x.resize(n);
  cloud.y.resize(n);
  cloud.z.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    float v[3];
    std::memcpy(v, data.data() + i * point_bytes, sizeof v);
    for (int c = 0; c < 3; ++c)
      if (!std::isfinite(v[c]))
        throw InputError(path.string() + ": point " + std::to_string(i) + " coordinate " +
                         "xyz"[c] + " = " + show(v[c]) + " is not finite");
    if (format == CloudFormat::nuscenes) {  // sensor x right, y forward → x forward, y left
      cloud.x[i] = v[1];
      cloud.y[i] = -v[0];
    } else {
      cloud.x[i] = v[0];
      cloud.y[i] = v[1];
    }
    cloud.z[i] = v[2];
  }
  return cloud;
}

CloudParams default_cloud_params(CloudFormat format) {
  CloudParams p;
  if (format == CloudFormat::nuscenes) p.sensor_height = 1.84;
  return p;
}

const FieldTable<CloudParams>& cloud_fields() {
  using P = CloudParams;
  using R = Rule;
  static const FieldTable<P> t{
      "cloud",
      {field("sensor_height", &P::sensor_height, "m", "above the ground", R::positive()),
       field("obstacle_min_height", &P::obstacle_min_height, "m",
             "above ground: lower returns are ground"),
       field("obstacle_max_height", &P::obstacle_max_height, "m",
             "above ground: higher returns are ignored"),
       field("mount_x", &P::mount_x, "m", "sensor ahead of the centre of gravity"),
       field("mount_y", &P::mount_y, "m", "sensor left of the centre of gravity"),
       field("blind_radius", &P::blind_radius, "m", "free radius around the sensor",
             R::non_negative()),
       field("unobserved_free", &P::unobserved_free, "",
             "cells no ray reached are free, not unknown"),
       field("self_half_length", &P::self_half_length, "m", "ego returns dropped within",
             R::non_negative()),
       field("self_half_width", &P::self_half_width, "m", "ego returns dropped within",
             R::non_negative())}};
  return t;
}

void validate(const CloudParams& p) {
  check_fields(cloud_fields(), p);
  if (!(p.obstacle_max_height > p.obstacle_min_height))
    fail_value("cloud obstacle_max_height", p.obstacle_max_height,
               "must be > obstacle_min_height = " + show(p.obstacle_min_height));
}

OccupancyGrid cloud_to_grid(const PointCloud& cloud, const GridSpec& spec, const CloudParams& p) {
  validate(p);
  OccupancyGrid grid(spec, p.unobserved_free ? Cell::free : Cell::unknown);
  std::vector<std::uint8_t> seen_free(spec.cell_count(), 0), hit(spec.cell_count(), 0);
  auto cell_of = [&](double x, double y, int& ix, int& iy) {
    const double fx = std::floor((x - spec.origin_x) / spec.resolution);
    const double fy = std::floor((y - spec.origin_y) / spec.resolution);
    if (!(fx >= 0 && fy >= 0 && fx < spec.nx && fy < spec.ny)) return false;  // also NaN
    ix = static_cast<int>(fx);
    iy = static_cast<int>(fy);
    return true;
  };
  const double step = 0.5 * spec.resolution;
  // No ray needs to march farther than the grid's farthest corner from the sensor.
  const double x1 = spec.origin_x + spec.nx * spec.resolution - p.mount_x,
               x0 = spec.origin_x - p.mount_x;
  const double y1 = spec.origin_y + spec.ny * spec.resolution - p.mount_y,
               y0 = spec.origin_y - p.mount_y;
  const double reach =
      std::max({std::hypot(x0, y0), std::hypot(x0, y1), std::hypot(x1, y0), std::hypot(x1, y1)}) +
      step;
  for (std::size_t i = 0; i < cloud.x.size(); ++i) {
    const double height = cloud.z[i] + p.sensor_height;
    if (height > p.obstacle_max_height) continue;
    if (std::abs(cloud.x[i]) <= p.self_half_length && std::abs(cloud.y[i]) <= p.self_half_width)
      continue;  // the ego car
    const double px = cloud.x[i] + p.mount_x, py = cloud.y[i] + p.mount_y;
    const bool obstacle = height >= p.obstacle_min_height;
    // Free along the ray, up to the cell before its end.
    const double dx = px - p.mount_x, dy = py - p.mount_y;
    const double len = std::hypot(dx, dy);
    const int steps = static_cast<int>(std::min(len, reach) / step);
    int ex = 0, ey = 0;
    const bool end_in = cell_of(px, py, ex, ey);
    for (int k = 0; k < steps; ++k) {
      const double t = k * step / len;
      int ix, iy;
      if (!cell_of(p.mount_x + t * dx, p.mount_y + t * dy, ix, iy)) continue;
      if (end_in && ix == ex && iy == ey) break;
      seen_free[static_cast<std::size_t>(iy) * spec.nx + ix] = 1;
    }
    if (end_in) (obstacle ? hit : seen_free)[static_cast<std::size_t>(ey) * spec.nx + ex] = 1;
  }
  for (int iy = 0; iy < spec.ny; ++iy)
    for (int ix = 0; ix < spec.nx; ++ix) {
      const std::size_t k = static_cast<std::size_t>(iy) * spec.nx + ix;
      const bool blind = std::hypot(spec.centre_x(ix) - p.mount_x, spec.centre_y(iy) - p.mount_y) <=
                         p.blind_radius;
      if (hit[k])
        grid.cells[k] = Cell::occupied;
      else if (seen_free[k] || blind)
        grid.cells[k] = Cell::free;
    }
  return grid;
}

}  // namespace tentacles
