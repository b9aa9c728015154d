// Tentacle classification (§II-C): the zone of a tentacle is every cell whose centre lies within
// dc of one of its sample points; its obstacle distance is the smallest arc length of a sample
// point with a blocked cell (occupied or unknown) in that disk; it is navigable when there is
// none, or when that distance is at least Lc.
#pragma once

#include <optional>
#include <vector>

#include "tentacles/clothoid.hpp"
#include "tentacles/fan.hpp"
#include "tentacles/grid.hpp"

namespace tentacles {

struct Classification {
  std::optional<double> obstacle_distance;  // [m] arc length; none when the zone is clear
  bool navigable{true};
  bool leaves_grid{false};  // part of the zone lies outside the grid (those cells are skipped)
};

// Samples every tentacle every `step` m (the last sample at its end).
std::vector<SampledPath> sample_fan(const Fan& fan, double step);

bool is_navigable(const std::optional<double>& obstacle_distance, double collision_distance);

// The reference engine: for each sample point in order of arc length, walk the cells of the disk
// of radius dc around it and stop at the first blocked cell. No precomputation at all.
std::vector<Classification> classify_reference(const std::vector<SampledPath>& samples, double dc,
                                               double collision_distance, const BitGrid& grid);

}  // namespace tentacles
