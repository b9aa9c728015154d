#include "tentacles/planner/zone_table.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <functional>
#include <utility>

#include "tentacles/base/error.hpp"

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

// A run's RunOrder from its cells' offsets, in bit order (a constant run counts as ascending).
template <typename It>
std::uint8_t run_order(It first, It last) {
  if (std::is_sorted(first, last)) return kAscending;
  if (std::is_sorted(first, last, std::greater<>())) return kDescending;
  return kUnordered;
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
        split_(g.ny, 0),
        pad_(static_cast<int>(std::ceil(fan.dc / g.resolution)) + 2),
        centre_x_(static_cast<std::size_t>(g.nx + 2 * pad_)) {
    t_.step = step;
    t_.dc = fan.dc;
    for (int ix = -pad_; ix < g.nx + pad_; ++ix) centre_x_[ix + pad_] = g.centre_x(ix);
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
  // Cells [ix0, ix1] of row iy, first met at sample j.
  void add_cells(int ix0, int ix1, int iy, std::size_t j) {
    if (ix0 > ix1) return;
    const std::uint64_t base = (static_cast<std::uint64_t>(j / kChunkSamples) << 40) |
                               (static_cast<std::uint64_t>(iy) << 24) | (j % kChunkSamples);
    std::uint64_t* row = &fan_union_[static_cast<std::size_t>(iy) * wpr_];
    for (int ix = ix0; ix <= ix1; ++ix) {
      cells_.push_back({base | (static_cast<std::uint64_t>(ix) << 8)});
      row[ix >> 6] |= std::uint64_t(1) << (ix & 63);
    }
  }

  // Each cell of the zone once, with the first sample whose disk holds it (samples in order).
  void collect_cells(const SampledPath& sp, TentacleZone& tz) {
    id_ = next_stamp_id();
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
        if (iy >= 0 && iy < g_.ny && !split_[iy] && cover_hi_[iy] != -2 &&
            px >= centre_x(cover_lo_[iy]) && px <= centre_x(cover_hi_[iy])) {
          grow_row(iy, box, px, py, j, tz);
          continue;
        }
        const RowEstimate e = estimate_disk_row(g_, box, iy, px, py, dc2_);
        if (!e.hit) continue;
        auto [lo, hi] = exact_disk_row(g_, box, e, iy, px, py, dc2_);
        if (lo > hi) continue;
        if (iy < 0 || iy >= g_.ny || lo < 0 || hi >= g_.nx) tz.leaves_grid = true;
        if (iy < 0 || iy >= g_.ny) continue;
        lo = std::max(lo, 0);
        hi = std::min(hi, g_.nx - 1);
        if (lo <= hi) cover_row(iy, lo, hi, j);
      }
    }
  }

  // A row whose cover's end centres hold px between them: a cell left of the cover is farther
  // from px than the cell next to the cover (and so on outward), so the disk adds to the cover
  // only at its ends, found by walking outward from them until a cell lies outside; no square
  // root, and the same cells in the same order as cover_row().
  void grow_row(int iy, const DiskBounds& box, double px, double py, std::size_t j,
                TentacleZone& tz) {
    int& clo = cover_lo_[iy];
    int& chi = cover_hi_[iy];
    int lo = clo, hi = chi;
    const double dy = g_.centre_y(iy) - py, dy2 = dy * dy;
    // in_disk(), its centres looked up and the row's dy² taken once: the same cells.
    auto inside = [&](int ix) { return in_disk_offsets(centre_x(ix) - px, dy2, dc2_); };
    while (lo - 1 >= box.ix0 && inside(lo - 1)) --lo;
    while (hi + 1 <= box.ix1 && inside(hi + 1)) ++hi;
    if (lo < 0 || hi >= g_.nx) tz.leaves_grid = true;
    lo = std::max(lo, 0);
    hi = std::min(hi, g_.nx - 1);
    add_cells(lo, clo - 1, iy, j);
    add_cells(chi + 1, hi, iy, j);
    clo = lo;
    chi = hi;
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
      add_cells(lo, hi, iy, j);
    } else if (!split_[iy] && lo <= chi + 1 && hi >= clo - 1) {  // overlaps or touches: grow
      add_cells(lo, std::min(hi, clo - 1), iy, j);
      add_cells(std::max(lo, chi + 1), hi, iy, j);
      clo = std::min(clo, lo);
      chi = std::max(chi, hi);
    } else {
      if (!split_[iy]) {  // the cover splits: stamp what it holds, then go cell by cell
        if (stamps().size() < g_.cell_count()) stamps().assign(g_.cell_count(), 0);
        split_[iy] = 1;
        for (int ix = clo; ix <= chi; ++ix)
          stamps()[static_cast<std::size_t>(iy) * g_.nx + ix] = id_;
      }
      for (int ix = lo; ix <= hi; ++ix) {
        std::uint32_t& st = stamps()[static_cast<std::size_t>(iy) * g_.nx + ix];
        if (st == id_) continue;
        st = id_;
        add_cells(ix, ix, iy, j);
      }
    }
  }

  // Cells come in sample order, so already grouped by chunk: sort each chunk by row and column
  // (their keys are distinct), rows by counting, each row's few cells by insertion.
  void sort_chunks() {
    for (std::size_t c0 = 0; c0 < cells_.size();) {
      std::size_t c1 = c0;
      int y0 = cells_[c0].iy(), y1 = y0;
      while (c1 < cells_.size() && cells_[c1].chunk() == cells_[c0].chunk()) {
        y0 = std::min(y0, cells_[c1].iy());
        y1 = std::max(y1, cells_[c1].iy());
        ++c1;
      }
      sort_by_row(c0, c1, y0, y1);
      c0 = c1;
    }
  }

  void sort_by_row(std::size_t c0, std::size_t c1, int y0, int y1) {
    row_start_.assign(static_cast<std::size_t>(y1 - y0) + 2, 0);
    for (std::size_t k = c0; k < c1; ++k)
      ++row_start_[static_cast<std::size_t>(cells_[k].iy() - y0) + 1];
    for (std::size_t r = 1; r < row_start_.size(); ++r) row_start_[r] += row_start_[r - 1];
    sorted_.resize(c1 - c0);
    for (std::size_t k = c0; k < c1; ++k)
      sorted_[row_start_[static_cast<std::size_t>(cells_[k].iy() - y0)]++] = cells_[k];
    for (std::size_t k = 1; k < sorted_.size(); ++k) {  // rows are in place: order within each
      const ZoneCell c = sorted_[k];
      std::size_t m = k;
      while (m > 0 && sorted_[m - 1].key > c.key) {
        sorted_[m] = sorted_[m - 1];
        --m;
      }
      sorted_[m] = c;
    }
    std::copy(sorted_.begin(), sorted_.end(), cells_.begin() + static_cast<long>(c0));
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
                    static_cast<std::uint8_t>(ix0 & 63), kUnordered, 0};
        const std::size_t first = nibbles.size();
        int expect = ix0;
        while (k < cells_.size() && cells_[k].chunk() == c && cells_[k].iy() == iy &&
               cells_[k].ix() == expect && (expect >> 6) == (ix0 >> 6)) {
          nibbles.push_back(cells_[k].offset());
          ++run.len;
          ++expect;
          ++k;
        }
        run.order = run_order(nibbles.begin() + static_cast<long>(first), nibbles.end()) & 3u;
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

  // The fan's union as whole-word masks, row by row; its bounding box is the table's reach.
  void union_masks() {
    for (int iy = 0; iy < g_.ny; ++iy) {
      const std::uint64_t* row = &fan_union_[static_cast<std::size_t>(iy) * wpr_];
      int w0 = 0, w1 = wpr_ - 1;
      while (w0 < wpr_ && row[w0] == 0) ++w0;
      if (w0 == wpr_) continue;
      while (row[w1] == 0) --w1;
      t_.reach.include(w0 * 64 + __builtin_ctzll(row[w0]), iy);
      t_.reach.include(w1 * 64 + 63 - __builtin_clzll(row[w1]), iy);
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
            const std::uint64_t bits = run.mask();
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

  // Cell centres x, looked up: a row's cover ends lie in the grid and px between them, so its disk
  // reaches at most pad_ cells beyond.
  double centre_x(int ix) const { return centre_x_[static_cast<std::size_t>(ix + pad_)]; }

  const GridSpec& g_;
  const int wpr_;  // 64-bit words per row
  const double dc2_;
  ZoneTable t_;
  std::vector<std::uint64_t> fan_union_;
  std::vector<ZoneCell> cells_;   // of the current tentacle
  std::vector<ZoneCell> sorted_;  // one chunk's cells, sorted
  std::vector<std::size_t> row_start_;
  std::vector<int> cover_lo_, cover_hi_;
  std::vector<std::uint8_t> split_;
  const int pad_;
  std::vector<double> centre_x_;  // of ix in [−pad_, nx + pad_)
  std::vector<int> touched_;
  std::vector<GroupWord> words_;  // of the group chunk being merged
  std::uint32_t id_{0};           // the current tentacle's stamp

  // Per-cell stamps of split rows, kept by each thread across builds (zeroing a grid's worth
  // for every table cost as much as a small table): every tentacle takes a new id, so stale
  // stamps never match; the stamps are cleared only when the ids wrap.
  static std::vector<std::uint32_t>& stamps() {
    thread_local std::vector<std::uint32_t> s;
    return s;
  }
  static std::uint32_t next_stamp_id() {
    thread_local std::uint32_t last = 0;
    if (++last == 0) {
      std::fill(stamps().begin(), stamps().end(), 0u);
      last = 1;
    }
    return last;
  }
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

}  // namespace tentacles
