// The ego grid of a point cloud: the fast builder (per-azimuth reach, then each cell once) and
// the reference ray march it is tested against.
#include <immintrin.h>

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <cstdint>
#include <memory>
#include <mutex>
#include <numbers>

#include "tentacles/base/simd.hpp"
#include "tentacles/perception/azimuth.hpp"
#include "tentacles/perception/ground.hpp"
#include "tentacles/perception/point_cloud.hpp"

namespace tentacles {
namespace {

// Every cell's range from the sensor and the azimuth bins its square spans, [first, last] with
// last < 2·bins (a cell across bearing 0 runs on past the last bin): fixed for a grid geometry, a
// mount and a bin count, and kept for the last few.
struct CloudCells {
  GridSpec spec;
  double mount_x{0}, mount_y{0}, blind_radius{0};
  int bins{0};
  std::vector<float> range;
  std::vector<std::uint16_t> first, last;
  int levels{1};  // of the reach table the widest span needs
  // Blocks of 16 cells along a row: the bins they span and their nearest centre (−1 where a
  // block may not be skipped: it crosses a row's end or comes near the sensor).
  std::vector<std::uint16_t> block_first, block_last;
  std::vector<float> block_near;

  bool same(const GridSpec& s, const CloudParams& p) const {
    return s.nx == spec.nx && s.ny == spec.ny && s.resolution == spec.resolution &&
           s.origin_x == spec.origin_x && s.origin_y == spec.origin_y && p.mount_x == mount_x &&
           p.mount_y == mount_y && p.free_space_bins == bins && p.blind_radius == blind_radius;
  }
};

// The bins of the bearings a cell's square covers, from its corners' bearings about its centre's.
void span_of(double x, double y, double hx, double hy, int bins, std::uint16_t& first,
             std::uint16_t& last) {
  const double two_pi = 2.0 * std::numbers::pi, centre = azimuth(float(x), float(y));
  double lo = 0.0, hi = 0.0;
  for (const double dx : {-hx, hx})
    for (const double dy : {-hy, hy}) {
      double d = azimuth(float(x + dx), float(y + dy)) - centre;
      d -= two_pi * std::round(d / two_pi);
      lo = std::min(lo, d);
      hi = std::max(hi, d);
    }
  const double per_bin = bins / two_pi;
  int b0 = static_cast<int>(std::floor((centre + lo) * per_bin));
  int b1 = static_cast<int>(std::floor((centre + hi) * per_bin));
  if (b0 < 0) b0 += bins, b1 += bins;
  b1 = std::min(b1, b0 + bins - 1);
  first = static_cast<std::uint16_t>(b0);
  last = static_cast<std::uint16_t>(b1);
}

void add_blocks(CloudCells& c, const GridSpec& spec, const CloudParams& p) {
  const std::size_t blocks = (spec.cell_count() + 15) / 16;
  c.block_first.assign(blocks, 0);
  c.block_last.assign(blocks, 0);
  c.block_near.assign(blocks, -1.0f);
  const double h = 0.5 * spec.resolution;
  for (std::size_t b = 0; b < blocks; ++b) {
    const std::size_t k0 = 16 * b;
    const int iy = static_cast<int>(k0 / spec.nx), ix0 = static_cast<int>(k0 % spec.nx);
    if (ix0 + 16 > spec.nx) continue;
    const double x0 = spec.centre_x(ix0) - h - p.mount_x,
                 x1 = spec.centre_x(ix0 + 15) + h - p.mount_x;
    const double y = spec.centre_y(iy) - p.mount_y;
    const float near = *std::min_element(&c.range[k0], &c.range[k0] + 16);
    // A block whose rectangle comes within its own size of the sensor spans too wide an angle.
    if (near <= p.blind_radius || near <= 16 * spec.resolution) continue;
    span_of(0.5 * (x0 + x1), y, 0.5 * (x1 - x0), h, p.free_space_bins, c.block_first[b],
            c.block_last[b]);
    // Nor a wide one: it would deepen the reach table for the few blocks near the sensor.
    if (c.block_last[b] - c.block_first[b] >= 256) continue;
    c.levels = std::max(
        c.levels,
        static_cast<int>(std::bit_width(unsigned(c.block_last[b] - c.block_first[b]) + 1u)));
    c.block_near[b] = near;
  }
}

std::shared_ptr<const CloudCells> make_cells(const GridSpec& spec, const CloudParams& p) {
  auto c = std::make_shared<CloudCells>();
  c->spec = spec;
  c->mount_x = p.mount_x;
  c->mount_y = p.mount_y;
  c->bins = p.free_space_bins;
  c->blind_radius = p.blind_radius;
  c->range.resize(spec.cell_count());
  c->first.resize(spec.cell_count());
  c->last.resize(spec.cell_count());
  for (int iy = 0; iy < spec.ny; ++iy)
    for (int ix = 0; ix < spec.nx; ++ix) {
      const std::size_t k = static_cast<std::size_t>(iy) * spec.nx + ix;
      const double x = spec.centre_x(ix) - p.mount_x, y = spec.centre_y(iy) - p.mount_y;
      c->range[k] = static_cast<float>(std::hypot(x, y));
      // Inside the blind radius a cell is free whatever the rays: one bin will do.
      if (c->range[k] <= p.blind_radius) {
        c->first[k] = c->last[k] = 0;
        continue;
      }
      span_of(x, y, 0.5 * spec.resolution, 0.5 * spec.resolution, p.free_space_bins, c->first[k],
              c->last[k]);
      c->levels = std::max(
          c->levels, static_cast<int>(std::bit_width(unsigned(c->last[k] - c->first[k]) + 1u)));
    }
  add_blocks(*c, spec, p);
  return c;
}

// One level of the reach table from the one below: the maximum of two runs of w bins.
[[gnu::always_inline]] inline void next_level_body(const float* __restrict prev, std::size_t w,
                                                   std::size_t len, float* __restrict out) {
  for (std::size_t b = 0; b < len; ++b) out[b] = std::max(prev[b], prev[b + w]);
}
TENTACLES_AVX512_CLONE("avx512f", void, next_level,
                       (const float* __restrict prev, std::size_t w, std::size_t len,
                        float* __restrict out),
                       (prev, w, len, out))

// The farthest ray over any run of bins in O(1): level j holds the maximum of 2^j bins from
// each bin on (a sparse table), over two turns so that a run may cross bearing 0; the levels lie
// end to end in one array, so that the cell pass gathers from it. The array is kept per thread
// from frame to frame.
class ReachTable {
 public:
  ReachTable(const std::vector<float>& reach, int levels) {
    thread_local std::vector<float> storage;
    const std::size_t n = 2 * reach.size();
    std::size_t size = n, count = 1;
    for (std::size_t w = 1; static_cast<int>(count) < levels && 2 * w <= n; w *= 2, ++count)
      size += n - 2 * w + 1;
    storage.resize(size);
    std::copy(reach.begin(), reach.end(), storage.begin());
    std::copy(reach.begin(), reach.end(), storage.begin() + reach.size());
    offset_.fill(0);
    for (std::size_t w = 1, j = 1; j < count; w *= 2, ++j) {
      offset_[j] = offset_[j - 1] + static_cast<std::uint32_t>(n - w + 1);
      next_level(&storage[offset_[j - 1]], w, n - 2 * w + 1, &storage[offset_[j]]);
    }
    max_ = storage.data();
  }
  const float* data() const { return max_; }
  const std::uint32_t* offsets() const { return offset_.data(); }

