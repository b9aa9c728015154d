#include "tentacles/classify.hpp"

#include <cmath>

namespace tentacles {

std::vector<SampledPath> sample_fan(const Fan& fan, double step) {
  std::vector<SampledPath> out;
  out.reserve(fan.tentacles.size());
  for (const Tentacle& t : fan.tentacles) out.push_back(sample(t.path, step));
  return out;
}

bool is_navigable(const std::optional<double>& d, double collision_distance) {
  return !d || *d >= collision_distance;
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
      const double px = sp.x[j], py = sp.y[j];
      // Cell indices whose centres can lie within dc: centre = origin + (i + 0.5)·res.
      const int ix0 = static_cast<int>(std::ceil((px - dc - g.origin_x) / g.resolution - 0.5));
      const int ix1 = static_cast<int>(std::floor((px + dc - g.origin_x) / g.resolution - 0.5));
      const int iy0 = static_cast<int>(std::ceil((py - dc - g.origin_y) / g.resolution - 0.5));
      const int iy1 = static_cast<int>(std::floor((py + dc - g.origin_y) / g.resolution - 0.5));
      for (int iy = iy0; iy <= iy1 && !c.obstacle_distance; ++iy) {
        const double dy = g.centre_y(iy) - py;
        for (int ix = ix0; ix <= ix1; ++ix) {
          const double dx = g.centre_x(ix) - px;
          if (dx * dx + dy * dy > dc2) continue;
          if (!g.contains(ix, iy)) {
            c.leaves_grid = true;
            continue;
          }
          if (grid.blocked(ix, iy)) {
            c.obstacle_distance = sp.s[j];
            break;
          }
        }
      }
    }
    c.navigable = is_navigable(c.obstacle_distance, collision_distance);
  }
  return out;
}

}  // namespace tentacles
