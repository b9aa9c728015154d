#include "tentacles/ground.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <numbers>

#include "tentacles/azimuth.hpp"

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

// The range and bearing of every point: one pass that vectorises (AVX-512 where the CPU has it,
// with the same operations in the same order, so the same values).
[[gnu::target_clones("avx512f", "default")]] void polar(const float* x, const float* y,
                                                        std::size_t n, float* range,
                                                        float* bearing) {
  for (std::size_t i = 0; i < n; ++i) {
    range[i] = std::sqrt(x[i] * x[i] + y[i] * y[i]);
    bearing[i] = azimuth(x[i], y[i]);
  }
}

PointClass classify(float height, const CloudParams& p) {
  if (height < p.obstacle_min_height) return PointClass::ground;
  return height <= p.obstacle_max_height ? PointClass::obstacle : PointClass::overhang;
}

}  // namespace

GroundSegmentation segment_ground(const PointCloud& c, const CloudParams& p) {
  validate(p);
  const std::size_t n = c.x.size();
  GroundSegmentation g;
  g.label.resize(n);
  g.height.resize(n);
  g.range.resize(n);
  g.bearing.resize(n);
  polar(c.x.data(), c.y.data(), n, g.range.data(), g.bearing.data());
  const float max_range = n == 0 ? 0.0f : *std::max_element(g.range.begin(), g.range.end());
  const float hx = static_cast<float>(p.self_half_length),
              hy = static_cast<float>(p.self_half_width);
  auto ego = [&](std::size_t i) { return std::abs(c.x[i]) <= hx && std::abs(c.y[i]) <= hy; };
  if (p.ground_model == "flat") {
    for (std::size_t i = 0; i < n; ++i) {
      g.height[i] = c.z[i] + static_cast<float>(p.sensor_height);
      g.label[i] = ego(i) ? PointClass::ego : classify(g.height[i], p);
    }
    return g;
  }
  // The lowest return of each (sector, bin), then each sector's ground line.
  const int sectors = p.ground_sectors;
  // Returns beyond the model's reach (none in a real scan) share the last bin.
  const float reach = static_cast<float>(kGroundReach);
  const int bins = static_cast<int>(std::min(max_range, reach) / p.ground_bin) + 1;
  const float per_sector = static_cast<float>(sectors / (2.0 * std::numbers::pi));
  const float per_bin = static_cast<float>(1.0 / p.ground_bin);
  std::vector<int> cell(n);
  for (std::size_t i = 0; i < n; ++i) {
    const int s = std::min(static_cast<int>(g.bearing[i] * per_sector), sectors - 1);
    const int b = std::min(static_cast<int>(std::min(g.range[i], reach) * per_bin), bins - 1);
    cell[i] = s * bins + b;
  }
  const std::size_t polar = static_cast<std::size_t>(sectors) * bins;
  std::vector<float> lowest(polar, std::numeric_limits<float>::infinity()), ground(polar);
  for (std::size_t i = 0; i < n; ++i)
    if (!ego(i)) lowest[cell[i]] = std::min(lowest[cell[i]], c.z[i]);
  for (int s = 0; s < sectors; ++s)
    fit_sector(&lowest[static_cast<std::size_t>(s) * bins],
               &ground[static_cast<std::size_t>(s) * bins], bins, p);
  for (std::size_t i = 0; i < n; ++i) {
    g.height[i] = c.z[i] - ground[cell[i]];
    g.label[i] = ego(i) ? PointClass::ego : classify(g.height[i], p);
  }
  return g;
}

}  // namespace tentacles
