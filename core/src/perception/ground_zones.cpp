// The zones ground model, after Patchwork (Lim, Oh, Myung, RA-L 2021) and Patchwork++ (Lee, Lim,
// Myung, RA-L 2022): the plane around the sensor is cut into concentric zones of rings and
// sectors (their zone model), each region gets a ground plane fitted by principal components to
// its lowest returns and then to those near the plane, and a plane is kept only when it is upright
// enough, and, in the four rings nearest the car, low enough or flat enough. Patchwork sorts each
// region's points to find its seeds; here the candidates are the lowest return of each fine cell
// (about 1° × 0.5 m, inside its region), so the fits see a few thousand, not every return; and
// every return is measured from its region's plane at its cell's centre, one table lookup each.
#include "ground_zones.hpp"

#include <Eigen/Core>
#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <numbers>
#include <vector>

#include "tentacles/base/simd.hpp"

namespace tentacles {
namespace {

// Patchwork's concentric zone model and its tests, as its KITTI configuration sets them.
constexpr std::array<int, 4> kRings{2, 4, 4, 4};
constexpr std::array<int, 4> kSectors{16, 32, 54, 32};
constexpr std::array<double, 4> kElevation{0.523, 0.746, 0.879, 1.125};     // [m] rings 0-3
constexpr std::array<double, 4> kFlatness{0.0005, 0.000725, 0.001, 0.001};  // [m²]
constexpr double kUpright = 0.707;         // least z component of a ground plane's normal (45°)
constexpr std::size_t kLowest = 20;        // the lowest candidates whose mean places the seeds
constexpr std::size_t kMinCandidates = 5;  // fewer: the region has no plane
constexpr int kFits = 3;                   // Patchwork's num_iter

// The zones' radii, from the nearest to the farthest (Patchwork's: the first zone ends an eighth
// of the way, the second a quarter, the third half), where each zone's regions start, and the
// fine cells of its regions: about ground_bin deep and 360°/ground_sectors wide, each offering its
// lowest return as a candidate for its region's plane.
struct Zones {
  std::array<float, 5> bound;
  std::array<float, 4> per_metre, per_radian;  // rings per metre, sectors per radian
  std::array<int, 4> first_region, first_ring, first_cell;
  std::array<int, 4> deep, wide;  // fine cells of a region, along its radius and across
  int regions{0}, cells{0};
  explicit Zones(const CloudParams& p) {
    const double a = p.zone_min_range, b = p.zone_max_range;
    bound = {float(a), float((7 * a + b) / 8), float((3 * a + b) / 4), float((a + b) / 2),
             float(b)};
    for (int z = 0, ring = 0; z < 4; ++z) {
      const double width = (double(bound[z + 1]) - bound[z]) / kRings[z];
      per_metre[z] = float(1.0 / width);
      per_radian[z] = float(kSectors[z] / (2.0 * std::numbers::pi));
      deep[z] = std::max(1, static_cast<int>(std::lround(width / p.ground_bin)));
      wide[z] = std::max(1, static_cast<int>(std::lround(double(p.ground_sectors) / kSectors[z])));
      first_region[z] = regions;
      first_ring[z] = ring;
      first_cell[z] = cells;
      regions += kRings[z] * kSectors[z];
      cells += kRings[z] * kSectors[z] * deep[z] * wide[z];
      ring += kRings[z];
    }
  }
  int zone_of(int region) const {
    return (region >= first_region[1]) + (region >= first_region[2]) + (region >= first_region[3]);
  }
  int cells_of(int z) const { return deep[z] * wide[z]; }
};

// Every point's fine cell (its region's cells lie together); the near field gets the spare cell
// past the end. Returns beyond the last zone share its last ring. The zone's constants are picked
// by selects in sequence, not looked up, so that the loop vectorises.
[[gnu::always_inline]] inline void zone_cells_body(const float* __restrict range,
                                                   const float* __restrict bearing, std::size_t n,
                                                   const Zones& zs, std::int32_t* __restrict cell) {
  const float b0 = zs.bound[0], b1 = zs.bound[1], b2 = zs.bound[2], b3 = zs.bound[3];
  const std::array<float, 4> metre = zs.per_metre, radian = zs.per_radian;
  const std::array<int, 4> first_cell = zs.first_cell, deep = zs.deep, wide = zs.wide;
  const int spare = zs.cells;
  for (std::size_t i = 0; i < n; ++i) {
    const float r = range[i], theta = bearing[i];
    const bool z1 = r >= b1, z2 = r >= b2, z3 = r >= b3;
    float lo = b0, m = metre[0], rad = radian[0];
    int rings = kRings[0], sectors = kSectors[0], cstart = first_cell[0], dp = deep[0],
        wd = wide[0];
    lo = z1 ? b1 : lo, m = z1 ? metre[1] : m, rad = z1 ? radian[1] : rad;
    rings = z1 ? kRings[1] : rings, sectors = z1 ? kSectors[1] : sectors;
    cstart = z1 ? first_cell[1] : cstart;
    dp = z1 ? deep[1] : dp, wd = z1 ? wide[1] : wd;
    lo = z2 ? b2 : lo, m = z2 ? metre[2] : m, rad = z2 ? radian[2] : rad;
    rings = z2 ? kRings[2] : rings, sectors = z2 ? kSectors[2] : sectors;
    cstart = z2 ? first_cell[2] : cstart;
    dp = z2 ? deep[2] : dp, wd = z2 ? wide[2] : wd;
    lo = z3 ? b3 : lo, m = z3 ? metre[3] : m, rad = z3 ? radian[3] : rad;
    rings = z3 ? kRings[3] : rings, sectors = z3 ? kSectors[3] : sectors;
    cstart = z3 ? first_cell[3] : cstart;
    dp = z3 ? deep[3] : dp, wd = z3 ? wide[3] : wd;
    // In rings and in sectors; clamped before the conversion, which is undefined for a return
    // beyond any scanner's range (a fuzzer's 1e38 m).
    const float u = std::min((r - lo) * m, float(rings)), v = theta * rad;
    const int ring = std::min(static_cast<int>(u), rings - 1);
    const int sector = std::min(static_cast<int>(v), sectors - 1);
    const int across = std::min(static_cast<int>((u - float(ring)) * float(dp)), dp - 1);
    const int along = std::min(static_cast<int>((v - float(sector)) * float(wd)), wd - 1);
    const int k = ring * sectors + sector;
    cell[i] = r < b0 ? spare : cstart + (k * dp + across) * wd + along;
  }
}
TENTACLES_AVX512_CLONE("avx512f", void, zone_cells,
                       (const float* __restrict range, const float* __restrict bearing,
                        std::size_t n, const Zones& zs, std::int32_t* __restrict cell),
                       (range, bearing, n, zs, cell))

// Each point's height above its fine cell's ground, and its class (class_of). The near field's
// spare cell is ego; a cell whose region kept no plane holds exactly the flat ground, which no
// kept plane's cell does (zone_segment sees to it), so one lookup per return tells both.
struct CellGround {
  const float* ground;
  float flat;  // -sensor_height
  std::int32_t spare;
  float ground_below, min_height, max_height;
};
[[gnu::always_inline]] inline void zone_classes_body(const float* __restrict z,
                                                     const std::int32_t* __restrict cell,
                                                     const CellGround& cg, std::size_t n,
                                                     float* __restrict height,
                                                     PointClass* __restrict label) {
  // Copies: the stores cannot alias them.
  const float* ground = cg.ground;
  const float flat = cg.flat, ground_below = cg.ground_below, min_height = cg.min_height,
              max_height = cg.max_height;
  const std::int32_t spare = cg.spare;
  for (std::size_t i = 0; i < n; ++i) {
    const std::int32_t k = cell[i];
    const float gz = ground[k], h = z[i] - gz;
    const bool ego = (k == spare) | (label[i] == PointClass::ego);
    height[i] = h;
    label[i] = class_of(h, ground_below, min_height, max_height, ego, gz != flat);
  }
}
TENTACLES_AVX512_CLONE("avx512f", void, zone_classes,
                       (const float* __restrict z, const std::int32_t* __restrict cell,
                        const CellGround& cg, std::size_t n, float* __restrict height,
                        PointClass* __restrict label),
                       (z, cell, cg, n, height, label))

// A region's candidates: the lowest return of each of its fine cells, as offsets from the first.
// Padded with unused candidates (valid 0) to whole blocks of four, which the fits take at once.
struct Candidates {
  std::vector<float> x, y, z, valid;  // valid: 1, or 0 in the padding
  std::vector<float> lowest;          // scratch: heights, partly sorted
  std::vector<float> weights, last;   // scratch: a fit's weights, and the last fit's
  std::size_t n{0}, padded{0};        // candidates, and with the padding
  double x0{0}, y0{0}, z0{0};
};
constexpr std::size_t kBlock = 4;

struct Plane {
  double nx{0}, ny{0}, nz{1}, mx{0}, my{0}, mz{0};  // unit normal (nz > 0) and a point on it
  double smallest{0};  // the covariance's least eigenvalue [m²]: how flat
};

// The unit eigenvector of a symmetric 3 × 3 matrix's least eigenvalue, by power iteration on its
// adjugate (whose greatest eigenvalue is the product of the other two), from `v`: a ground
// plane's least eigenvalue lies orders below the others, so a few steps converge, with no
// trigonometry (a closed-form solver costs more than the fit itself).
Eigen::Vector3d least_eigenvector(const Eigen::Matrix3d& c, Eigen::Vector3d v) {
  Eigen::Matrix3d adj;
  adj(0, 0) = c(1, 1) * c(2, 2) - c(1, 2) * c(1, 2);
  adj(0, 1) = adj(1, 0) = c(0, 2) * c(1, 2) - c(0, 1) * c(2, 2);
  adj(0, 2) = adj(2, 0) = c(0, 1) * c(1, 2) - c(0, 2) * c(1, 1);
  adj(1, 1) = c(0, 0) * c(2, 2) - c(0, 2) * c(0, 2);
  adj(1, 2) = adj(2, 1) = c(0, 1) * c(0, 2) - c(0, 0) * c(1, 2);
  adj(2, 2) = c(0, 0) * c(1, 1) - c(0, 1) * c(0, 1);
  for (int k = 0; k < 16; ++k) {
    const Eigen::Vector3d w = adj * v;
    const double norm = w.norm();
    if (!(norm > 0)) break;  // degenerate (collinear candidates): keep the last
    const Eigen::Vector3d next = w / norm;
    const bool settled = (next - v).squaredNorm() < 1e-14;
    v = next;
    if (settled) break;
  }
  return v;
}

using Block = float __attribute__((vector_size(16)));  // four candidates, GCC's vector extension
using BlockMask = std::int32_t __attribute__((vector_size(16)));

struct Blocks {  // a candidate block's coordinates and whether it is one (not padding)
  Block x, y, z, valid;
};
inline Blocks block(const Candidates& cs, std::size_t j) {
  Blocks b;
  std::memcpy(&b.x, &cs.x[j], sizeof b.x);
  std::memcpy(&b.y, &cs.y[j], sizeof b.y);
  std::memcpy(&b.z, &cs.z[j], sizeof b.z);
  std::memcpy(&b.valid, &cs.valid[j], sizeof b.valid);
  return b;
}
inline Block weight(const Block& valid, BlockMask in) {  // 1 or 0
  return reinterpret_cast<Block>(reinterpret_cast<BlockMask>(valid) & in);
}

// The weights (1 taken, 0 not) of the seeds, the candidates below `below`.
void seeds_below(const Candidates& cs, float below, std::vector<float>& w) {
  w.resize(cs.padded);
  for (std::size_t j = 0; j < cs.padded; j += kBlock) {
    const Blocks b = block(cs, j);
    const Block in = weight(b.valid, b.z < below);
    std::memcpy(&w[j], &in, sizeof in);
  }
}

// The weights of the candidates within `band` of the plane, or anywhere below it.
void near_plane(const Candidates& cs, const Plane& pl, float band, std::vector<float>& w) {
  w.resize(cs.padded);
  const float nx = float(pl.nx), ny = float(pl.ny), nz = float(pl.nz), mx = float(pl.mx),
              my = float(pl.my), mz = float(pl.mz);
  for (std::size_t j = 0; j < cs.padded; j += kBlock) {
    const Blocks b = block(cs, j);
    const Block in = weight(b.valid, nx * (b.x - mx) + ny * (b.y - my) + nz * (b.z - mz) < band);
    std::memcpy(&w[j], &in, sizeof in);
  }
}

// The principal-component plane of the candidates of weight 1; false for fewer than three. Four
// candidates at a time: the same operations in the same order at every SIMD level, and no branch
// per candidate (whose outcome would be a coin toss).
bool fit_plane(const Candidates& cs, const std::vector<float>& weights, Plane& out) {
  Block s[10] = {};
  for (std::size_t j = 0; j < cs.padded; j += kBlock) {
    const Blocks b = block(cs, j);
    Block w;
    std::memcpy(&w, &weights[j], sizeof w);
    s[0] += w;
    s[1] += w * b.x, s[2] += w * b.y, s[3] += w * b.z;
    s[4] += w * b.x * b.x, s[5] += w * b.x * b.y, s[6] += w * b.x * b.z;
    s[7] += w * b.y * b.y, s[8] += w * b.y * b.z, s[9] += w * b.z * b.z;
  }
  double sum[10] = {};
  for (int k = 0; k < 10; ++k)
    for (std::size_t l = 0; l < kBlock; ++l) sum[k] += s[k][l];
  const double n = sum[0];
  if (n < 3) return false;
  out.mx = sum[1] / n, out.my = sum[2] / n, out.mz = sum[3] / n;
  Eigen::Matrix3d cov;
  cov(0, 0) = sum[4] / n - out.mx * out.mx;
  cov(0, 1) = cov(1, 0) = sum[5] / n - out.mx * out.my;
  cov(0, 2) = cov(2, 0) = sum[6] / n - out.mx * out.mz;
  cov(1, 1) = sum[7] / n - out.my * out.my;
  cov(1, 2) = cov(2, 1) = sum[8] / n - out.my * out.mz;
  cov(2, 2) = sum[9] / n - out.mz * out.mz;
  Eigen::Vector3d normal = least_eigenvector(cov, Eigen::Vector3d(out.nx, out.ny, out.nz));
  if (normal.z() < 0) normal = -normal;
  out.nx = normal.x(), out.ny = normal.y(), out.nz = normal.z();
  out.smallest = normal.dot(cov * normal);
  return true;
}

// A region's ground plane from its candidates: seeds within seed_margin of the mean of its lowest
// few, then kFits fits, each to the candidates within plane_distance of the last; kept when the
// region's tests pass. `ring` counts from the car. The plane is in the candidates' offsets.
bool region_plane(Candidates& cs, int zone, int ring, const CloudParams& p, Plane& plane) {
  if (cs.n < kMinCandidates) return false;
  std::vector<float>& zs = cs.lowest;
  zs.clear();
  const double noise = -1.5 * p.sensor_height - cs.z0;  // the first zone's: far below the road
  for (std::size_t j = 0; j < cs.n; ++j)
    if (zone > 0 || cs.z[j] > noise) zs.push_back(cs.z[j]);
  if (zs.empty()) return false;
  const std::size_t k = std::min(kLowest, zs.size());
  if (k < zs.size()) std::nth_element(zs.begin(), zs.begin() + (k - 1), zs.end());
  double lowest = 0;
  for (std::size_t i = 0; i < k; ++i) lowest += zs[i];
  std::vector<float>&w = cs.weights, &last = cs.last;
  seeds_below(cs, static_cast<float>(lowest / double(k) + p.zone_seed_margin), w);
  if (!fit_plane(cs, w, plane)) return false;
  for (int f = 1; f < kFits; ++f) {
    last.swap(w);
    near_plane(cs, plane, static_cast<float>(p.zone_plane_distance), w);
    if (w == last) break;  // the same candidates: the same plane, this fit and every later one
    if (!fit_plane(cs, w, plane)) return false;
  }
  if (plane.nz < kUpright) return false;  // a wall, a car's side
  if (ring < 4 && plane.mz + cs.z0 > -p.sensor_height + kElevation[ring])
    return plane.smallest < kFlatness[ring];  // raised: kept only if flat (a ramp, a lawn)
  return true;
}

// A float's bits as an unsigned integer of the same order: lower floats, lower integers.
inline std::uint32_t ordered_bits(float v) {
  const auto b = std::bit_cast<std::uint32_t>(v);
  return b & 0x80000000u ? ~b : b | 0x80000000u;
}
constexpr std::uint64_t kEmpty = ~std::uint64_t{0};

// Each fine cell's lowest return as a key: its height bits over its index (so that the earliest
// of equal ones wins).
void lowest_returns(const PointCloud& c, const GroundSegmentation& g,
                    const std::vector<std::int32_t>& cell, int cells,
                    std::vector<std::uint64_t>& lowest) {
  // Empty on entry: region_candidates empties each cell as it reads it.
  if (lowest.size() != static_cast<std::size_t>(cells) + 1)
    lowest.assign(static_cast<std::size_t>(cells) + 1, kEmpty);
  auto take = [&](std::size_t i) {
    const std::uint64_t key = std::uint64_t{ordered_bits(c.z[i])} << 32 | i;
    const std::size_t k = g.label[i] == PointClass::ego ? std::size_t(cells) : std::size_t(cell[i]);
    lowest[k] = std::min(lowest[k], key);
  };
  // A scan's consecutive returns mostly share a cell, so each update waits on the last one's
  // store: four quarters of the scan, taken in turn, keep four such chains in flight. The
  // minimum is the same in any order.
  const std::size_t n = c.z.size(), q = n / 4;
  for (std::size_t i = 0; i < q; ++i) {
    take(i);
    take(i + q);
    take(i + 2 * q);
    take(i + 3 * q);
  }
  for (std::size_t i = 4 * q; i < n; ++i) take(i);
}

// A region's candidates from its `count` fine cells, which it leaves empty for the next frame.
void region_candidates(const PointCloud& c, std::uint64_t* lowest, int count, Candidates& cs) {
  const std::size_t room = (static_cast<std::size_t>(count) / kBlock + 1) * kBlock;
  if (cs.x.size() < room) cs.x.resize(room), cs.y.resize(room), cs.z.resize(room);
  if (cs.valid.size() < room) cs.valid.resize(room);
  std::size_t n = 0;
  for (int k = 0; k < count; ++k) {
    if (lowest[k] == kEmpty) continue;
    const std::size_t i = lowest[k] & 0xffffffffu;
    lowest[k] = kEmpty;
    if (n == 0) cs.x0 = c.x[i], cs.y0 = c.y[i], cs.z0 = c.z[i];
    cs.x[n] = static_cast<float>(c.x[i] - cs.x0);
    cs.y[n] = static_cast<float>(c.y[i] - cs.y0);
    cs.z[n] = static_cast<float>(c.z[i] - cs.z0);
    cs.valid[n] = 1.0f;
    ++n;
  }
  cs.n = n;
  cs.padded = (n + kBlock - 1) / kBlock * kBlock;
  for (std::size_t j = n; j < cs.padded; ++j) cs.x[j] = cs.y[j] = cs.z[j] = cs.valid[j] = 0.0f;
}

// A region's plane z = a x + b y + off at its cells' centres. A cell exactly at the flat ground
// would read as one without a plane: the next float up moves no height by anything that matters.
[[gnu::always_inline]] inline void plane_at_cells_body(const float* __restrict x,
                                                       const float* __restrict y, int count,
                                                       float a, float b, float off, float flat,
                                                       float* __restrict ground) {
  const float above = std::nextafter(flat, 0.0f);
  for (int j = 0; j < count; ++j) {
    const float gz = a * x[j] + b * y[j] + off;
    ground[j] = gz == flat ? above : gz;
  }
}
TENTACLES_AVX512_CLONE("avx512f", void, plane_at_cells,
                       (const float* __restrict x, const float* __restrict y, int count, float a,
                        float b, float off, float flat, float* __restrict ground),
                       (x, y, count, a, b, off, flat, ground))

// The centre of every fine cell in the sensor frame, kept per thread for the zones' geometry
// (trigonometry per cell would cost more than the frame's fits).
struct CellCentres {
  std::array<double, 4> geometry{-1, -1, -1, -1};  // zone_min_range, zone_max_range, bin, sectors
  std::vector<float> x, y;
};
const CellCentres& cell_centres(const Zones& zs, const CloudParams& p) {
  thread_local CellCentres c;
  const std::array<double, 4> geometry{p.zone_min_range, p.zone_max_range, p.ground_bin,
                                       double(p.ground_sectors)};
  if (c.geometry == geometry) return c;
  c.geometry = geometry;
  c.x.assign(static_cast<std::size_t>(zs.cells) + 1, 0.0f);
  c.y.assign(static_cast<std::size_t>(zs.cells) + 1, 0.0f);
  for (int z = 0; z < 4; ++z)
    for (int k = 0; k < kRings[z] * kSectors[z]; ++k)
      for (int j = 0; j < zs.cells_of(z); ++j) {
        const double ring = k / kSectors[z] + (j / zs.wide[z] + 0.5) / zs.deep[z];
        const double sector = k % kSectors[z] + (j % zs.wide[z] + 0.5) / zs.wide[z];
        const double r = zs.bound[z] + ring / zs.per_metre[z], t = sector / zs.per_radian[z];
        const std::size_t i = static_cast<std::size_t>(zs.first_cell[z] + k * zs.cells_of(z) + j);
        c.x[i] = static_cast<float>(r * std::cos(t));
        c.y[i] = static_cast<float>(r * std::sin(t));
      }
  return c;
}

}  // namespace

void zone_segment(const PointCloud& c, const CloudParams& p, GroundSegmentation& g) {
  const std::size_t n = c.x.size();
  const Zones zs(p);
  thread_local std::vector<std::int32_t> cell;
  thread_local std::vector<std::uint64_t> lowest;
  thread_local Candidates cs;
  thread_local std::vector<float> ground;
  cell.resize(n);
  zone_cells(g.range.data(), g.bearing.data(), n, zs, cell.data());
  lowest_returns(c, g, cell, zs.cells, lowest);
  const CellCentres& centre = cell_centres(zs, p);
  // Each cell's ground from its region's plane, at the cell's centre; the flat ground where no
  // plane is kept, and in the spare cell of the near field.
  const float flat = static_cast<float>(-p.sensor_height);
  ground.resize(static_cast<std::size_t>(zs.cells) + 1);
  ground[zs.cells] = flat;
  lowest[zs.cells] = kEmpty;
  for (int k = 0; k < zs.regions; ++k) {
    const int z = zs.zone_of(k),
              first = zs.first_cell[z] + (k - zs.first_region[z]) * zs.cells_of(z);
    region_candidates(c, &lowest[first], zs.cells_of(z), cs);
    Plane pl;
    const int ring = zs.first_ring[z] + (k - zs.first_region[z]) / kSectors[z];
    if (!region_plane(cs, z, ring, p, pl)) {
      std::fill_n(ground.begin() + first, zs.cells_of(z), flat);
      continue;
    }
    const auto a = static_cast<float>(-pl.nx / pl.nz), b = static_cast<float>(-pl.ny / pl.nz);
    const auto off = static_cast<float>(
        (pl.nx * (pl.mx + cs.x0) + pl.ny * (pl.my + cs.y0) + pl.nz * (pl.mz + cs.z0)) / pl.nz);
    plane_at_cells(centre.x.data() + first, centre.y.data() + first, zs.cells_of(z), a, b, off,
                   flat, ground.data() + first);
  }
  const CellGround cg{ground.data(),
                      flat,
                      zs.cells,
                      static_cast<float>(std::min(p.zone_plane_distance, p.obstacle_min_height)),
                      static_cast<float>(p.obstacle_min_height),
                      static_cast<float>(p.obstacle_max_height)};
  zone_classes(c.z.data(), cell.data(), cg, n, g.height.data(), g.label.data());
}

}  // namespace tentacles
