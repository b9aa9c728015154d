#include "tentacles/planner/classify.hpp"

#include <cmath>

namespace tentacles {

std::vector<SampledPath> sample_fan(const Fan& fan, double step) {
  std::vector<SampledPath> out;
  out.reserve(fan.tentacles.size());
  for (const Tentacle& t : fan.tentacles) out.push_back(sample(t.path, step));
  return out;
}

bool zone_leaves_grid(const SampledPath& sp, double dc, const GridSpec& g) {
  const double dc2 = dc * dc;
  for (std::size_t j = 0; j < sp.size(); ++j) {
    const DiskBounds b = disk_bounds(g, sp.x[j], sp.y[j], dc);
    if (b.ix0 >= 0 && b.iy0 >= 0 && b.ix1 < g.nx && b.iy1 < g.ny) continue;
    for (int iy = b.iy0; iy <= b.iy1; ++iy)
      for (int ix = b.ix0; ix <= b.ix1; ++ix)
        if (!g.contains(ix, iy) && in_disk(g, ix, iy, sp.x[j], sp.y[j], dc2)) return true;
  }
  return false;
}

std::vector<Classification> classify_reference(const std::vector<SampledPath>& samples, double dc,
                                               double collision_distance, const BitGrid& grid) {
  const GridSpec& g = grid.spec;
  const double dc2 = dc * dc;
  std::vector<Classification> out(samples.size());
  for (std::size_t t = 0; t < samples.size(); ++t) {
    const SampledPath& sp = samples[t];
    Classification& c = out[t];
    for (std::size_t j = 0; j < sp.size() && !c.obstacle_distance; ++j) {
      const DiskBounds b = disk_bounds(g, sp.x[j], sp.y[j], dc);
      for (int iy = std::max(b.iy0, 0); iy <= std::min(b.iy1, g.ny - 1) && !c.obstacle_distance;
           ++iy)
        for (int ix = std::max(b.ix0, 0); ix <= std::min(b.ix1, g.nx - 1); ++ix)
          if (in_disk(g, ix, iy, sp.x[j], sp.y[j], dc2) && grid.blocked(ix, iy)) {
            c.obstacle_distance = sp.s[j];
            break;
          }
    }
    c.navigable = is_navigable(c.obstacle_distance, collision_distance);
    c.leaves_grid = zone_leaves_grid(sp, dc, g);
  }
  return out;
}

CellBox sampled_reach(const std::vector<SampledPath>& samples, double dc, const GridSpec& g) {
  CellBox box;
  for (const SampledPath& sp : samples)
    for (std::size_t j = 0; j < sp.size(); ++j) {
      const DiskBounds b = disk_bounds(g, sp.x[j], sp.y[j], dc);
      box.include(CellBox{b.ix0, b.iy0, b.ix1, b.iy1}.clipped(g));
    }
  return box;
}

// Row by row, the disk's exact interval of cells, its blocked bits a word at a time.
bool disk_blocked(const BitGrid& g, const CellBox& region, double px, double py, double r) {
  const DiskBounds b = disk_bounds(g.spec, px, py, r);
  const double r2 = r * r;
  for (int iy = std::max(b.iy0, region.iy0); iy <= std::min(b.iy1, region.iy1); ++iy) {
    const RowEstimate e = estimate_disk_row(g.spec, b, iy, px, py, r2);
    if (!e.hit) continue;
    // The exact ends lie within a cell of the estimate's (estimate_disk_row): a row with nothing
    // blocked even two cells beyond them is free, and most are, so are not refined.
    if (!g.any_blocked(iy, std::max(e.lo - 2, region.ix0), std::min(e.hi + 2, region.ix1)))
      continue;
    const auto [lo, hi] = exact_disk_row(g.spec, b, e, iy, px, py, r2);
    if (g.any_blocked(iy, std::max(lo, region.ix0), std::min(hi, region.ix1))) return true;
  }
  return false;
}

}  // namespace tentacles
