#include "tentacles/zone_table.hpp"

#include <immintrin.h>
#include <omp.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <utility>

#include "tentacles/error.hpp"

namespace tentacles {

std::size_t ZoneTable::bytes() const {
  return sizeof(*this) + tentacles.capacity() * sizeof(TentacleZone) +
         chunks.capacity() * sizeof(ZoneChunk) + runs.capacity() * sizeof(ZoneRun) +
         offsets.capacity() + union_rows.capacity() * sizeof(UnionRow) +
         union_masks.capacity() * sizeof(std::uint64_t) +
         groups.capacity() * sizeof(TentacleGroup) + group_chunks.capacity() * sizeof(GroupChunk) +
         group_words.capacity() * sizeof(GroupWord);
}

namespace {

// A zone cell as one sortable key: chunk, row, column, then its offset in the chunk.
struct ZoneCell {
  std::uint64_t key;
  std::uint32_t chunk() const { return static_cast<std::uint32_t>(key >> 40); }
  int iy() const { return static_cast<int>((key >> 24) & 0xFFFF); }
  int ix() const { return static_cast<int>((key >> 8) & 0xFFFF); }
  std::uint8_t offset() const { return static_cast<std::uint8_t>(key & 0xFF); }
};

// The cells of a disk in row iy, as an interval [lo, hi] (lo > hi: none). |dx| is monotone
// along the row, and so is its rounded square; the ends are found with the exact membership test.
std::pair<int, int> disk_row(const GridSpec& g, const DiskBounds& box, int iy, double px, double py,
                             double dc2) {
  const double dy = g.centre_y(iy) - py;
  if (dy * dy > dc2) return {1, 0};
  const double half = std::sqrt(dc2 - dy * dy);
  int lo =
      std::max(box.ix0, static_cast<int>(std::ceil((px - half - g.origin_x) / g.resolution - 0.5)));
  int hi = std::min(box.ix1,
                    static_cast<int>(std::floor((px + half - g.origin_x) / g.resolution - 0.5)));
  while (lo <= hi && !in_disk(g, lo, iy, px, py, dc2)) ++lo;
  while (lo - 1 >= box.ix0 && in_disk(g, lo - 1, iy, px, py, dc2)) --lo;
  while (hi >= lo && !in_disk(g, hi, iy, px, py, dc2)) --hi;
  while (hi + 1 <= box.ix1 && in_disk(g, hi + 1, iy, px, py, dc2)) ++hi;
  return {lo, hi};
}

// Builds one fan's zone table tentacle by tentacle.
class ZoneBuilder {
 public:
  ZoneBuilder(const Fan& fan, double step, const GridSpec& g)
      : g_(g),
        wpr_((g.nx + 63) / 64),
        dc2_(fan.dc * fan.dc),
        fan_union_(static_cast<std::size_t>(wpr_) * g.ny, 0),
        cover_lo_(g.ny),
        cover_hi_(g.ny, -2),
        split_(g.ny, 0) {
    t_.step = step;
    t_.dc = fan.dc;
  }

  void add_tentacle(const SampledPath& sp) {
    if (sp.size() > 65535u * kChunkSamples)
      throw InputError("too many samples a tentacle for the table engines");
    TentacleZone tz;
    tz.sample_count = static_cast<std::uint32_t>(sp.size());
    collect_cells(sp, tz);
    sort_chunks();
    emit_runs(tz);
    t_.tentacles.push_back(tz);
  }

  ZoneTable finish() {
    union_masks();
    groups();
    t_.tentacles.shrink_to_fit();
    t_.chunks.shrink_to_fit();
    t_.runs.shrink_to_fit();
    t_.offsets.shrink_to_fit();
    t_.union_rows.shrink_to_fit();
    t_.union_masks.shrink_to_fit();
    t_.group_chunks.shrink_to_fit();
    t_.group_words.shrink_to_fit();
    return std::move(t_);
  }

