// Scenario files: the project's JSON format (datasets/README.md, datasets/scenario.schema.json)
// and, by extension, CommonRoad XML. Unknown keys are errors; every error names the file, the
// JSON pointer and the value.
#pragma once

#include <filesystem>
#include <string>

#include "tentacles/scenario.hpp"
#include "tentacles/simulation.hpp"

namespace tentacles {

// Reads a scenario (.json, or CommonRoad .xml); its override sections (config_json.hpp)
// override `config` by field name. Relative paths resolve against the scenario's folder, else
// the data root ("track_csv", "map").
Scenario load_scenario(const std::filesystem::path& path, SimConfig& config,
                       const std::string& data_root_flag = "");
Scenario parse_scenario(const std::string& text, const std::string& source, SimConfig& config,
                        const std::filesystem::path& base_dir,
                        const std::string& data_root_flag = "");

}  // namespace tentacles
