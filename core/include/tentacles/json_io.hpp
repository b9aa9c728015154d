// JSON forms of the core types, in one place.
#pragma once

#include <nlohmann/json.hpp>

#include "tentacles/fan.hpp"

namespace tentacles {

// The nine fan parameters the `fan` command reports.
nlohmann::json fan_params_json(const FanParams& p);
// Every fan parameter (result files record the full resolved configuration).
nlohmann::json fan_params_full_json(const FanParams& p);
// The fan as `tentacles fan --json` prints it, points every `step` m.
nlohmann::json fan_json(const Fan& fan, const FanParams& p, double step);

}  // namespace tentacles
