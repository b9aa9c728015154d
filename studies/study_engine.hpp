// The engine part of the default study: table memory and build time, and the geometric error of
// planning from the nearest bin instead of the exact state.
#pragma once

#include <filesystem>

#include "tentacles/planner/fan.hpp"

namespace tentacles::studies {

// Writes DIR/tables.json; returns a markdown summary.
std::string run_engine_study(const std::filesystem::path& dir, const FanParams& params);

// The largest lateral deviation [m] of the nearest-bin fan from the exact fan at (v, δ0): for
// every tentacle, the distance of each exact sample to the same-index binned tentacle.
double binned_fan_error(const FanParams& params, double speed, double steer, double bin_speed,
                        double bin_steer);

}  // namespace tentacles::studies
