// The zones ground model, after Patchwork (Lim, Oh, Myung, RA-L 2021) and Patchwork++ (Lee, Lim,
// Myung, RA-L 2022): the plane around the sensor is cut into concentric zones of rings and
// sectors (their zone model), each region gets a ground plane fitted by principal components to
// its lowest returns and then to those near the plane, and a plane is kept only when it is upright
// enough, and, in the four rings nearest the car, low enough or flat enough. Patchwork sorts each
// region's points to find its seeds; here the seeds come from the lowest return of each fine
// (sector, bin) cell of the local model, so the fits see a few thousand candidates, not every
// return, and every return is measured once against its region's plane.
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

// Every point's region and fine cell; the near field gets region -1 and the spare cell past the
// end. Returns beyond the last zone share its last ring. The zone's constants are picked by
// selects in sequence, not looked up, so that the loop vectorises.
[[gnu::always_inline]] inline void zone_cells_body(const float* __restrict range,
                                                   const float* __restrict bearing, std::size_t n,
                                                   const Zones& zs, std::int32_t* __restrict region,
                                                   std::int32_t* __restrict cell) {
  const float b0 = zs.bound[0], b1 = zs.bound[1], b2 = zs.bound[2], b3 = zs.bound[3];
  const std::array<float, 4> metre = zs.per_metre, radian = zs.per_radian;
  const std::array<int, 4> first = zs.first_region, first_cell = zs.first_cell, deep = zs.deep,
                           wide = zs.wide;
  const int spare = zs.cells;
  for (std::size_t i = 0; i < n; ++i) {
    const float r = range[i], theta = bearing[i];
    const bool z1 = r >= b1, z2 = r >= b2, z3 = r >= b3;
    float lo = b0, m = metre[0], rad = radian[0];
    int rings = kRings[0], sectors = kSectors[0], start = first[0], cstart = first_cell[0],
        dp = deep[0], wd = wide[0];
    lo = z1 ? b1 : lo, m = z1 ? metre[1] : m, rad = z1 ? radian[1] : rad;
    rings = z1 ? kRings[1] : rings, sectors = z1 ? kSectors[1] : sectors;
    start = z1 ? first[1] : start, cstart = z1 ? first_cell[1] : cstart;
    dp = z1 ? deep[1] : dp, wd = z1 ? wide[1] : wd;
    lo = z2 ? b2 : lo, m = z2 ? metre[2] : m, rad = z2 ? radian[2] : rad;
    rings = z2 ? kRings[2] : rings, sectors = z2 ? kSectors[2] : sectors;
    start = z2 ? first[2] : start, cstart = z2 ? first_cell[2] : cstart;
    dp = z2 ? deep[2] : dp, wd = z2 ? wide[2] : wd;
    lo = z3 ? b3 : lo, m = z3 ? metre[3] : m, rad = z3 ? radian[3] : rad;
    rings = z3 ? kRings[3] : rings, sectors = z3 ? kSectors[3] : sectors;
    start = z3 ? first[3] : start, cstart = z3 ? first_cell[3] : cstart;
    dp = z3 ? deep[3] : dp, wd = z3 ? wide[3] : wd;
    // In rings and in sectors; clamped before the conversion, which is undefined for a return
    // beyond any scanner's range (a fuzzer's 1e38 m).
    const float u = std::min((r - lo) * m, float(rings)), v = theta * rad;
    const int ring = std::min(static_cast<int>(u), rings - 1);
    const int sector = std::min(static_cast<int>(v), sectors - 1);
    const int across = std::min(static_cast<int>((u - float(ring)) * float(dp)), dp - 1);
    const int along = std::min(static_cast<int>((v - float(sector)) * float(wd)), wd - 1);
    const int k = ring * sectors + sector;
    const bool near = r < b0;
    region[i] = near ? -1 : start + k;
    cell[i] = near ? spare : cstart + (k * dp + across) * wd + along;
  }
}
TENTACLES_AVX512_CLONE("avx512f", void, zone_cells,
                       (const float* __restrict range, const float* __restrict bearing,
                        std::size_t n, const Zones& zs, std::int32_t* __restrict region,
                        std::int32_t* __restrict cell),
                       (range, bearing, n, zs, region, cell))

