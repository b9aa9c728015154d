#include "tentacles/grid.hpp"

#include <algorithm>

#include "tentacles/error.hpp"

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

OccupancyGrid::OccupancyGrid(const GridSpec& s, Cell fill) : spec(s) {
  validate(spec);
  cells.assign(spec.cell_count(), fill);
}

std::size_t OccupancyGrid::count(Cell c) const {
  return static_cast<std::size_t>(std::count(cells.begin(), cells.end(), c));
}

BitGrid pack(const OccupancyGrid& grid) {
  BitGrid bits;
  bits.spec = grid.spec;
  bits.words_per_row = (grid.spec.nx + 63) / 64;
  bits.words.assign(static_cast<std::size_t>(bits.words_per_row) * grid.spec.ny, 0);
  for (int iy = 0; iy < grid.spec.ny; ++iy) {
    const Cell* row = &grid.cells[static_cast<std::size_t>(iy) * grid.spec.nx];
    std::uint64_t* out = &bits.words[static_cast<std::size_t>(iy) * bits.words_per_row];
    for (int ix = 0; ix < grid.spec.nx; ++ix)
      if (row[ix] != Cell::free) out[ix >> 6] |= std::uint64_t(1) << (ix & 63);
  }
  return bits;
}

}  // namespace tentacles
