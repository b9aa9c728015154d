#include "tentacles/sim/lidar.hpp"

#include <algorithm>
#include <cmath>
#include <random>
#include <stdexcept>

#include "tentacles/base/error.hpp"
#include "tentacles/base/io.hpp"
#include "tentacles/base/simd.hpp"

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

// One row of cells from their beams (the last index for none) and ranges; branch-free, so that
// it vectorises with gathers where the CPU has AVX-512 (the same comparisons, the same cells).
[[gnu::always_inline]] inline void scan_row_body(int n, const int* __restrict beam,
                                                 const double* __restrict range,
                                                 const double* __restrict before,
                                                 const double* __restrict upto, double max_range,
                                                 Cell* __restrict out) {
  for (int i = 0; i < n; ++i) {
    const double r = range[i];
    const int k = beam[i];
    const std::uint8_t free = r <= max_range ? 0 : 2, hit = r <= upto[k] ? 1 : 2;
    out[i] = static_cast<Cell>(r < before[k] ? free : hit);
  }
}
TENTACLES_AVX512_CLONE("arch=x86-64-v4", void, scan_row,
                       (int n, const int* __restrict beam, const double* __restrict range,
                        const double* __restrict before, const double* __restrict upto,
                        double max_range, Cell* __restrict out),
                       (n, beam, range, before, upto, max_range, out))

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

std::vector<double> cast_beams(const World& world, const Pose2& vehicle, const LidarParams& p,
                               std::vector<char>* seen) {
  validate(p);
  const Vec2 origin = vehicle.to_world({p.mount_x, p.mount_y});
  // Only the segments that can be within range take part.
  // Each segment's owner: the obstacle's index, or −1 for the road's edges.
  std::vector<Segment> segments;
  std::vector<int> owner;
  auto add_polyline = [&](const std::vector<Vec2>& pts, bool closed, int who) {
    const std::size_t n = pts.size();
    for (std::size_t i = 0; i + (closed ? 0 : 1) < n; ++i) {
      const Vec2& a = pts[i];
      const Vec2& b = pts[(i + 1) % n];
      if (distance_to_segment(origin, a, b) > p.range) continue;
      segments.push_back({a, b});
      owner.push_back(who);
    }
  };
  if (world.has_road) {
    add_polyline(world.road.left_boundary(), world.road.closed, -1);
    add_polyline(world.road.right_boundary(), world.road.closed, -1);
  }
  const int count = static_cast<int>(world.obstacles.size());
  for (int i = 0; i < count; ++i)
    if (world.obstacles[i].shape != Obstacle::Shape::circle)
      add_polyline(world.obstacles[i].outline(), true, i);
  if (seen) seen->assign(world.obstacles.size(), 0);

  const int beams = beam_count(p);
  std::vector<double> ranges(beams, INFINITY);
  for (int k = 0; k < beams; ++k) {
    const double a = vehicle.psi - 0.5 * p.fov + k * p.angular_resolution;
    const Vec2 d(std::cos(a), std::sin(a));
    double best = INFINITY;
    int first = -1;  // what the beam hits first
    for (std::size_t j = 0; j < segments.size(); ++j) {
      const double r = ray_segment(origin, d, segments[j].a, segments[j].b);
      if (r < best) first = owner[j];
      best = std::min(best, r);
    }
    for (int i = 0; i < count; ++i) {
      const Obstacle& o = world.obstacles[i];
      if (o.shape != Obstacle::Shape::circle) continue;
      const double r = ray_circle(origin, d, o.center, o.radius);
      if (r < best) first = i;
      best = std::min(best, r);
    }
    ranges[k] = best <= p.range ? best : INFINITY;
    if (seen && first >= 0 && std::isfinite(ranges[k])) (*seen)[first] = 1;
  }
  return ranges;
}

std::vector<double> scan_ranges(const World& world, const Pose2& vehicle, const LidarParams& p,
                                std::uint64_t seed, std::vector<char>* seen) {
  std::vector<double> ranges = cast_beams(world, vehicle, p, seen);
  if (p.noise_std > 0.0) {
    std::mt19937_64 rng(seed);
    std::normal_distribution<double> noise(0.0, p.noise_std);
    for (double& r : ranges)
      if (std::isfinite(r)) r = std::max(0.0, r + noise(rng));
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
  beams_ = beams;
  beam_.assign(n, beams);  // no beam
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
  return lidar_grid(scan_ranges(world, vehicle, p, seed), cells, spec, p, region);
}

OccupancyGrid lidar_grid(const std::vector<double>& ranges, const LidarCells& cells,
                         const GridSpec& spec, const LidarParams& p, const CellBox& region) {
  const CellBox roi = region.clipped(spec);
  if (!roi.empty() &&
      !(cells.box().contains(roi.ix0, roi.iy0) && cells.box().contains(roi.ix1, roi.iy1)))
    throw std::logic_error("simulate_lidar: the region is outside the cells computed");
  OccupancyGrid grid(spec, Cell::unknown);
  // Free before the beam's hit less half a cell's diagonal, occupied up to the hit plus as much;
  // the last entry serves the cells no beam covers (unknown).
  const double half_cell = 0.5 * spec.resolution * std::numbers::sqrt2;
  std::vector<double> before(ranges.size() + 1, -INFINITY), upto(ranges.size() + 1, -INFINITY);
  for (std::size_t k = 0; k < ranges.size(); ++k) {
    before[k] = ranges[k] - half_cell;
    upto[k] = ranges[k] + half_cell;
  }
  // A whole grid's scan on two threads; the planner's small regions on one (no fork to pay).
  const long cells_in = roi.empty() ? 0L : long(roi.ix1 - roi.ix0 + 1) * (roi.iy1 - roi.iy0 + 1);
#pragma omp parallel for num_threads(2) schedule(static) if (cells_in > 100000)
  for (int iy = roi.iy0; iy <= roi.iy1; ++iy)
    scan_row(roi.ix1 - roi.ix0 + 1, cells.beam_row(roi.ix0, iy), cells.range_row(roi.ix0, iy),
             before.data(), upto.data(), p.range, &grid.at(roi.ix0, iy));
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

}  // namespace tentacles
