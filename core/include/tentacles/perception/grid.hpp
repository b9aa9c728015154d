// The occupancy grid (paper §II-A) and the bit-packed copy the planner reads.
//
// Axis convention: the grid lies in the vehicle frame (x forward, y left). Cell (ix, iy) covers
// [origin_x + ix·res, origin_x + (ix+1)·res) × [origin_y + iy·res, origin_y + (iy+1)·res); its
// centre is at origin + (i + 0.5)·res. Storage is row-major by iy: index = iy·nx + ix. An
// ego-centred grid puts the centre of gravity at the grid centre: origin = −(n·res)/2.
//
// Cells outside the grid are outside what the sensor saw and take no part in classification:
// they are skipped, never counted as obstacles, and a tentacle whose zone reaches them is
// reported as leaving the grid.
#pragma once

#include <cstdint>
#include <vector>

namespace tentacles {

enum class Cell : std::uint8_t { free = 0, occupied = 1, unknown = 2 };

struct GridSpec {
  int nx{800};
  int ny{800};
  double resolution{0.25};  // [m] cell side
  double origin_x{-100.0};  // [m] lower-left corner of cell (0, 0) in the vehicle frame
  double origin_y{-100.0};  // [m]

  // The paper's simulation grid (800 × 800 of 0.25 m) and experimental grid (400 × 400).
  static GridSpec ego_centred(int nx, int ny, double resolution);
  static GridSpec paper_simulation() { return ego_centred(800, 800, 0.25); }
  static GridSpec paper_experiment() { return ego_centred(400, 400, 0.25); }

  double centre_x(int ix) const { return origin_x + (ix + 0.5) * resolution; }
  double centre_y(int iy) const { return origin_y + (iy + 0.5) * resolution; }
  bool contains(int ix, int iy) const { return ix >= 0 && iy >= 0 && ix < nx && iy < ny; }
  std::size_t cell_count() const { return static_cast<std::size_t>(nx) * ny; }
};

// An inclusive rectangle of cells [ix0, ix1] × [iy0, iy1]; empty when ix0 > ix1 or iy0 > iy1.
// The planner reports the cells a cycle reads as one, so that the world is rasterised there only.
struct CellBox {
  int ix0{0}, iy0{0}, ix1{-1}, iy1{-1};

  static CellBox all(const GridSpec& s) { return {0, 0, s.nx - 1, s.ny - 1}; }
  bool empty() const { return ix0 > ix1 || iy0 > iy1; }
  bool contains(int ix, int iy) const { return ix >= ix0 && ix <= ix1 && iy >= iy0 && iy <= iy1; }
  void include(int ix, int iy);              // grows to hold the cell
  void include(const CellBox& b);            // grows to hold b
  CellBox clipped(const GridSpec& s) const;  // the part inside the grid
};

// Refuses sizes and resolutions that are not finite, not positive, or too large to hold
// (more than kMaxGridCells cells).
inline constexpr std::size_t kMaxGridCells = std::size_t(1) << 26;  // 67 M cells, 8192²
void validate(const GridSpec& spec);

struct OccupancyGrid {
  GridSpec spec;
  std::vector<Cell> cells;  // row-major by iy

  OccupancyGrid() = default;
  OccupancyGrid(const GridSpec& s, Cell fill);

  Cell at(int ix, int iy) const { return cells[static_cast<std::size_t>(iy) * spec.nx + ix]; }
  Cell& at(int ix, int iy) { return cells[static_cast<std::size_t>(iy) * spec.nx + ix]; }
  std::size_t count(Cell c) const;
};

// 1 bit a cell, set for occupied and unknown (unknown counts as occupied). Row iy holds
// words_per_row 64-bit words; bit ix % 64 of word ix / 64 is cell ix. Padding bits are 0.
struct BitGrid {
  GridSpec spec;
  int words_per_row{0};
  std::vector<std::uint64_t> words;

  bool blocked(int ix, int iy) const {
    return (words[static_cast<std::size_t>(iy) * words_per_row + (ix >> 6)] >> (ix & 63)) & 1u;
  }
  // Whether any of cells [ix0, ix1] of row iy is blocked (ix0 > ix1: none), a word at a time.
  bool any_blocked(int iy, int ix0, int ix1) const;
};

BitGrid pack(const OccupancyGrid& grid);  // SIMD kernel chosen at run time
// Packs rows [iy0, iy1] of `grid` into `bits` (packed from a grid of the same spec), the other
// rows left as they are: a loop whose grid changed inside a box only repacks the box's rows.
void repack_rows(const OccupancyGrid& grid, int iy0, int iy1, BitGrid& bits);
BitGrid pack_portable(const OccupancyGrid& grid);  // the plain loop, for tests

}  // namespace tentacles