 private:
  const float* max_;
  std::array<std::uint32_t, 16> offset_;  // one vector register of them (2^15 bins at most)
};

// Free where a ray of the bins [first, last] passes the cell's centre, or inside the blind
// radius (free is 0, so the cell is cleared).
// The farthest ray of the bins [first, last], from the reach table's two overlapping runs.
float max_over(const float* table, const std::uint32_t* offset, unsigned first, unsigned last) {
  const int j = std::bit_width(last - first + 1) - 1;
  const float* l = table + offset[j];
  return std::max(l[first], l[last + 1 - (1u << j)]);
}

void free_cells_scalar(std::size_t n, const float* range, const std::uint16_t* first,
                       const std::uint16_t* last, const float* table, const std::uint32_t* offset,
                       float blind, Cell* out) {
  for (std::size_t k = 0; k < n; ++k) {
    const float far = max_over(table, offset, first[k], last[k]);
    if (range[k] <= blind || range[k] < far) out[k] = Cell::free;
  }
}

// The same, 16 cells at a time: the level from the leading zeros, the two maxima gathered.
__attribute__((target("avx512f,avx512cd"))) void free_cells_avx512(
    std::size_t n, const float* range, const std::uint16_t* first, const std::uint16_t* last,
    const float* table, const std::uint32_t* offset, float blind, Cell* out,
    const std::uint16_t* block_first, const std::uint16_t* block_last, const float* block_near) {
  static_assert(static_cast<int>(Cell::free) == 0);
  const __m512i one = _mm512_set1_epi32(1), top = _mm512_set1_epi32(31);
  const __m512 vblind = _mm512_set1_ps(blind);
  const __m512i offsets = _mm512_loadu_si512(offset);  // 16 levels: to 2^15 bins
  std::size_t k = 0;
  for (; k + 16 <= n; k += 16) {
    // No ray of the block's bins passes its nearest cell: none of its cells is free.
    const std::size_t b = k / 16;
    if (max_over(table, offset, block_first[b], block_last[b]) <= block_near[b]) continue;
    const __m512i f = _mm512_cvtepu16_epi32(_mm256_loadu_si256((const __m256i*)(first + k)));
    const __m512i l = _mm512_cvtepu16_epi32(_mm256_loadu_si256((const __m256i*)(last + k)));
    const __m512i len = _mm512_add_epi32(_mm512_sub_epi32(l, f), one);
    const __m512i j = _mm512_sub_epi32(top, _mm512_lzcnt_epi32(len));
    const __m512i off = _mm512_permutexvar_epi32(j, offsets);
    const __m512i i0 = _mm512_add_epi32(off, f);
    const __m512i i1 = _mm512_sub_epi32(_mm512_add_epi32(_mm512_add_epi32(off, l), one),
                                        _mm512_sllv_epi32(one, j));
    const __m512 far =
        _mm512_max_ps(_mm512_i32gather_ps(i0, table, 4), _mm512_i32gather_ps(i1, table, 4));
    const __m512 r = _mm512_loadu_ps(range + k);
    const __mmask16 free =
        _mm512_cmp_ps_mask(r, vblind, _CMP_LE_OQ) | _mm512_cmp_ps_mask(r, far, _CMP_LT_OQ);
    _mm512_mask_cvtepi32_storeu_epi8(out + k, free, _mm512_setzero_si512());
  }
  free_cells_scalar(n - k, range + k, first + k, last + k, table, offset, blind, out + k);
}

// Cells [k0, k1) of the grid, k0 a multiple of 16.
void free_cells(const CloudCells& c, const ReachTable& t, float blind, std::size_t k0,
                std::size_t k1, Cell* out) {
  if (simd_at_least(SimdLevel::avx512))
    free_cells_avx512(k1 - k0, &c.range[k0], &c.first[k0], &c.last[k0], t.data(), t.offsets(),
                      blind, out + k0, &c.block_first[k0 / 16], &c.block_last[k0 / 16],
                      &c.block_near[k0 / 16]);
  else
    free_cells_scalar(k1 - k0, &c.range[k0], &c.first[k0], &c.last[k0], t.data(), t.offsets(),
                      blind, out + k0);
}

std::shared_ptr<const CloudCells> cells_for(const GridSpec& spec, const CloudParams& p) {
  static std::mutex mutex;
  static std::vector<std::shared_ptr<const CloudCells>> cache;  // most recent last
  std::lock_guard lock(mutex);
  for (auto it = cache.begin(); it != cache.end(); ++it)
    if ((*it)->same(spec, p)) {
      std::rotate(it, it + 1, cache.end());
      return cache.back();
    }
  if (cache.size() == 4) cache.erase(cache.begin());
  cache.push_back(make_cells(spec, p));
  return cache.back();
}

// The cell of a point given in the sensor frame (mount at mx, my) as its index in the grid, or −1
// outside the grid (also for NaN). Branch-free, so that a loop over points vectorises.
std::int32_t cell_index(const GridSpec& s, double mx, double my, double x, double y) {
  const double fx = std::floor((x + mx - s.origin_x) / s.resolution);
  const double fy = std::floor((y + my - s.origin_y) / s.resolution);
  const bool inside = (fx >= 0) & (fy >= 0) & (fx < s.nx) & (fy < s.ny);
  return inside ? static_cast<std::int32_t>(inside ? fy : 0.0) * s.nx +
                      static_cast<std::int32_t>(inside ? fx : 0.0)
                : -1;
}

// The same as a cell's column and row, or false outside the grid.
bool cell_of(const GridSpec& spec, const CloudParams& p, double x, double y, int& ix, int& iy) {
  const std::int32_t k = cell_index(spec, p.mount_x, p.mount_y, x, y);
  if (k < 0) return false;
  ix = k % spec.nx;
  iy = k / spec.nx;
  return true;
}

// A return that casts a ray: ground, low returns and obstacles, not the ego car nor what passes
// overhead.
bool casts_ray(PointClass c) {
  return (c == PointClass::ground) | (c == PointClass::low) | (c == PointClass::obstacle);
}

// Each point's grid cell, or −1 outside the grid and for a return that casts no ray: a pass
// that vectorises (the grid's geometry copied, so that the stores cannot alias it).
[[gnu::always_inline]] inline void ray_end_cells_body(
    const float* __restrict x, const float* __restrict y, const PointClass* __restrict label,
    std::size_t n, double mx, double my, const GridSpec& spec, std::int32_t* __restrict cell) {
  const GridSpec s = spec;
  for (std::size_t i = 0; i < n; ++i)
    cell[i] = casts_ray(label[i]) ? cell_index(s, mx, my, x[i], y[i]) : -1;
}
TENTACLES_AVX512_CLONE("avx512f", void, ray_end_cells,
                       (const float* __restrict x, const float* __restrict y,
                        const PointClass* __restrict label, std::size_t n, double mx, double my,
                        const GridSpec& spec, std::int32_t* __restrict cell),
                       (x, y, label, n, mx, my, spec, cell))

// The end cells of the rays: obstacles occupy theirs, ground returns free theirs, unless an
// obstacle return shares the cell. Nothing is occupied before, so one branch-free store a point
// gives that in any order.
void mark_returns(const PointCloud& cloud, const GroundSegmentation& seg, const CloudParams& p,
                  OccupancyGrid& grid) {
  const std::size_t n = cloud.x.size();
  thread_local std::vector<std::int32_t> cell;
  cell.resize(n);
  ray_end_cells(cloud.x.data(), cloud.y.data(), seg.label.data(), n, p.mount_x, p.mount_y,
                grid.spec, cell.data());
  Cell spare{};  // where the points outside the grid write
  Cell* cells = grid.cells.data();
  for (std::size_t i = 0; i < n; ++i) {
    Cell& c = cell[i] >= 0 ? cells[cell[i]] : spare;
    c = seg.label[i] == PointClass::obstacle || c == Cell::occupied ? Cell::occupied : Cell::free;
  }
}

// The farthest ray of each azimuth bin. Two accumulators, even and odd points, so that
// neighbouring returns in one bin do not wait on each other's store.
void ray_reach(const GroundSegmentation& seg, int bins, std::vector<float>& reach) {
  const std::size_t n = seg.label.size();
  thread_local std::vector<float> odd;
  reach.assign(bins + 1, 0.0f);  // bins + 1: the spare one, for returns that cast no ray
  odd.assign(bins + 1, 0.0f);
  const float per_bin = static_cast<float>(bins / (2.0 * std::numbers::pi));
  auto bin = [&](std::size_t i) {
    const int b = std::min(static_cast<int>(seg.bearing[i] * per_bin), bins - 1);
    return casts_ray(seg.label[i]) ? b : bins;
  };
  std::size_t i = 0;
  for (; i + 1 < n; i += 2) {
    const int b0 = bin(i), b1 = bin(i + 1);
    reach[b0] = std::max(reach[b0], seg.range[i]);
    odd[b1] = std::max(odd[b1], seg.range[i + 1]);
  }
  if (i < n) reach[bin(i)] = std::max(reach[bin(i)], seg.range[i]);
  for (int b = 0; b < bins; ++b) reach[b] = std::max(reach[b], odd[b]);
  reach.resize(bins);
}

}  // namespace

OccupancyGrid cloud_to_grid(const PointCloud& cloud, const GridSpec& spec, const CloudParams& p) {
  thread_local GroundSegmentation seg;  // kept from frame to frame
  segment_ground(cloud, p, seg);
  const std::shared_ptr<const CloudCells> cells = cells_for(spec, p);
  // A cell is free when a ray of a bin it spans passes its centre's range.
  thread_local std::vector<float> reach;
  ray_reach(seg, p.free_space_bins, reach);
  OccupancyGrid grid(spec, p.unobserved_free ? Cell::free : Cell::unknown);
  const float blind = static_cast<float>(p.blind_radius);
  const CloudCells& c = *cells;
  const ReachTable table(reach, c.levels);
  const std::size_t n = spec.cell_count(), half = n / 32 * 16;
  // Two halves on two threads, where the grid is large enough to pay for the second.
#pragma omp parallel for num_threads(2) if (n > 100000)
  for (int h = 0; h < 2; ++h) {
    const std::size_t k0 = h == 0 ? 0 : half, k1 = h == 0 ? half : n;
    free_cells(c, table, blind, k0, k1, grid.cells.data());
  }
  mark_returns(cloud, seg, p, grid);
  return grid;
}

OccupancyGrid cloud_to_grid_reference(const PointCloud& cloud, const GridSpec& spec,
                                      const CloudParams& p) {
  const GroundSegmentation seg = segment_ground(cloud, p);
  OccupancyGrid grid(spec, p.unobserved_free ? Cell::free : Cell::unknown);
  std::vector<std::uint8_t> crossed(spec.cell_count(), 0);
  const double step = 0.0625 * spec.resolution;
  // No ray needs to march farther than the grid's farthest corner from the sensor.
  const double x1 = spec.origin_x + spec.nx * spec.resolution - p.mount_x,
               x0 = spec.origin_x - p.mount_x;
  const double y1 = spec.origin_y + spec.ny * spec.resolution - p.mount_y,
               y0 = spec.origin_y - p.mount_y;
  const double reach =
      std::max({std::hypot(x0, y0), std::hypot(x0, y1), std::hypot(x1, y0), std::hypot(x1, y1)}) +
      step;
  for (std::size_t i = 0; i < cloud.x.size(); ++i) {
    if (!casts_ray(seg.label[i])) continue;
    // Free along the ray, up to the cell before its end.
    const double dx = cloud.x[i], dy = cloud.y[i];
    const double len = std::hypot(dx, dy);
    const int steps = static_cast<int>(std::min(len, reach) / step);
    int ex = 0, ey = 0;
    const bool end_in = cell_of(spec, p, dx, dy, ex, ey);
    for (int k = 0; k < steps; ++k) {
      const double t = k * step / len;
      int ix, iy;
      if (!cell_of(spec, p, t * dx, t * dy, ix, iy)) continue;
      if (end_in && ix == ex && iy == ey) break;
      crossed[static_cast<std::size_t>(iy) * spec.nx + ix] = 1;
    }
  }
  for (int iy = 0; iy < spec.ny; ++iy)
    for (int ix = 0; ix < spec.nx; ++ix) {
      const bool blind = std::hypot(spec.centre_x(ix) - p.mount_x, spec.centre_y(iy) - p.mount_y) <=
                         p.blind_radius;
      if (crossed[static_cast<std::size_t>(iy) * spec.nx + ix] || blind)
        grid.at(ix, iy) = Cell::free;
    }
  mark_returns(cloud, seg, p, grid);
  return grid;
}

}  // namespace tentacles
