// Seeded scenarios for the studies: obstacles on a real race track, or a random winding road.
#pragma once

#include <cstdint>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

#include "tentacles/simulation.hpp"

namespace tentacles::studies {

// A 620 m three-lane road whose heading wanders by seeded steps, with `obstacles` seeded circles.
Scenario random_road_scenario(std::uint64_t seed, int obstacles, double speed,
                              double duration = 0.0);
// A closed road from a TUMFTM CSV with `obstacles` seeded circles.
Scenario track_scenario(const std::filesystem::path& csv, const std::string& name, int obstacles,
                        std::uint64_t seed, double speed, double duration = 0.0);

// A generated scenario as a file: scenario_json() plus its provenance, with `generator` (the
// generator's name and arguments, "seed" among them) as the configuration; loading ignores it.
nlohmann::json generated_scenario_json(const Scenario& s, const nlohmann::json& generator,
                                       const std::string& track_ref = "");

}  // namespace tentacles::studies