// Each point's height above its region's ground z = a x + b y + c, and its class (class_of): the
// near field goes to the spare region as ego, and a region without a plane gives no ground. Such a
// region holds exactly the flat ground (0, 0, flat), which no kept plane does (zone_segment sees to
// it), so that three lookups per point tell both: each costs a gather, the pass's largest cost.
struct RegionGround {
  const float *a, *b, *c;
  float flat;  // -sensor_height
  std::int32_t spare;
  float ground_below, min_height, max_height;
};
[[gnu::always_inline]] inline void zone_classes_body(
    const float* __restrict x, const float* __restrict y, const float* __restrict z,
    const std::int32_t* __restrict region, const RegionGround& rg, std::size_t n,
    float* __restrict height, PointClass* __restrict label) {
  // Copies: the stores cannot alias them.
  const float *a = rg.a, *b = rg.b, *c = rg.c;
  const float flat = rg.flat;
  const std::int32_t spare = rg.spare;
  const float ground_below = rg.ground_below, min_height = rg.min_height,
              max_height = rg.max_height;
  for (std::size_t i = 0; i < n; ++i) {
    const bool near = region[i] < 0;
    const std::int32_t k = near ? spare : region[i];
    const float ak = a[k], bk = b[k], ck = c[k];
    const float h = z[i] - (ak * x[i] + bk * y[i] + ck);
    const bool ego = near | (label[i] == PointClass::ego);
    const bool has_plane = (ak != 0.0f) | (bk != 0.0f) | (ck != flat);
    height[i] = h;
    label[i] = class_of(h, ground_below, min_height, max_height, ego, has_plane);
  }
}
TENTACLES_AVX512_CLONE("avx512f", void, zone_classes,
                       (const float* __restrict x, const float* __restrict y,
                        const float* __restrict z, const std::int32_t* __restrict region,
                        const RegionGround& rg, std::size_t n, float* __restrict height,
                        PointClass* __restrict label),
                       (x, y, z, region, rg, n, height, label))

