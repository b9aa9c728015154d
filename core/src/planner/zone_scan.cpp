// The table engines' checks of a bit grid against a zone table (zone_table.hpp): the scalar
// engine's per-cell scan, and the fast engine's union pass, group pass and SIMD kernels.
#include <immintrin.h>
#include <omp.h>

#include <algorithm>
#include <string>

#include "tentacles/base/error.hpp"
#include "tentacles/base/simd.hpp"
#include "tentacles/planner/zone_table.hpp"

namespace tentacles {
namespace {

inline int grid_row(const TableView& v, const BitGrid& grid, int row) {
  return v.mirrored ? grid.spec.ny - 1 - row : row;
}

// Written field by field into the result (a record built aside and copied stalled on its two
// one-byte flags read back as one word).
void finish(const TableView& v, const Fan& fan, std::size_t i, const TentacleZone& tz,
            long hit_sample, Classification& c) {
  c.leaves_grid = tz.leaves_grid;
  if (hit_sample >= 0)
    c.obstacle_distance =
        v.table->sample_s(tz, static_cast<std::uint32_t>(hit_sample), fan.tentacles[i].length);
  c.navigable = is_navigable(c.obstacle_distance, fan.collision_distance);
}

// Row `row` of the table as the view reads it, from row 0's words and a signed row stride: a
// mirrored view starts at the last row and walks down, with no test per run.
struct RowWalk {
  const std::uint64_t* row0;
  std::ptrdiff_t stride;
  RowWalk(const TableView& v, const BitGrid& grid)
      : row0(grid.words.data() +
             (v.mirrored ? static_cast<std::ptrdiff_t>(grid.spec.ny - 1) * grid.words_per_row : 0)),
        stride(v.mirrored ? -grid.words_per_row : grid.words_per_row) {}
  const std::uint64_t* operator()(std::uint16_t row) const { return row0 + row * stride; }
};

// The blocked cells of a run, bit 0 its first cell.
inline std::uint64_t hit_bits(const RowWalk& rows, const ZoneRun& run) {
  return (rows(run.row)[run.word] >> run.bit) & run.mask();
}

// hit_bits through a RowWalk, with BMI2's bzhi keeping the low `len` bits (all 64 when len is
// 64) in one step.
__attribute__((target("bmi2"))) inline std::uint64_t hit_bits_bmi2(const RowWalk& rows,
                                                                   const ZoneRun& run) {
  return _bzhi_u64(rows(run.row)[run.word] >> run.bit, run.len);
}

// The least offset among an ordered run's hit cells (bits ≠ 0): its first hit cell's when the
// offsets rise along it, its last's when they fall. Also any run's with a single hit cell, which
// is its first and its last.
inline int ordered_least(const ZoneTable& t, const ZoneRun& run, std::uint32_t cell,
                         std::uint64_t bits) {
  const int b = run.order == kAscending ? __builtin_ctzll(bits) : 63 - __builtin_clzll(bits);
  return t.offset(cell + static_cast<std::uint32_t>(b));
}

// The smallest offset among the blocked cells of one chunk, or kChunkSamples when none is.
int chunk_hit(const TableView& v, const ZoneChunk& ch, const BitGrid& grid) {
  const ZoneTable& t = *v.table;
  int best = kChunkSamples;
  const RowWalk rows(v, grid);
  std::uint32_t cell = ch.first_cell;
  for (std::uint32_t r = ch.first_run; r < ch.first_run + ch.run_count; ++r) {
    const ZoneRun& run = t.runs[r];
    std::uint64_t bits = hit_bits(rows, run);
    if (bits && run.order != kUnordered) best = std::min(best, ordered_least(t, run, cell, bits));
    for (; bits && run.order == kUnordered; bits &= bits - 1) {
      const int b = __builtin_ctzll(bits);
      best = std::min(best, static_cast<int>(t.offset(cell + static_cast<std::uint32_t>(b))));
    }
    cell += run.len;
  }
  return best;
}

// chunk_hit with AVX-512 VBMI: an unordered run's hit bits select its cells' offsets, unpacked
// from nibbles to bytes in one permute, into a running per-lane minimum, reduced once a chunk.
struct NibbleLanes {                     // lane i of a run starting at an even (0) or odd (1) cell
  alignas(64) std::uint8_t byte[2][64];  // which byte holds its nibble
  std::uint64_t high[2];                 // lanes whose nibble is the byte's high one
  NibbleLanes() : high{0xAAAAAAAAAAAAAAAAull, 0x5555555555555555ull} {
    for (int i = 0; i < 64; ++i) {
      byte[0][i] = static_cast<std::uint8_t>(i >> 1);
      byte[1][i] = static_cast<std::uint8_t>((i + 1) >> 1);
    }
  }
};

__attribute__((target("avx512f,avx512bw,avx512vbmi,bmi2"))) int chunk_hit_vbmi(
    const TableView& v, const ZoneChunk& ch, const BitGrid& grid) {
  static const NibbleLanes lanes;
  const ZoneTable& t = *v.table;
  const __m512i low4 = _mm512_set1_epi8(15);
  __m512i most = _mm512_set1_epi8(kChunkSamples);  // the unordered runs' lanes
  bool unordered_hit = false;
  int best = kChunkSamples;  // the ordered runs'
  const RowWalk rows(v, grid);
  std::uint32_t cell = ch.first_cell;
  for (std::uint32_t r = ch.first_run; r < ch.first_run + ch.run_count; ++r) {
    const ZoneRun& run = t.runs[r];
    const std::uint64_t bits = hit_bits_bmi2(rows, run);
    if (bits && (run.order != kUnordered || (bits & (bits - 1)) == 0)) {
      best = std::min(best, ordered_least(t, run, cell, bits));
    } else if (bits) {
      const unsigned odd = cell & 1u, bytes = (odd + run.len + 1) / 2;  // at most 33
      const __m512i raw =
          _mm512_maskz_loadu_epi8((std::uint64_t(1) << bytes) - 1, &t.offsets[cell >> 1]);
      const __m512i spread = _mm512_permutexvar_epi8(
          _mm512_load_si512(reinterpret_cast<const __m512i*>(lanes.byte[odd])), raw);
      const __m512i nibble =
          _mm512_mask_blend_epi8(lanes.high[odd], _mm512_and_si512(spread, low4),
                                 _mm512_and_si512(_mm512_srli_epi16(spread, 4), low4));
      most = _mm512_mask_min_epu8(most, bits, most, nibble);
      unordered_hit = true;
    }
    cell += run.len;
  }
  if (!unordered_hit) return best;
  // The least of 64 bytes: pairs into 16-bit lanes, those into 32-bit lanes, then 16 lanes.
  __m512i m = _mm512_min_epu8(most, _mm512_srli_epi16(most, 8));
  m = _mm512_and_si512(m, _mm512_set1_epi16(0xFF));
  m = _mm512_min_epu16(m, _mm512_srli_epi32(m, 16));
  m = _mm512_and_si512(m, _mm512_set1_epi32(0xFFFF));
  return std::min(best, static_cast<int>(_mm512_reduce_min_epu32(m)));
}

using ChunkKernel = int (*)(const TableView&, const ZoneChunk&, const BitGrid&);

// Whether a group chunk's merged words hold a blocked cell.
bool group_chunk_hit(const ZoneTable& t, const GroupChunk& gc, const RowWalk& rows) {
  const GroupWord* w = &t.group_words[gc.first_word];
  std::uint64_t acc = 0;
  for (std::uint32_t k = 0; k < gc.word_count; ++k) acc |= rows(w[k].row)[w[k].word] & w[k].mask;
  return acc != 0;
}

// The first sample of each member of group g whose zone holds a blocked cell, or −1 (in `hit`,
// by stored index): chunk by chunk, a member's chunk read only where the group's chunk has a hit,
// and in its first chunk with a hit, the smallest offset among its hit cells.
void scan_group(const TableView& v, const TentacleGroup& g, const BitGrid& grid, ChunkKernel scan,
                long* hit) {
  const ZoneTable& t = *v.table;
  std::uint32_t next[kGroupTentacles], end[kGroupTentacles];
  std::uint32_t alive = 0;
  const RowWalk rows(v, grid);
  for (std::uint32_t m = 0; m < g.count; ++m) {
    const TentacleZone& tz = t.tentacles[g.first_tentacle + m];
    next[m] = tz.first_chunk;
    end[m] = tz.first_chunk + tz.chunk_count;
    hit[m] = -1;
    alive |= 1u << m;
  }
  for (std::uint32_t gi = g.first_chunk; gi < g.first_chunk + g.chunk_count && alive; ++gi) {
    const GroupChunk& gc = t.group_chunks[gi];
    const bool any = group_chunk_hit(t, gc, rows);
    for (std::uint32_t m = 0; m < g.count; ++m) {
      if (next[m] >= end[m] || t.chunks[next[m]].first_sample != gc.first_sample) continue;
      const ZoneChunk& ch = t.chunks[next[m]++];
      if (!any || !(alive >> m & 1u)) continue;
      const int best = scan(v, ch, grid);
      if (best < kChunkSamples) {
        hit[m] = ch.first_sample + best;
        alive &= ~(1u << m);
      }
    }
  }
}

// The grid words a union row covers (mirrored rows read from the other side).
inline const std::uint64_t* union_row_words(const RowWalk& rows, const UnionRow& ur) {
  return rows(ur.row) + ur.word0;
}

// Union pass kernels: is any blocked cell inside the fan's union?
bool union_hits_portable(const TableView& v, const BitGrid& grid) {
  const ZoneTable& t = *v.table;
  const RowWalk rows(v, grid);
  for (const UnionRow& ur : t.union_rows) {
    const std::uint64_t* g = union_row_words(rows, ur);
    const std::uint64_t* m = &t.union_masks[ur.mask_index];
    std::uint64_t acc = 0;
    for (int k = 0; k < ur.count; ++k) acc |= g[k] & m[k];
    if (acc) return true;
  }
  return false;
}

__attribute__((target("avx2"))) bool union_hits_avx2(const TableView& v, const BitGrid& grid) {
  const ZoneTable& t = *v.table;
  const RowWalk rows(v, grid);
  for (const UnionRow& ur : t.union_rows) {
    const std::uint64_t* g = union_row_words(rows, ur);
    const std::uint64_t* m = &t.union_masks[ur.mask_index];
    __m256i acc = _mm256_setzero_si256();
    int k = 0;
    for (; k + 4 <= ur.count; k += 4)
      acc = _mm256_or_si256(
          acc, _mm256_and_si256(_mm256_loadu_si256(reinterpret_cast<const __m256i*>(g + k)),
                                _mm256_loadu_si256(reinterpret_cast<const __m256i*>(m + k))));
    std::uint64_t tail = 0;
    for (; k < ur.count; ++k) tail |= g[k] & m[k];
    if (tail || !_mm256_testz_si256(acc, acc)) return true;
  }
  return false;
}

__attribute__((target("avx512f"))) bool union_hits_avx512(const TableView& v, const BitGrid& grid) {
  const ZoneTable& t = *v.table;
  const RowWalk rows(v, grid);
  for (const UnionRow& ur : t.union_rows) {
    const std::uint64_t* g = union_row_words(rows, ur);
    const std::uint64_t* m = &t.union_masks[ur.mask_index];
    for (int k = 0; k < ur.count; k += 8) {
      const int left = std::min(8, ur.count - k);
      const __mmask8 lanes = static_cast<__mmask8>((1u << left) - 1u);
      const __m512i gw = _mm512_maskz_loadu_epi64(lanes, g + k);
      const __m512i mw = _mm512_maskz_loadu_epi64(lanes, m + k);
      if (_mm512_test_epi64_mask(gw, mw)) return true;
    }
  }
  return false;
}

using UnionKernel = bool (*)(const TableView&, const BitGrid&);

struct Kernel {
  UnionKernel fn;
  ChunkKernel chunk;  // the hit chunk's first offset: VBMI with AVX-512 where the CPU has it
  const char* name;
};

// The kernels of the level in effect (simd.hpp).
Kernel active_kernel() {
  switch (simd_level()) {
    case SimdLevel::vbmi:
      return {union_hits_avx512, chunk_hit_vbmi, "vbmi"};
    case SimdLevel::avx512:
      return {union_hits_avx512, chunk_hit, "avx512"};
    case SimdLevel::avx2:
      return {union_hits_avx2, chunk_hit, "avx2"};
    default:
      return {union_hits_portable, chunk_hit, "portable"};
  }
}

}  // namespace

std::vector<Classification> classify_table_scalar(const TableView& v, const Fan& fan,
                                                  const BitGrid& grid) {
  const ZoneTable& t = *v.table;
  const std::size_t n = t.tentacles.size();
  std::vector<Classification> out(n);
  for (std::size_t i = 0; i < n; ++i) {
    const std::size_t stored = v.mirrored ? n - 1 - i : i;
    const TentacleZone& tz = t.tentacles[stored];
    long hit = -1;
    for (std::uint32_t ci = tz.first_chunk; ci < tz.first_chunk + tz.chunk_count && hit < 0; ++ci) {
      const ZoneChunk& ch = t.chunks[ci];
      int best = kChunkSamples;
      std::uint32_t cell = ch.first_cell;
      for (std::uint32_t r = ch.first_run; r < ch.first_run + ch.run_count; ++r) {
        const ZoneRun& run = t.runs[r];
        const int iy = grid_row(v, grid, run.row);
        for (int b = 0; b < run.len; ++b, ++cell)  // one cell at a time
          if (grid.blocked(run.word * 64 + run.bit + b, iy))
            best = std::min(best, static_cast<int>(t.offset(cell)));
      }
      if (best < kChunkSamples) hit = ch.first_sample + best;
    }
    finish(v, fan, i, tz, hit, out[i]);
  }
  return out;
}

std::vector<Classification> classify_table_fast(const TableView& v, const Fan& fan,
                                                const BitGrid& grid, int threads) {
  const ZoneTable& t = *v.table;
  const std::size_t n = t.tentacles.size();
  std::vector<Classification> out(n);
  const Kernel kernel = active_kernel();
  if (!kernel.fn(v, grid)) {
    for (std::size_t i = 0; i < n; ++i)
      finish(v, fan, i, t.tentacles[v.mirrored ? n - 1 - i : i], -1, out[i]);
    return out;
  }
  auto scan = [&](std::size_t gi) {
    const TentacleGroup& g = t.groups[gi];
    long hit[kGroupTentacles];
    scan_group(v, g, grid, kernel.chunk, hit);
    for (std::uint32_t m = 0; m < g.count; ++m) {
      const std::size_t stored = g.first_tentacle + m;
      const std::size_t i = v.mirrored ? n - 1 - stored : stored;
      finish(v, fan, i, t.tentacles[stored], hit[m], out[i]);
    }
  };
  const int groups = static_cast<int>(t.groups.size());
  if (threads <= 1) {  // no OpenMP region: entering one costs more than a small fan's scan
    for (int gi = 0; gi < groups; ++gi) scan(static_cast<std::size_t>(gi));
    return out;
  }
#pragma omp parallel for num_threads(threads) schedule(static)
  for (int gi = 0; gi < groups; ++gi) scan(static_cast<std::size_t>(gi));
  return out;
}

}  // namespace tentacles
