// Scenario files (JSON): the format of datasets/README.md and datasets/scenario.schema.json.
// Unknown keys are errors; every error names the file, the JSON pointer and the value.
#pragma once

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

#include "tentacles/simulation.hpp"

namespace tentacles {

// Reads a scenario; its "sensor", "planner", "vehicle", "controller" and "fan" objects override
// `config` by name. Relative paths resolve against the scenario's folder, dataset paths
// ("track_csv") against the data root.
Scenario load_scenario(const std::filesystem::path& path, SimConfig& config,
                       const std::string& data_root_flag = "");
Scenario parse_scenario(const std::string& text, const std::string& source, SimConfig& config,
                        const std::filesystem::path& base_dir,
                        const std::string& data_root_flag = "");

// A closed road from a TUMFTM race-track CSV: "# x_m,y_m,w_tr_right_m,w_tr_left_m".
Road read_track_csv(const std::filesystem::path& path);

// Scenario ↔ JSON, for `generate` and for result files.
nlohmann::json scenario_json(const Scenario& s, const std::string& track_csv = "");

// Parses JSON text, refusing duplicate keys; errors name the source and the position.
nlohmann::json parse_json_strict(const std::string& text, const std::string& source);

// One place for every override field: apply `j` (an object) onto the structs, by name.
void apply_overrides(const nlohmann::json& j, const std::string& pointer, const std::string& source,
                     FanParams& p);
void apply_overrides(const nlohmann::json& j, const std::string& pointer, const std::string& source,
                     PlannerParams& p);
void apply_overrides(const nlohmann::json& j, const std::string& pointer, const std::string& source,
                     VehicleParams& p);
void apply_overrides(const nlohmann::json& j, const std::string& pointer, const std::string& source,
                     ControllerParams& p);
void apply_overrides(const nlohmann::json& j, const std::string& pointer, const std::string& source,
                     SensorParams& p);

nlohmann::json sim_config_json(const SimConfig& c);

// The zone tables a configuration's planner reads; runs whose configurations have the same key
// (family, fan, sample step, grid, bins) may share one set (null for the reference engine).
std::string tables_key(const SimConfig& c);
std::shared_ptr<FanTables> make_tables(const SimConfig& c);

}  // namespace tentacles
