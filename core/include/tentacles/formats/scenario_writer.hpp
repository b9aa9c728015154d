// Scenario → JSON in the project's scenario format (datasets/README.md), for `generate` and for
// the world that result files carry.
#pragma once

#include <nlohmann/json.hpp>
#include <string>

#include "tentacles/sim/scenario.hpp"

namespace tentacles {

// A road from a track CSV is written as {"track_csv": track_csv} when one is named.
nlohmann::json scenario_json(const Scenario& s, const std::string& track_csv = "");

}  // namespace tentacles
