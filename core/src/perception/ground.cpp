#include "tentacles/perception/ground.hpp"

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numbers>

#include "ground_zones.hpp"
#include "tentacles/base/simd.hpp"
#include "tentacles/perception/azimuth.hpp"

namespace tentacles {
namespace {

// The least-squares line through the last few ground returns of a sector: its slope follows a
// road that bends up or down, while one noisy return moves it little.
class GroundLine {
 public:
  explicit GroundLine(double sensor_height) { add(0.0, -sensor_height); }
  void add(double r, double z) {
    pts_[count_++ % pts_.size()] = {r, z};
    last_r_ = r;
    last_z_ = z;
  }
  double slope() const {
    const std::size_t count = std::min(count_, pts_.size());
    const double n = static_cast<double>(count);
    double sr = 0, sz = 0, srr = 0, srz = 0;
    for (std::size_t i = 0; i < count; ++i) {
      sr += pts_[i][0];
      sz += pts_[i][1];
      srr += pts_[i][0] * pts_[i][0];
      srz += pts_[i][0] * pts_[i][1];
    }
    const double d = n * srr - sr * sr;
    return count < 2 || d <= 0 ? 0.0 : (n * srz - sr * sz) / d;
  }
  double last_r() const { return last_r_; }
  double last_z() const { return last_z_; }

