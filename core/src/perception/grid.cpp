#include "tentacles/perception/grid.hpp"

#include <immintrin.h>

#include <algorithm>

#include "tentacles/base/error.hpp"
#include "tentacles/base/simd.hpp"

namespace tentacles {

GridSpec GridSpec::ego_centred(int nx, int ny, double resolution) {
  return {nx, ny, resolution, -0.5 * nx * resolution, -0.5 * ny * resolution};
}

void validate(const GridSpec& spec) {
  if (spec.nx < 1) fail_value("grid nx", spec.nx, "must be >= 1");
  if (spec.ny < 1) fail_value("grid ny", spec.ny, "must be >= 1");
  require_positive("grid resolution", spec.resolution);
  require_finite("grid origin_x", spec.origin_x);
  require_finite("grid origin_y", spec.origin_y);
  if (spec.cell_count() > kMaxGridCells)
    throw InputError("grid of " + std::to_string(spec.nx) + " x " + std::to_string(spec.ny) +
                     " cells exceeds the limit of " + std::to_string(kMaxGridCells) + " cells");
}

bool BitGrid::any_blocked(int iy, int ix0, int ix1) const {
  if (ix0 > ix1) return false;
  const std::uint64_t* row = &words[static_cast<std::size_t>(iy) * words_per_row];
  const int w0 = ix0 >> 6, w1 = ix1 >> 6;
  const std::uint64_t first = ~std::uint64_t(0) << (ix0 & 63);
  const std::uint64_t last = ~std::uint64_t(0) >> (63 - (ix1 & 63));
  if (w0 == w1) return row[w0] & first & last;
  if (row[w0] & first) return true;
  for (int w = w0 + 1; w < w1; ++w)
    if (row[w]) return true;
  return row[w1] & last;
}

void CellBox::include(int ix, int iy) {
  if (empty()) {
    *this = {ix, iy, ix, iy};
    return;
  }
  ix0 = std::min(ix0, ix);
  iy0 = std::min(iy0, iy);
  ix1 = std::max(ix1, ix);
  iy1 = std::max(iy1, iy);
}

void CellBox::include(const CellBox& b) {
  if (b.empty()) return;
  include(b.ix0, b.iy0);
  include(b.ix1, b.iy1);
}

CellBox CellBox::clipped(const GridSpec& s) const {
  CellBox c{std::max(ix0, 0), std::max(iy0, 0), std::min(ix1, s.nx - 1), std::min(iy1, s.ny - 1)};
  return c.empty() ? CellBox{} : c;
}

OccupancyGrid::OccupancyGrid(const GridSpec& s, Cell fill) : spec(s) {
  validate(spec);
  cells.assign(spec.cell_count(), fill);
}

std::size_t OccupancyGrid::count(Cell c) const {
  return static_cast<std::size_t>(std::count(cells.begin(), cells.end(), c));
}

namespace {

// One row of cells → its words: bit ix set when cell ix is not free. Three kernels, chosen at run
// time; AVX-512BW turns 64 cells into one word with a single masked load and test.
void pack_row_portable(const Cell* row, int nx, std::uint64_t* out) {
  for (int ix = 0; ix < nx; ++ix)
    if (row[ix] != Cell::free) out[ix >> 6] |= std::uint64_t(1) << (ix & 63);
}

__attribute__((target("avx2"))) void pack_row_avx2(const Cell* row, int nx, std::uint64_t* out) {
  const auto* bytes = reinterpret_cast<const std::uint8_t*>(row);
  const __m256i zero = _mm256_setzero_si256();
  int ix = 0;
  for (; ix + 64 <= nx; ix += 64) {
    const __m256i a = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(bytes + ix));
    const __m256i b = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(bytes + ix + 32));
    const auto free_a =
        static_cast<std::uint32_t>(_mm256_movemask_epi8(_mm256_cmpeq_epi8(a, zero)));
    const auto free_b =
        static_cast<std::uint32_t>(_mm256_movemask_epi8(_mm256_cmpeq_epi8(b, zero)));
    out[ix >> 6] = ~(static_cast<std::uint64_t>(free_b) << 32 | free_a);
  }
  pack_row_portable(row + ix, nx - ix, out + (ix >> 6));
}

__attribute__((target("avx512f,avx512bw"))) void pack_row_avx512(const Cell* row, int nx,
                                                                 std::uint64_t* out) {
  const auto* bytes = reinterpret_cast<const std::uint8_t*>(row);
  for (int ix = 0; ix < nx; ix += 64) {
    const int left = std::min(64, nx - ix);
    const __mmask64 lanes = left == 64 ? ~__mmask64(0) : ((__mmask64(1) << left) - 1);
    const __m512i v = _mm512_maskz_loadu_epi8(lanes, bytes + ix);
    out[ix >> 6] = _mm512_test_epi8_mask(v, v);
  }
}

using PackRow = void (*)(const Cell*, int, std::uint64_t*);

PackRow pack_kernel() {
  if (simd_at_least(SimdLevel::avx512)) return &pack_row_avx512;
  if (simd_at_least(SimdLevel::avx2)) return &pack_row_avx2;
  return &pack_row_portable;
}

}  // namespace

BitGrid pack(const OccupancyGrid& grid) {
  BitGrid bits;
  bits.spec = grid.spec;
  bits.words_per_row = (grid.spec.nx + 63) / 64;
  bits.words.assign(static_cast<std::size_t>(bits.words_per_row) * grid.spec.ny, 0);
  repack_rows(grid, 0, grid.spec.ny - 1, bits);
  return bits;
}

void repack_rows(const OccupancyGrid& grid, int iy0, int iy1, BitGrid& bits) {
  const PackRow kernel = pack_kernel();
  for (int iy = std::max(0, iy0); iy <= std::min(iy1, grid.spec.ny - 1); ++iy) {
    std::uint64_t* out = &bits.words[static_cast<std::size_t>(iy) * bits.words_per_row];
    std::fill_n(out, bits.words_per_row, 0);  // the portable kernel sets bits only
    kernel(&grid.cells[static_cast<std::size_t>(iy) * grid.spec.nx], grid.spec.nx, out);
  }
}

BitGrid pack_portable(const OccupancyGrid& grid) {
  BitGrid bits;
  bits.spec = grid.spec;
  bits.words_per_row = (grid.spec.nx + 63) / 64;
  bits.words.assign(static_cast<std::size_t>(bits.words_per_row) * grid.spec.ny, 0);
  for (int iy = 0; iy < grid.spec.ny; ++iy)
    pack_row_portable(&grid.cells[static_cast<std::size_t>(iy) * grid.spec.nx], grid.spec.nx,
                      &bits.words[static_cast<std::size_t>(iy) * bits.words_per_row]);
  return bits;
}

}  // namespace tentacles