 private:
  void add_cell(int ix, int iy, std::size_t j) {
    cells_.push_back({(static_cast<std::uint64_t>(j / kChunkSamples) << 40) |
                      (static_cast<std::uint64_t>(iy) << 24) |
                      (static_cast<std::uint64_t>(ix) << 8) | (j % kChunkSamples)});
    fan_union_[static_cast<std::size_t>(iy) * wpr_ + (ix >> 6)] |= std::uint64_t(1) << (ix & 63);
    t_.reach.include(ix, iy);
  }

  // Each cell of the zone once, with the first sample whose disk holds it (samples in order).
  void collect_cells(const SampledPath& sp, TentacleZone& tz) {
    ++id_;
    for (const int iy : touched_) {
      cover_hi_[iy] = -2;
      split_[iy] = 0;
    }
    touched_.clear();
    cells_.clear();
    for (std::size_t j = 0; j < sp.size(); ++j) {
      const double px = sp.x[j], py = sp.y[j];
      const DiskBounds box = disk_bounds(g_, px, py, t_.dc);
      for (int iy = box.iy0; iy <= box.iy1; ++iy) {
        auto [lo, hi] = disk_row(g_, box, iy, px, py, dc2_);
        if (lo > hi) continue;
        if (iy < 0 || iy >= g_.ny || lo < 0 || hi >= g_.nx) tz.leaves_grid = true;
        if (iy < 0 || iy >= g_.ny) continue;
        lo = std::max(lo, 0);
        hi = std::min(hi, g_.nx - 1);
        if (lo <= hi) cover_row(iy, lo, hi, j);
      }
    }
  }

  // What each row of the current zone already covers: one interval [lo, hi] while the disks met
  // so far overlap in that row; a row whose cover splits falls back to per-cell stamps.
  void cover_row(int iy, int lo, int hi, std::size_t j) {
    int& clo = cover_lo_[iy];
    int& chi = cover_hi_[iy];
    if (chi == -2) {  // first cover of this row
      touched_.push_back(iy);
      clo = lo;
      chi = hi;
      for (int ix = lo; ix <= hi; ++ix) add_cell(ix, iy, j);
    } else if (!split_[iy] && lo <= chi + 1 && hi >= clo - 1) {  // overlaps or touches: grow
      for (int ix = lo; ix < clo; ++ix) add_cell(ix, iy, j);
      for (int ix = chi + 1; ix <= hi; ++ix) add_cell(ix, iy, j);
      clo = std::min(clo, lo);
      chi = std::max(chi, hi);
    } else {
      if (!split_[iy]) {  // the cover splits: stamp what it holds, then go cell by cell
        if (stamp_.empty()) stamp_.assign(g_.cell_count(), 0);
        split_[iy] = 1;
        for (int ix = clo; ix <= chi; ++ix) stamp_[static_cast<std::size_t>(iy) * g_.nx + ix] = id_;
      }
      for (int ix = lo; ix <= hi; ++ix) {
        std::uint32_t& st = stamp_[static_cast<std::size_t>(iy) * g_.nx + ix];
        if (st == id_) continue;
        st = id_;
        add_cell(ix, iy, j);
      }
    }
  }

  // Cells come in sample order, so already grouped by chunk: sort each chunk by row and column.
  void sort_chunks() {
    for (std::size_t c0 = 0; c0 < cells_.size();) {
      std::size_t c1 = c0;
      while (c1 < cells_.size() && cells_[c1].chunk() == cells_[c0].chunk()) ++c1;
      std::sort(cells_.begin() + static_cast<long>(c0), cells_.begin() + static_cast<long>(c1),
                [](const ZoneCell& a, const ZoneCell& b) { return a.key < b.key; });
      c0 = c1;
    }
  }

