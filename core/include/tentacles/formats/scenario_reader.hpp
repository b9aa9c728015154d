// Scenario files: the project's JSON format (datasets/README.md, datasets/scenario.schema.json)
// and, by extension, CommonRoad XML. Unknown keys are errors; every error names the file, the
// JSON pointer and the value.
#pragma once

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

#include "tentacles/sim/scenario.hpp"
#include "tentacles/sim/simulation.hpp"

namespace tentacles {

// How scenario files are read: where the datasets are, and a params file whose sections
// (config_json.hpp) apply on top of each scenario's own overrides.
struct ScenarioLoad {
  ScenarioLoad(std::string data_root_flag = "") : data_root(std::move(data_root_flag)) {}
  ScenarioLoad(const char* data_root_flag) : data_root(data_root_flag) {}
  std::string data_root;    // the --data-root flag (else the environment, else the default)
  std::string params_file;  // empty: none
  nlohmann::json params;    // its sections
};

// Reads a params file (a JSON object of override sections; unknown keys and values that break a
// field's rule are errors naming the file and the JSON pointer) into `load`.
void read_params_file(const std::string& path, ScenarioLoad& load);
// The same from a params file's text; `source` names it in errors (the Python module's dicts).
void read_params_text(const std::string& text, const std::string& source, ScenarioLoad& load);
// Applies load's params on top of `config`, as load_scenario does for the scenario named.
void apply_params(const ScenarioLoad& load, const std::string& scenario, SimConfig& config);

// Reads a scenario (.json, or CommonRoad .xml); its override sections (config_json.hpp)
// override `config` by field name, then the params file's. Relative paths resolve against the
// scenario's folder, else the data root ("track_csv", "map").
Scenario load_scenario(const std::filesystem::path& path, SimConfig& config,
                       const ScenarioLoad& load = {});
Scenario parse_scenario(const std::string& text, const std::string& source, SimConfig& config,
                        const std::filesystem::path& base_dir,
                        const std::string& data_root_flag = "");

}  // namespace tentacles
