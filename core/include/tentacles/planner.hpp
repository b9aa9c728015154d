// One planning cycle: fan → classification → critics → selection.
#pragma once

#include <string>

#include "tentacles/fan.hpp"
#include "tentacles/grid.hpp"
#include "tentacles/planner_params.hpp"
#include "tentacles/select.hpp"

namespace tentacles {

enum class Engine { reference, scalar, fast };
Engine parse_engine(const std::string& name);
std::string to_string(Engine engine);

// The reference engine, literally: sample the fan, walk each sample's disk, score, select.
Decision plan_reference(const Fan& fan, const BitGrid& grid, const ReferencePath& reference,
                        const PlannerParams& params);

}  // namespace tentacles
