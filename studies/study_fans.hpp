// The fan part of the default study: the data behind the Fig. 3-like figure and the fan table.
#pragma once

#include <filesystem>
#include <string>

#include "tentacles/planner/fan.hpp"

namespace tentacles::studies {

// Writes DIR/fans.json (four panels, both families) and DIR/fan_table.{json,md}; returns the
// markdown table.
std::string run_fan_study(const std::filesystem::path& dir, const FanParams& params);

}  // namespace tentacles::studies