  // Runs: consecutive cells of one chunk, one row and one 64-bit word; then the offsets packed as
  // nibbles, tentacle after tentacle.
  void emit_runs(TentacleZone& tz) {
    tz.first_chunk = static_cast<std::uint32_t>(t_.chunks.size());
    std::size_t k = 0;
    std::vector<std::uint8_t> nibbles;
    while (k < cells_.size()) {
      ZoneChunk chunk{static_cast<std::uint32_t>(t_.runs.size()), 0, 0,
                      static_cast<std::uint16_t>(cells_[k].chunk() * kChunkSamples)};
      chunk.first_cell = static_cast<std::uint32_t>(nibbles.size());
      const std::uint32_t c = cells_[k].chunk();
      while (k < cells_.size() && cells_[k].chunk() == c) {
        const int iy = cells_[k].iy(), ix0 = cells_[k].ix();
        ZoneRun run{static_cast<std::uint16_t>(iy), static_cast<std::uint8_t>(ix0 >> 6),
                    static_cast<std::uint8_t>(ix0 & 63), 0};
        int expect = ix0;
        while (k < cells_.size() && cells_[k].chunk() == c && cells_[k].iy() == iy &&
               cells_[k].ix() == expect && (expect >> 6) == (ix0 >> 6)) {
          nibbles.push_back(cells_[k].offset());
          ++run.len;
          ++expect;
          ++k;
        }
        t_.runs.push_back(run);
        ++chunk.run_count;
        if (chunk.run_count == 65535)
          throw InputError("zone chunk too large for the table engines");
      }
      t_.chunks.push_back(chunk);
    }
    // Make first_cell absolute.
    const auto base = static_cast<std::uint32_t>(t_.offsets.size() * 2);
    for (std::uint32_t ci = tz.first_chunk; ci < t_.chunks.size(); ++ci)
      t_.chunks[ci].first_cell += base;
    t_.offsets.resize(t_.offsets.size() + (nibbles.size() + 1) / 2, 0);
    for (std::size_t n = 0; n < nibbles.size(); ++n)
      t_.offsets[(base + n) >> 1] |=
          static_cast<std::uint8_t>(nibbles[n] << (((base + n) & 1) * 4));
    tz.chunk_count = static_cast<std::uint32_t>(t_.chunks.size()) - tz.first_chunk;
  }

  // The fan's union as whole-word masks, row by row.
  void union_masks() {
    for (int iy = 0; iy < g_.ny; ++iy) {
      const std::uint64_t* row = &fan_union_[static_cast<std::size_t>(iy) * wpr_];
      int w0 = 0, w1 = wpr_ - 1;
      while (w0 < wpr_ && row[w0] == 0) ++w0;
      if (w0 == wpr_) continue;
      while (row[w1] == 0) --w1;
      t_.union_rows.push_back({static_cast<std::uint16_t>(iy), static_cast<std::uint16_t>(w0),
                               static_cast<std::uint16_t>(w1 - w0 + 1),
                               static_cast<std::uint32_t>(t_.union_masks.size())});
      t_.union_masks.insert(t_.union_masks.end(), row + w0, row + w1 + 1);
    }
  }