// A region's candidates: the lowest return of each of its fine cells, as offsets from the first.
// Padded with unused candidates (valid 0) to whole blocks of four, which the fits take at once.
struct Candidates {
  std::vector<float> x, y, z, valid;  // valid: 1, or 0 in the padding
  mutable std::vector<float> lowest;  // scratch: heights, partly sorted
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

// Which candidates a fit takes: the seeds, below a height, or those within `band` of a plane
// (or anywhere below it).
struct Membership {
  bool seeds{true};
  float below{0};
  float nx{0}, ny{0}, nz{1}, mx{0}, my{0}, mz{0}, band{0};
};

// The principal-component plane of the candidates `m` takes; false for fewer than three. Four
// candidates at a time, in GCC's vector extension: the same operations in the same order at every
// SIMD level, and no branch per candidate (whose outcome would be a coin toss).
bool fit_plane(const Candidates& cs, const Membership& m, Plane& out) {
  using Block = float __attribute__((vector_size(16)));
  using Mask = std::int32_t __attribute__((vector_size(16)));
  Block s[10] = {};
  for (std::size_t j = 0; j < cs.padded; j += kBlock) {
    Block x, y, z, valid;
    std::memcpy(&x, &cs.x[j], sizeof x);
    std::memcpy(&y, &cs.y[j], sizeof y);
    std::memcpy(&z, &cs.z[j], sizeof z);
    std::memcpy(&valid, &cs.valid[j], sizeof valid);
    const Mask in =
        m.seeds ? z < m.below : m.nx * (x - m.mx) + m.ny * (y - m.my) + m.nz * (z - m.mz) < m.band;
    const Block w = reinterpret_cast<Block>(reinterpret_cast<Mask>(valid) & in);  // 1 or 0
    s[0] += w;
    s[1] += w * x, s[2] += w * y, s[3] += w * z;
    s[4] += w * x * x, s[5] += w * x * y, s[6] += w * x * z;
    s[7] += w * y * y, s[8] += w * y * z, s[9] += w * z * z;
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
bool region_plane(const Candidates& cs, int zone, int ring, const CloudParams& p, Plane& plane) {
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
  Membership m;
  m.below = static_cast<float>(lowest / double(k) + p.zone_seed_margin);
  if (!fit_plane(cs, m, plane)) return false;
  m.seeds = false;
  m.band = static_cast<float>(p.zone_plane_distance);
  for (int f = 1; f < kFits; ++f) {
    m.nx = float(plane.nx), m.ny = float(plane.ny), m.nz = float(plane.nz);
    m.mx = float(plane.mx), m.my = float(plane.my), m.mz = float(plane.mz);
    if (!fit_plane(cs, m, plane)) return false;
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

// A region's candidates from its `count` fine cells.
void region_candidates(const PointCloud& c, const std::uint64_t* lowest, int count,
                       Candidates& cs) {
  const std::size_t room = (static_cast<std::size_t>(count) / kBlock + 1) * kBlock;
  if (cs.x.size() < room) cs.x.resize(room), cs.y.resize(room), cs.z.resize(room);
  if (cs.valid.size() < room) cs.valid.resize(room);
  std::size_t n = 0;
  for (int k = 0; k < count; ++k) {
    if (lowest[k] == kEmpty) continue;
    const std::size_t i = lowest[k] & 0xffffffffu;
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

}  // namespace

void zone_segment(const PointCloud& c, const CloudParams& p, GroundSegmentation& g) {
  const std::size_t n = c.x.size();
  const Zones zs(p);
  thread_local std::vector<std::int32_t> region, cell;
  thread_local std::vector<std::uint64_t> lowest;
  thread_local Candidates cs;
  region.resize(n);
  cell.resize(n);
  zone_cells(g.range.data(), g.bearing.data(), n, zs, region.data(), cell.data());
  lowest_returns(c, g, cell, zs.cells, lowest);
  // Per region z = a x + b y + c, the flat ground where no plane is kept; one spare region past
  // the end serves the near field.
  std::vector<float> a(zs.regions + 1, 0.0f), b(zs.regions + 1, 0.0f),
      off(zs.regions + 1, static_cast<float>(-p.sensor_height));
  for (int k = 0; k < zs.regions; ++k) {
    const int z = zs.zone_of(k), in_zone = k - zs.first_region[z];
    region_candidates(c, &lowest[zs.first_cell[z] + in_zone * zs.cells_of(z)], zs.cells_of(z), cs);
    Plane pl;
    const int ring = zs.first_ring[z] + in_zone / kSectors[z];
    if (!region_plane(cs, z, ring, p, pl)) continue;
    const double mx = pl.mx + cs.x0, my = pl.my + cs.y0, mz = pl.mz + cs.z0;
    a[k] = static_cast<float>(-pl.nx / pl.nz);
    b[k] = static_cast<float>(-pl.ny / pl.nz);
    off[k] = static_cast<float>((pl.nx * mx + pl.ny * my + pl.nz * mz) / pl.nz);
    // A kept plane that came out exactly the flat ground would read as none: tilt it by the
    // least normal float, which moves no height by anything a float can hold.
    if (a[k] == 0.0f && b[k] == 0.0f && off[k] == off.back())
      b[k] = std::numeric_limits<float>::min();
  }
  const RegionGround rg{a.data(),
                        b.data(),
                        off.data(),
                        off.back(),
                        zs.regions,
                        static_cast<float>(std::min(p.zone_plane_distance, p.obstacle_min_height)),
                        static_cast<float>(p.obstacle_min_height),
                        static_cast<float>(p.obstacle_max_height)};
  zone_classes(c.x.data(), c.y.data(), c.z.data(), region.data(), rg, n, g.height.data(),
               g.label.data());
}

}  // namespace tentacles
