// The closed loop's configuration as JSON: the override sections a scenario file carries
// (config_sections(): "fan", "planner", "vehicle", "controller", "sensor", "prediction",
// "speed_policy", "reference_offset", "reference_window", "simulation"), and the
// resolved configuration every result records. Both come from the structs' field tables.
#pragma once

#include <nlohmann/json.hpp>
#include <set>
#include <string>

#include "tentacles/sim/simulation.hpp"

namespace tentacles {

// The section keys apply_sections() reads.
const std::set<std::string>& config_sections();

// Applies every section of the object `j` that config_sections() names onto `config`, by field
// name; other keys are left to the caller. Unknown fields are errors naming the JSON pointer.
void apply_sections(const nlohmann::json& j, const std::string& ptr, const std::string& source,
                    SimConfig& config);

// The resolved configuration: family, engine, every section's every field, and the seed.
nlohmann::json sim_config_json(const SimConfig& c);

}  // namespace tentacles