  // Each group's chunks: the members' runs of one first sample, merged into row words.
  void groups() {
    const auto n = static_cast<std::uint32_t>(t_.tentacles.size());
    for (std::uint32_t first = 0; first < n; first += kGroupTentacles) {
      TentacleGroup grp{first, std::min<std::uint32_t>(kGroupTentacles, n - first),
                        static_cast<std::uint32_t>(t_.group_chunks.size()), 0};
      std::vector<std::uint32_t> next(grp.count);  // each member's next chunk
      for (std::uint32_t m = 0; m < grp.count; ++m) next[m] = t_.tentacles[first + m].first_chunk;
      for (;;) {
        int sample = -1;  // the lowest first sample the members have left
        for (std::uint32_t m = 0; m < grp.count; ++m) {
          const TentacleZone& tz = t_.tentacles[first + m];
          if (next[m] < tz.first_chunk + tz.chunk_count) {
            const int f = t_.chunks[next[m]].first_sample;
            if (sample < 0 || f < sample) sample = f;
          }
        }
        if (sample < 0) break;
        words_.clear();
        for (std::uint32_t m = 0; m < grp.count; ++m) {
          const TentacleZone& tz = t_.tentacles[first + m];
          if (next[m] >= tz.first_chunk + tz.chunk_count) continue;
          const ZoneChunk& ch = t_.chunks[next[m]];
          if (ch.first_sample != sample) continue;
          for (std::uint32_t r = ch.first_run; r < ch.first_run + ch.run_count; ++r) {
            const ZoneRun& run = t_.runs[r];
            const std::uint64_t bits =
                run.len == 64 ? ~std::uint64_t(0) : ((std::uint64_t(1) << run.len) - 1);
            words_.push_back({bits << run.bit, run.row, run.word});
          }
          ++next[m];
        }
        std::sort(words_.begin(), words_.end(), [](const GroupWord& a, const GroupWord& b) {
          return a.row != b.row ? a.row < b.row : a.word < b.word;
        });
        GroupChunk gc{static_cast<std::uint32_t>(t_.group_words.size()), 0,
                      static_cast<std::uint16_t>(sample)};
        for (const GroupWord& w : words_) {
          if (gc.word_count > 0 && t_.group_words.back().row == w.row &&
              t_.group_words.back().word == w.word) {
            t_.group_words.back().mask |= w.mask;
            continue;
          }
          t_.group_words.push_back(w);
          ++gc.word_count;
        }
        t_.group_chunks.push_back(gc);
        ++grp.chunk_count;
      }
      t_.groups.push_back(grp);
    }
  }

