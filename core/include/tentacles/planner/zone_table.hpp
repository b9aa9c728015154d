// The precomputed classification zones of one fan over one grid geometry: the form the table
// engines check. Every cell of a tentacle's zone is stored once, in the chunk of 16 samples whose
// sample first reaches it, as runs of bits inside one 64-bit word of a grid row, with a 4-bit
// offset per cell naming that sample. Checking a chunk's runs against the bit grid finds whether
// the chunk holds the first obstacle; the offsets of the hit bits then give its exact arc length,
// the same sample the reference engine finds. The union of all zones of the fan is also stored as
// whole-word row masks, so that a grid with nothing in the fan's reach is cleared in one pass.
#pragma once

#include <cstdint>
#include <vector>

#include "tentacles/perception/grid.hpp"
#include "tentacles/planner/classify.hpp"
#include "tentacles/planner/fan.hpp"

namespace tentacles {

inline constexpr int kChunkSamples = 16;  // samples per chunk: offsets fit in 4 bits

// How a run's cell offsets go along it (bit 0 first): when they never fall (rise), the least
// offset among any hit cells is the first (last) hit cell's, with no look at the others.
enum RunOrder : std::uint8_t { kUnordered = 0, kAscending = 1, kDescending = 2 };

// Packed to 5 bytes: runs are half of the tables' memory (x86 reads the unaligned row freely).
struct __attribute__((packed)) ZoneRun {
  std::uint16_t row;       // grid row iy
  std::uint8_t word;       // word index in the row
  std::uint8_t bit : 6;    // first bit
  std::uint8_t order : 2;  // RunOrder of its offsets
  std::uint8_t len;        // number of cells, 1..64 − bit

  // Its cells as low bits (bit 0 the first), before the shift by `bit`.
  std::uint64_t mask() const {
    return len == 64 ? ~std::uint64_t(0) : (std::uint64_t(1) << len) - 1;
  }
};
static_assert(sizeof(ZoneRun) == 5);

struct ZoneChunk {
  std::uint32_t first_run;   // index into ZoneTable::runs
  std::uint32_t first_cell;  // index of its first cell's offset nibble
  std::uint16_t run_count;
  std::uint16_t first_sample;  // sample index of offset 0
};

struct TentacleZone {
  std::uint32_t first_chunk{0};
  std::uint32_t chunk_count{0};
  std::uint32_t sample_count{0};  // samples every step; the last one at `length`
  bool leaves_grid{false};
};

// Whole-word masks of one grid row: words [word0, word0 + count) with masks[mask_index ...].
struct UnionRow {
  std::uint16_t row;
  std::uint16_t word0;
  std::uint16_t count;
  std::uint32_t mask_index;
};

// Adjacent tentacles' zones merged chunk by chunk, kGroupTentacles a group: one pass over a
// group's chunk clears that chunk for all of its tentacles, which in a cluttered grid is most
// chunks. The merge is a superset of each member's chunk, so a member's own runs are read only
// where the group's chunk holds a blocked cell, and the first hit found is the same.
inline constexpr int kGroupTentacles = 8;

struct __attribute__((packed)) GroupWord {  // the union of a row word's runs in one group chunk
  std::uint64_t mask;
  std::uint16_t row;
  std::uint8_t word;
};
static_assert(sizeof(GroupWord) == 11);

struct GroupChunk {
  std::uint32_t first_word;  // index into ZoneTable::group_words
  std::uint16_t word_count;
  std::uint16_t first_sample;  // the members' chunks with this first sample
};

struct TentacleGroup {
  std::uint32_t first_tentacle, count;  // stored tentacle indices
  std::uint32_t first_chunk, chunk_count;
};

struct ZoneTable {
  double step{0.25};  // sample spacing [m]
  double dc{0.0};     // [m]
  std::vector<TentacleZone> tentacles;
  std::vector<ZoneChunk> chunks;
  std::vector<ZoneRun> runs;
  std::vector<std::uint8_t> offsets;  // two 4-bit offsets a byte, cell k in byte k/2
  std::vector<UnionRow> union_rows;
  std::vector<std::uint64_t> union_masks;
  std::vector<TentacleGroup> groups;
  std::vector<GroupChunk> group_chunks;
  std::vector<GroupWord> group_words;
  CellBox reach;  // the bounding box of every zone cell: all a check reads of the grid

  std::size_t bytes() const;
  // Arc length of sample j of tentacle t (j·step, the last sample exactly at the end).
  double sample_s(const TentacleZone& t, std::uint32_t j, double length) const {
    return j + 1 == t.sample_count ? length : j * step;
  }
  std::uint8_t offset(std::uint32_t cell) const {
    return (offsets[cell >> 1] >> ((cell & 1) * 4)) & 15;
  }
};

// Builds the zones of `fan` sampled every `step` m, for grids of geometry `spec`.
ZoneTable build_zone_table(const Fan& fan, double step, const GridSpec& spec);

// How a table is read: directly, or mirrored in y (row iy read as ny − 1 − iy, tentacle i as
// count − 1 − i), which serves the fan at −δ0 from the table of +δ0.
struct TableView {
  const ZoneTable* table;
  bool mirrored;

  CellBox reach(const GridSpec& grid) const;  // the table's reach, as this view reads it
};

// Per-cell checks over the table's runs, no SIMD, no union pass: the `scalar` engine.
std::vector<Classification> classify_table_scalar(const TableView& view, const Fan& fan,
                                                  const BitGrid& grid);

// Word-mask checks: the union pass (AVX-512, AVX2 or portable, by simd_level()), then group
// by group, chunk by chunk, the group's merged words, and only under a hit the members' own runs
// with their exact offsets; OpenMP across groups when `threads` > 1 and the union pass found
// something. The `fast` engine.
std::vector<Classification> classify_table_fast(const TableView& view, const Fan& fan,
                                                const BitGrid& grid, int threads);

}  // namespace tentacles