 private:
  std::array<std::array<double, 2>, 4> pts_{};
  std::size_t count_{0};
  double last_r_{0}, last_z_{0};
};

// The ground height at each bin centre of one sector, from the lowest return of each bin
// (+inf where a bin has none).
void fit_sector(const float* lowest, float* ground, int bins, const CloudParams& p) {
  GroundLine line(p.sensor_height);
  double slope = 0.0;
  int filled = 0;  // bins [0, filled) have their ground
  for (int b = 0; b < bins; ++b) {
    if (!std::isfinite(lowest[b])) continue;
    const double r = (b + 0.5) * p.ground_bin, gap = r - line.last_r();
    const double predicted = line.last_z() + slope * gap;
    // The tolerance grows with the gap, but never lets an obstacle's base pass for ground.
    const double tolerance =
        std::max(p.ground_tolerance,
                 std::min(p.ground_tolerance + p.ground_slope_change * gap, p.obstacle_min_height));
    if (std::abs(lowest[b] - predicted) > tolerance) continue;
    // Ground: the bins since the last ground return lie on the chord between the two.
    for (; filled <= b; ++filled) {
      const double rk = (filled + 0.5) * p.ground_bin;
      ground[filled] = static_cast<float>(line.last_z() +
                                          (lowest[b] - line.last_z()) * (rk - line.last_r()) / gap);
    }
    line.add(r, lowest[b]);
    slope = std::clamp(line.slope(), -p.ground_max_slope, p.ground_max_slope);
  }
  // Beyond the last ground return the line goes on.
  for (; filled < bins; ++filled)
    ground[filled] =
        static_cast<float>(line.last_z() + slope * ((filled + 0.5) * p.ground_bin - line.last_r()));
}

// The per-point passes below are plain loops over arrays that vectorise (AVX-512 where the CPU
// has it, with the same operations in the same order, so the same values as scalar code).

// The range and bearing of every point.
[[gnu::always_inline]] inline void polar_body(const float* __restrict x, const float* __restrict y,
                                              std::size_t n, float* __restrict range,
                                              float* __restrict bearing) {
  for (std::size_t i = 0; i < n; ++i) {
    range[i] = std::sqrt(x[i] * x[i] + y[i] * y[i]);
    bearing[i] = azimuth(x[i], y[i]);
  }
}
TENTACLES_AVX512_CLONE("avx512f", void, polar,
                       (const float* __restrict x, const float* __restrict y, std::size_t n,
                        float* __restrict range, float* __restrict bearing),
                       (x, y, n, range, bearing))

// The farthest range. Ranges are finite and ≥ 0, so their bits order as they do: an integer
// maximum vectorises, where a float one would not (NaN rules).
[[gnu::always_inline]] inline float farthest_body(const float* range, std::size_t n) {
  std::int32_t far = 0;
  for (std::size_t i = 0; i < n; ++i) far = std::max(far, std::bit_cast<std::int32_t>(range[i]));
  return std::bit_cast<float>(far);
}
TENTACLES_AVX512_CLONE("avx512f", float, farthest, (const float* range, std::size_t n), (range, n))

// The ego car's own returns marked; the other labels are set once the heights are known.
[[gnu::always_inline]] inline void mark_ego_body(const float* x, const float* y, std::size_t n,
                                                 float hx, float hy, PointClass* label) {
  for (std::size_t i = 0; i < n; ++i) {
    const bool ego = (std::abs(x[i]) <= hx) & (std::abs(y[i]) <= hy);  // no branch
    label[i] = ego ? PointClass::ego : PointClass::ground;
  }
}
TENTACLES_AVX512_CLONE("avx512f", void, mark_ego,
                       (const float* x, const float* y, std::size_t n, float hx, float hy,
                        PointClass* label),
                       (x, y, n, hx, hy, label))

// Every point's (sector, range bin) of the local model, as an index into sector-major bins.
[[gnu::always_inline]] inline void polar_cells_body(const float* range, const float* bearing,
                                                    std::size_t n, float per_sector, float per_bin,
                                                    float reach, int sectors, int bins,
                                                    std::int32_t* cell) {
  for (std::size_t i = 0; i < n; ++i) {
    const int s = std::min(static_cast<int>(bearing[i] * per_sector), sectors - 1);
    const int b = std::min(static_cast<int>(std::min(range[i], reach) * per_bin), bins - 1);
    cell[i] = s * bins + b;
  }
}
TENTACLES_AVX512_CLONE("avx512f", void, polar_cells,
                       (const float* range, const float* bearing, std::size_t n, float per_sector,
                        float per_bin, float reach, int sectors, int bins, std::int32_t* cell),
                       (range, bearing, n, per_sector, per_bin, reach, sectors, bins, cell))

// Every return's class from its height (class_of); the ego car's returns keep their label.
[[gnu::always_inline]] inline void classify_body(const float* height, std::size_t n,
                                                 float ground_below, float min_height,
                                                 float max_height, PointClass* label) {
  for (std::size_t i = 0; i < n; ++i)
    label[i] = class_of(height[i], ground_below, min_height, max_height,
                        label[i] == PointClass::ego, true);
}
TENTACLES_AVX512_CLONE("avx512f", void, classify,
                       (const float* height, std::size_t n, float ground_below, float min_height,
                        float max_height, PointClass* label),
                       (height, n, ground_below, min_height, max_height, label))

// Each point's height above its bin's ground.
[[gnu::always_inline]] inline void heights_body(const float* __restrict z,
                                                const std::int32_t* __restrict cell,
                                                const float* __restrict ground, std::size_t n,
                                                float* __restrict height) {
  for (std::size_t i = 0; i < n; ++i) height[i] = z[i] - ground[cell[i]];
}
TENTACLES_AVX512_CLONE("avx512f", void, heights,
                       (const float* __restrict z, const std::int32_t* __restrict cell,
                        const float* __restrict ground, std::size_t n, float* __restrict height),
                       (z, cell, ground, n, height))

// The local model: the lowest return of each (sector, bin), each sector's ground line, and every
// point's height above its sector's ground at its range.
void local_heights(const PointCloud& c, const CloudParams& p, float max_range,
                   GroundSegmentation& g) {
  const std::size_t n = c.x.size();
  const int sectors = p.ground_sectors;
  // Returns beyond the model's reach (none in a real scan) share the last bin.
  const float reach = static_cast<float>(kGroundReach);
  const int bins = static_cast<int>(std::min(max_range, reach) / p.ground_bin) + 1;
  // Kept from frame to frame: the grid builder segments every frame.
  thread_local std::vector<std::int32_t> cell;
  thread_local std::vector<float> lowest, ground;
  cell.resize(n);
  polar_cells(g.range.data(), g.bearing.data(), n,
              static_cast<float>(sectors / (2.0 * std::numbers::pi)),
              static_cast<float>(1.0 / p.ground_bin), reach, sectors, bins, cell.data());
  const std::size_t polar = static_cast<std::size_t>(sectors) * bins;
  // The ego car's returns go to one spare bin past the end: no branch per point.
  lowest.assign(polar + 1, std::numeric_limits<float>::infinity());
  ground.resize(polar);
  for (std::size_t i = 0; i < n; ++i) {
    const std::size_t k = g.label[i] == PointClass::ego ? polar : std::size_t(cell[i]);
    lowest[k] = std::min(lowest[k], c.z[i]);
  }
  for (int s = 0; s < sectors; ++s)
    fit_sector(&lowest[static_cast<std::size_t>(s) * bins],
               &ground[static_cast<std::size_t>(s) * bins], bins, p);
  heights(c.z.data(), cell.data(), ground.data(), n, g.height.data());
}

}  // namespace

void segment_ground(const PointCloud& c, const CloudParams& p, GroundSegmentation& g) {
  validate(p);
  const std::size_t n = c.x.size();
  g.label.resize(n);
  g.height.resize(n);
  g.range.resize(n);
  g.bearing.resize(n);
  polar(c.x.data(), c.y.data(), n, g.range.data(), g.bearing.data());
  mark_ego(c.x.data(), c.y.data(), n, static_cast<float>(p.self_half_length),
           static_cast<float>(p.self_half_width), g.label.data());
  if (p.ground_model == GroundModel::zones) {
    zone_segment(c, p, g);  // its heights and classes in one pass
    return;
  }
  if (p.ground_model == GroundModel::flat) {
    const float below = static_cast<float>(p.sensor_height);
    for (std::size_t i = 0; i < n; ++i) g.height[i] = c.z[i] + below;
  } else {
    local_heights(c, p, farthest(g.range.data(), n), g);
  }
  const float min_height = static_cast<float>(p.obstacle_min_height);
  classify(g.height.data(), n, min_height, min_height, static_cast<float>(p.obstacle_max_height),
           g.label.data());
}

GroundSegmentation segment_ground(const PointCloud& c, const CloudParams& p) {
  GroundSegmentation g;
  segment_ground(c, p, g);
  return g;
}

}  // namespace tentacles