  const GridSpec& g_;
  const int wpr_;  // 64-bit words per row
  const double dc2_;
  ZoneTable t_;
  std::vector<std::uint64_t> fan_union_;
  std::vector<ZoneCell> cells_;  // of the current tentacle
  std::vector<int> cover_lo_, cover_hi_;
  std::vector<std::uint8_t> split_;
  std::vector<int> touched_;
  std::vector<std::uint32_t> stamp_;  // per cell, only for split rows (allocated on first need)
  std::vector<GroupWord> words_;      // of the group chunk being merged
  std::uint32_t id_{0};
};

}  // namespace

ZoneTable build_zone_table(const Fan& fan, double step, const GridSpec& g) {
  if (g.ny > 65535 || (g.nx + 63) / 64 > 255)
    throw InputError("grid of " + std::to_string(g.nx) + " x " + std::to_string(g.ny) +
                     " cells is too large for the table engines (at most 16320 x 65535)");
  ZoneBuilder b(fan, step, g);
  for (const Tentacle& tentacle : fan.tentacles) b.add_tentacle(sample(tentacle.path, step));
  return b.finish();
}

CellBox TableView::reach(const GridSpec& grid) const {
  const CellBox& r = table->reach;
  if (!mirrored || r.empty()) return r;
  return {r.ix0, grid.ny - 1 - r.iy1, r.ix1, grid.ny - 1 - r.iy0};
}

namespace {

inline std::uint64_t run_mask(const ZoneRun& r) {
  return r.len == 64 ? ~std::uint64_t(0) : ((std::uint64_t(1) << r.len) - 1);
}

inline int grid_row(const TableView& v, const BitGrid& grid, int row) {
  return v.mirrored ? grid.spec.ny - 1 - row : row;
}

Classification finish(const TableView& v, const Fan& fan, std::size_t i, const TentacleZone& tz,
                      long hit_sample) {
  Classification c;
  c.leaves_grid = tz.leaves_grid;
  const double length = fan.tentacles[i].length;
  if (hit_sample >= 0)
    c.obstacle_distance = v.table->sample_s(tz, static_cast<std::uint32_t>(hit_sample), length);
  c.navigable = is_navigable(c.obstacle_distance, fan.collision_distance);
  return c;
}

// The blocked cells of a run, bit 0 its first cell.
inline std::uint64_t hit_bits(const TableView& v, const BitGrid& grid, const ZoneRun& run) {
  const std::uint64_t w =
      grid.words[static_cast<std::size_t>(grid_row(v, grid, run.row)) * grid.words_per_row +
                 run.word];
  return (w >> run.bit) & run_mask(run);
}

// The smallest offset among the blocked cells of one chunk, or kChunkSamples when none is.
int chunk_hit(const TableView& v, const ZoneChunk& ch, const BitGrid& grid) {
  const ZoneTable& t = *v.table;
  int best = kChunkSamples;
  std::uint32_t cell = ch.first_cell;
  for (std::uint32_t r = ch.first_run; r < ch.first_run + ch.run_count; ++r) {
    const ZoneRun& run = t.runs[r];
    std::uint64_t bits = hit_bits(v, grid, run);
    while (bits) {
      const int b = __builtin_ctzll(bits);
      best = std::min(best, static_cast<int>(t.offset(cell + static_cast<std::uint32_t>(b))));
      bits &= bits - 1;
    }
    cell += run.len;
  }
  return best;
}

// chunk_hit with AVX-512 VBMI: each run's hit bits select its cells' offsets, unpacked from
// nibbles to bytes in one permute, into a running per-lane minimum; one reduction a chunk.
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

__attribute__((target("avx512f,avx512bw,avx512vbmi"))) int chunk_hit_vbmi(const TableView& v,
                                                                          const ZoneChunk& ch,
                                                                          const BitGrid& grid) {
  static const NibbleLanes lanes;
  const ZoneTable& t = *v.table;
  const __m512i low4 = _mm512_set1_epi8(15);
  __m512i best = _mm512_set1_epi8(kChunkSamples);
  std::uint32_t cell = ch.first_cell;
  for (std::uint32_t r = ch.first_run; r < ch.first_run + ch.run_count; ++r) {
    const ZoneRun& run = t.runs[r];
    const std::uint64_t bits = hit_bits(v, grid, run);
    if (bits) {
      const unsigned odd = cell & 1u, bytes = (odd + run.len + 1) / 2;  // at most 33
      const __m512i raw =
          _mm512_maskz_loadu_epi8((std::uint64_t(1) << bytes) - 1, &t.offsets[cell >> 1]);
      const __m512i spread = _mm512_permutexvar_epi8(
          _mm512_load_si512(reinterpret_cast<const __m512i*>(lanes.byte[odd])), raw);
      const __m512i nibble =
          _mm512_mask_blend_epi8(lanes.high[odd], _mm512_and_si512(spread, low4),
                                 _mm512_and_si512(_mm512_srli_epi16(spread, 4), low4));
      best = _mm512_mask_min_epu8(best, bits, best, nibble);
    }
    cell += run.len;
  }
  // The least of 64 bytes: pairs into 16-bit lanes, those into 32-bit lanes, then 16 lanes.
  __m512i m = _mm512_min_epu8(best, _mm512_srli_epi16(best, 8));
  m = _mm512_and_si512(m, _mm512_set1_epi16(0xFF));
  m = _mm512_min_epu16(m, _mm512_srli_epi32(m, 16));
  m = _mm512_and_si512(m, _mm512_set1_epi32(0xFFFF));
  return static_cast<int>(_mm512_reduce_min_epu32(m));
}

using ChunkKernel = int (*)(const TableView&, const ZoneChunk&, const BitGrid&);

// Whether a group chunk's merged words hold a blocked cell.
bool group_chunk_hit(const TableView& v, const GroupChunk& gc, const BitGrid& grid) {
  const GroupWord* w = &v.table->group_words[gc.first_word];
  std::uint64_t acc = 0;
  for (std::uint32_t k = 0; k < gc.word_count; ++k)
    acc |= grid.words[static_cast<std::size_t>(grid_row(v, grid, w[k].row)) * grid.words_per_row +
                      w[k].word] &
           w[k].mask;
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
  for (std::uint32_t m = 0; m < g.count; ++m) {
    const TentacleZone& tz = t.tentacles[g.first_tentacle + m];
    next[m] = tz.first_chunk;
    end[m] = tz.first_chunk + tz.chunk_count;
    hit[m] = -1;
    alive |= 1u << m;
  }
  for (std::uint32_t gi = g.first_chunk; gi < g.first_chunk + g.chunk_count && alive; ++gi) {
    const GroupChunk& gc = t.group_chunks[gi];
    const bool any = group_chunk_hit(v, gc, grid);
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
inline const std::uint64_t* union_row_words(const TableView& v, const BitGrid& grid,
                                            const UnionRow& ur) {
  return &grid.words[static_cast<std::size_t>(grid_row(v, grid, ur.row)) * grid.words_per_row +
                     ur.word0];
}

// Union pass kernels: is any blocked cell inside the fan's union?
bool union_hits_portable(const TableView& v, const BitGrid& grid) {
  const ZoneTable& t = *v.table;
  for (const UnionRow& ur : t.union_rows) {
    const std::uint64_t* g = union_row_words(v, grid, ur);
    const std::uint64_t* m = &t.union_masks[ur.mask_index];
    std::uint64_t acc = 0;
    for (int k = 0; k < ur.count; ++k) acc |= g[k] & m[k];
    if (acc) return true;
  }
  return false;
}

__attribute__((target("avx2"))) bool union_hits_avx2(const TableView& v, const BitGrid& grid) {
  const ZoneTable& t = *v.table;
  for (const UnionRow& ur : t.union_rows) {
    const std::uint64_t* g = union_row_words(v, grid, ur);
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
  for (const UnionRow& ur : t.union_rows) {
    const std::uint64_t* g = union_row_words(v, grid, ur);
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

Kernel avx512_kernel() {
  const bool vbmi = __builtin_cpu_supports("avx512bw") && __builtin_cpu_supports("avx512vbmi");
  return {union_hits_avx512, vbmi ? chunk_hit_vbmi : chunk_hit, "avx512"};
}

Kernel detect_kernel() {
  __builtin_cpu_init();
  if (__builtin_cpu_supports("avx512f")) return avx512_kernel();
  if (__builtin_cpu_supports("avx2")) return {union_hits_avx2, chunk_hit, "avx2"};
  return {union_hits_portable, chunk_hit, "portable"};
}

Kernel& active_kernel() {
  static Kernel k = detect_kernel();
  return k;
}

}  // namespace

const char* simd_kernel_name() {
  return active_kernel().name;
}

void force_simd_kernel(const char* name) {
  const std::string n = name;
  if (n == "auto")
    active_kernel() = detect_kernel();
  else if (n == "avx512" && __builtin_cpu_supports("avx512f"))
    active_kernel() = avx512_kernel();
  else if (n == "avx2" && __builtin_cpu_supports("avx2"))
    active_kernel() = {union_hits_avx2, chunk_hit, "avx2"};
  else if (n == "portable")
    active_kernel() = {union_hits_portable, chunk_hit, "portable"};
  else
    throw InputError("simd kernel = '" + n +
                     "' is not available on this CPU (avx512, avx2, portable, auto)");
}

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
    out[i] = finish(v, fan, i, tz, hit);
  }
  return out;
}

std::vector<Classification> classify_table_fast(const TableView& v, const Fan& fan,
                                                const BitGrid& grid, int threads) {
  const ZoneTable& t = *v.table;
  const std::size_t n = t.tentacles.size();
  std::vector<Classification> out(n);
  const Kernel& kernel = active_kernel();
  if (!kernel.fn(v, grid)) {
    for (std::size_t i = 0; i < n; ++i)
      out[i] = finish(v, fan, i, t.tentacles[v.mirrored ? n - 1 - i : i], -1);
    return out;
  }
  auto scan = [&](std::size_t gi) {
    const TentacleGroup& g = t.groups[gi];
    long hit[kGroupTentacles];
    scan_group(v, g, grid, kernel.chunk, hit);
    for (std::uint32_t m = 0; m < g.count; ++m) {
      const std::size_t stored = g.first_tentacle + m;
      const std::size_t i = v.mirrored ? n - 1 - stored : stored;
      out[i] = finish(v, fan, i, t.tentacles[stored], hit[m]);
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
