// JSON forms of the core types, in one place.
#pragma once

#include <nlohmann/json.hpp>

#include "tentacles/perception/grid.hpp"
#include "tentacles/perception/point_cloud.hpp"
#include "tentacles/planner/fan.hpp"
#include "tentacles/planner/planner_params.hpp"
#include "tentacles/planner/select.hpp"

namespace tentacles {

// Every fan parameter (from its field table).
nlohmann::json fan_params_json(const FanParams& p);
// The fan as `tentacles fan --json` prints it, points every `step` m.
nlohmann::json fan_json(const Fan& fan, const FanParams& p, double step);

// The decision as `tentacles plan --json` prints it: the keys, plus every critic's raw and
// weighted score for each tentacle.
nlohmann::json decision_json(const Fan& fan, const Decision& d, const std::string& engine);
nlohmann::json planner_params_json(const PlannerParams& p);
// {"nx", "ny", "resolution", "origin_x", "origin_y"}.
nlohmann::json grid_spec_json(const GridSpec& g);
nlohmann::json cloud_params_json(const CloudParams& p);

}  // namespace tentacles
