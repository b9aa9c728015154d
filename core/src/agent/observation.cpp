#include "tentacles/agent/observation.hpp"

#include <algorithm>

namespace tentacles {

FixedGrid::FixedGrid(OccupancyGrid grid) : sensed_(std::move(grid)), grid_(sensed_) {}

OccupancyGrid& FixedGrid::sense(const CellBox& region) {
  if (!handed_) {  // the first call hands over every cell
    handed_ = true;
    filled_ = CellBox::all(sensed_.spec);
    return grid_;
  }
  // The agent draws only inside the region it asked for: the last one's cells are restored.
  const std::size_t nx = static_cast<std::size_t>(sensed_.spec.nx);
  for (int iy = filled_.iy0; iy <= filled_.iy1; ++iy) {
    const std::size_t row = static_cast<std::size_t>(iy) * nx;
    std::copy(sensed_.cells.begin() + row + filled_.ix0,
              sensed_.cells.begin() + row + filled_.ix1 + 1,
              grid_.cells.begin() + row + filled_.ix0);
  }
  filled_ = region.clipped(sensed_.spec);
  return grid_;
}

}  // namespace tentacles
