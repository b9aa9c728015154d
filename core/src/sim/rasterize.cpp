#include "tentacles/sim/rasterize.hpp"

#include <algorithm>
#include <cmath>

namespace tentacles {

namespace {

// Buckets of at least this side, and at most kMaxBuckets per axis over the polygons' extent.
constexpr double kBucketSide = 16.0;  // [m]
constexpr int kMaxBuckets = 1024;
// [m] added around a query: a polygon's box and the cells' box are exact, this keeps rounding
// from ever dropping a polygon that touches the cells.
constexpr double kQueryMargin = 1.0;

}  // namespace

MapRaster::MapRaster(const World& world) : bounded_(world.bounded()) {
  map_.map = world.map;
  if (world.has_road) polygons_ = world.road.quads();
  polygons_.insert(polygons_.end(), world.lanes.begin(), world.lanes.end());
  index();
}

void MapRaster::index() {
  extent_ = {INFINITY, INFINITY, -INFINITY, -INFINITY};
  for (const auto& poly : polygons_) {
    Box b{INFINITY, INFINITY, -INFINITY, -INFINITY};
    for (const Vec2& p : poly)
      b = {std::min(b.x0, p.x()), std::min(b.y0, p.y()), std::max(b.x1, p.x()),
           std::max(b.y1, p.y())};
    boxes_.push_back(b);
    extent_ = {std::min(extent_.x0, b.x0), std::min(extent_.y0, b.y0), std::max(extent_.x1, b.x1),
               std::max(extent_.y1, b.y1)};
  }
  seen_.assign(polygons_.size(), 0);
  if (polygons_.empty()) return;
  const double side = std::max(extent_.x1 - extent_.x0, extent_.y1 - extent_.y0);
  bucket_ = std::max(kBucketSide, side / kMaxBuckets);
  bx_ = static_cast<int>((extent_.x1 - extent_.x0) / bucket_) + 1;
  by_ = static_cast<int>((extent_.y1 - extent_.y0) / bucket_) + 1;
  buckets_.assign(static_cast<std::size_t>(bx_) * by_, {});
  auto col = [&](double x) { return static_cast<int>((x - extent_.x0) / bucket_); };
  auto row = [&](double y) { return static_cast<int>((y - extent_.y0) / bucket_); };
  for (std::size_t i = 0; i < boxes_.size(); ++i)
    for (int r = row(boxes_[i].y0); r <= std::min(by_ - 1, row(boxes_[i].y1)); ++r)
      for (int c = col(boxes_[i].x0); c <= std::min(bx_ - 1, col(boxes_[i].x1)); ++c)
        buckets_[static_cast<std::size_t>(r) * bx_ + c].push_back(static_cast<int>(i));
}

std::vector<int> MapRaster::overlapping(const Box& q) {
  std::vector<int> out;
  if (polygons_.empty() || q.x1 < extent_.x0 || q.y1 < extent_.y0 || q.x0 > extent_.x1 ||
      q.y0 > extent_.y1)
    return out;
  ++query_;
  auto clamp_to = [&](double v, double origin, int n) {
    return std::clamp(static_cast<int>(std::floor((v - origin) / bucket_)), 0, n - 1);
  };
  for (int r = clamp_to(q.y0, extent_.y0, by_); r <= clamp_to(q.y1, extent_.y0, by_); ++r)
    for (int c = clamp_to(q.x0, extent_.x0, bx_); c <= clamp_to(q.x1, extent_.x0, bx_); ++c)
      for (const int i : buckets_[static_cast<std::size_t>(r) * bx_ + c]) {
        const Box& b = boxes_[i];
        if (seen_[i] == query_ || b.x1 < q.x0 || b.x0 > q.x1 || b.y1 < q.y0 || b.y0 > q.y1)
          continue;
        seen_[i] = query_;
        out.push_back(i);
      }
  std::sort(out.begin(), out.end());
  return out;
}

void MapRaster::fill(OccupancyGrid& grid, const Pose2& vehicle, const CellBox& region,
                     const std::vector<Obstacle>& obstacles) {
  const GridSpec& spec = grid.spec;
  const CellBox roi = region.clipped(spec);
  const Cell background = bounded_ ? Cell::occupied : Cell::free;
  for (int iy = roi.iy0; iy <= roi.iy1; ++iy)
    std::fill_n(&grid.at(roi.ix0, iy), roi.ix1 - roi.ix0 + 1, background);
  if (roi.empty()) return;
  // The cells' world box: the four corners of the roi, turned into the world frame.
  Box cells{INFINITY, INFINITY, -INFINITY, -INFINITY};
  for (const int ix : {roi.ix0, roi.ix1 + 1})
    for (const int iy : {roi.iy0, roi.iy1 + 1}) {
      const Vec2 p = vehicle.to_world(
          {spec.origin_x + ix * spec.resolution, spec.origin_y + iy * spec.resolution});
      cells = {std::min(cells.x0, p.x()), std::min(cells.y0, p.y()), std::max(cells.x1, p.x()),
               std::max(cells.y1, p.y())};
    }
  cells = {cells.x0 - kQueryMargin, cells.y0 - kQueryMargin, cells.x1 + kQueryMargin,
           cells.y1 + kQueryMargin};
  std::vector<Vec2> local;
  const PoseFrame frame(vehicle);
  for (const int i : overlapping(cells)) {
    local.clear();
    for (const Vec2& p : polygons_[i]) local.push_back(frame.to_local(p));
    fill_polygon(grid, local, Cell::free, roi);
  }
  if (map_.map) {
    // Each ego cell takes the map cell under its centre (an affine walk along the rows).
    const Vec2 ex = vehicle.to_world({spec.resolution, 0.0}) - vehicle.to_world({0.0, 0.0});
    for (int iy = roi.iy0; iy <= roi.iy1; ++iy) {
      Vec2 p = vehicle.to_world({spec.centre_x(roi.ix0), spec.centre_y(iy)});
      for (int ix = roi.ix0; ix <= roi.ix1; ++ix, p += ex)
        if (map_.map_blocked(p)) grid.at(ix, iy) = Cell::occupied;
    }
  }
  for (const Obstacle& o : obstacles) add_obstacle(grid, o, vehicle, roi);
}

OccupancyGrid rasterize(const World& world, const Pose2& vehicle, const GridSpec& spec) {
  return rasterize(world, vehicle, spec, CellBox::all(spec));
}

OccupancyGrid rasterize(const World& world, const Pose2& vehicle, const GridSpec& spec,
                        const CellBox& region) {
  OccupancyGrid grid(spec, Cell::unknown);
  MapRaster(world).fill(grid, vehicle, region, world.obstacles);
  return grid;
}

}  // namespace tentacles
