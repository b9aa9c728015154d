// Tentacle classification (§II-C): the zone of a tentacle is every cell whose centre lies within
// dc of one of its sample points; its obstacle distance is the smallest arc length of a sample
// point with a blocked cell (occupied or unknown) in that disk; it is navigable when there is
// none, or when that distance is at least Lc.
#pragma once

#include <algorithm>
#include <cmath>
#include <optional>
#include <utility>
#include <vector>

#include "tentacles/geometry/clothoid.hpp"
#include "tentacles/perception/grid.hpp"
#include "tentacles/planner/fan.hpp"

namespace tentacles {

struct Classification {
  std::optional<double> obstacle_distance;  // [m] arc length; none when the zone is clear
  bool navigable{true};
  bool leaves_grid{false};  // part of the zone lies outside the grid (those cells are skipped)
};

// The disk of a sample point: the index ranges of the cells whose centres can lie within dc, and
// the exact membership test. Every engine uses these two, so that all agree to the last bit.
struct DiskBounds {
  int ix0, ix1, iy0, iy1;
};
inline DiskBounds disk_bounds(const GridSpec& g, double px, double py, double dc) {
  return {static_cast<int>(std::ceil((px - dc - g.origin_x) / g.resolution - 0.5)),
          static_cast<int>(std::floor((px + dc - g.origin_x) / g.resolution - 0.5)),
          static_cast<int>(std::ceil((py - dc - g.origin_y) / g.resolution - 0.5)),
          static_cast<int>(std::floor((py + dc - g.origin_y) / g.resolution - 0.5))};
}
// The test itself, from a centre's offsets dx and its square dy² (a caller that keeps a row's dy²).
inline bool in_disk_offsets(double dx, double dy2, double dc2) {
  return dx * dx + dy2 <= dc2;
}
inline bool in_disk(const GridSpec& g, int ix, int iy, double px, double py, double dc2) {
  const double dx = g.centre_x(ix) - px, dy = g.centre_y(iy) - py;
  return in_disk_offsets(dx, dy * dy, dc2);
}

// The disk's cells in row iy form one interval (|dx| is monotone along the row, and so is its
// rounded square). Its estimate from the row's half chord is within one cell of the exact ends
// (a cell two beyond it lies a whole cell outside the circle, far more than rounding), which the
// membership test then finds.
struct RowEstimate {
  bool hit;  // the row meets the disk's circle at all
  int lo, hi;
};
inline RowEstimate estimate_disk_row(const GridSpec& g, const DiskBounds& box, int iy, double px,
                                     double py, double dc2) {
  const double dy = g.centre_y(iy) - py;
  if (dy * dy > dc2) return {false, 1, 0};
  const double half = std::sqrt(dc2 - dy * dy);
  return {
      true,
      std::max(box.ix0, static_cast<int>(std::ceil((px - half - g.origin_x) / g.resolution - 0.5))),
      std::min(box.ix1,
               static_cast<int>(std::floor((px + half - g.origin_x) / g.resolution - 0.5)))};
}
// The exact interval [lo, hi] of the disk's cells in row iy (lo > hi: none), inside the box.
inline std::pair<int, int> exact_disk_row(const GridSpec& g, const DiskBounds& box,
                                          const RowEstimate& e, int iy, double px, double py,
                                          double dc2) {
  int lo = e.lo, hi = e.hi;
  while (lo <= hi && !in_disk(g, lo, iy, px, py, dc2)) ++lo;
  while (lo - 1 >= box.ix0 && in_disk(g, lo - 1, iy, px, py, dc2)) --lo;
  while (hi >= lo && !in_disk(g, hi, iy, px, py, dc2)) --hi;
  while (hi + 1 <= box.ix1 && in_disk(g, hi + 1, iy, px, py, dc2)) ++hi;
  return {lo, hi};
}

// Whether any cell of the zone lies outside the grid.
bool zone_leaves_grid(const SampledPath& sp, double dc, const GridSpec& g);

// Samples every tentacle every `step` m (the last sample at its end).
std::vector<SampledPath> sample_fan(const Fan& fan, double step);

inline bool is_navigable(const std::optional<double>& obstacle_distance,
                         double collision_distance) {
  return !obstacle_distance || *obstacle_distance >= collision_distance;
}

// The reference engine: for each sample point in order of arc length, walk the cells of the disk
// of radius dc around it and stop at the first blocked cell. No precomputation at all.
std::vector<Classification> classify_reference(const std::vector<SampledPath>& samples, double dc,
                                               double collision_distance, const BitGrid& grid);

// The cells classify_reference() may read: the bounding boxes of the sample disks, clipped.
CellBox sampled_reach(const std::vector<SampledPath>& samples, double dc, const GridSpec& g);

// Whether a blocked cell of `region` (inside the grid) lies in the disk of radius r around
// (px, py): the classification's own disk, for tests outside the fan (the reference offset's
// corridors).
bool disk_blocked(const BitGrid& g, const CellBox& region, double px, double py, double r);

}  // namespace tentacles
