// Seeded scenarios for the studies: obstacles on a real race track, or a random winding road.
#pragma once

#include <cstdint>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

#include "tentacles/sim/simulation.hpp"

namespace tentacles::studies {

// A 620 m three-lane road whose heading wanders by seeded steps, with `obstacles` seeded circles.
Scenario random_road_scenario(std::uint64_t seed, int obstacles, double speed,
                              double duration = 0.0);
// One road of a generated suite: its difficulty drawn from the suite's seed and its index, spread
// over curvature, road width, the room beside obstacles, their number, the share that move, and
// the target speed (4-15 m/s).
struct RoadDifficulty {
  double turn{0.12};        // [rad] largest heading step every 10 m
  double half_width{5.25};  // [m] each side of the centerline
  double pass_margin{2.5};  // [m] obstacles keep this much room to the road edge, each side
  int obstacles{8};
  double moving_share{0.0};  // [-] of the obstacles, drive along the road at 1-4 m/s
  double speed{10.0};        // [m/s] initial and target speed
  std::uint64_t seed{1};     // the road's own seed (shape, obstacles)
};
RoadDifficulty road_difficulty(std::uint64_t seed, int index);
nlohmann::json to_json(const RoadDifficulty& d);
Scenario suite_road_scenario(const RoadDifficulty& d, const std::string& name);

// One gate of the gates suite: the paper's narrow gate (two blocks across a 10.5 m three-lane road,
// as narrow_gate_10mps) at a seeded speed, gap and place. The gaps span kGateGaps: from narrower
// than the clothoid zone at any speed (2·dc(v) = 3.2-4.2 m) to wider than the circular one (2·dc =
// four car widths, 7.2 m), so the data, not the draw, say which family passes.
struct GateDifficulty {
  double speed{10.0};  // [m/s] 6-15, initial and target
  double gap{4.4};     // [m] between the blocks
  double offset{0.0};  // [m] of the gap's middle from the reference, left positive
  double at{120.0};    // [m] the gate's place along the road
};
inline constexpr double kGateGaps[2] = {2.4, 8.0};  // [m]
GateDifficulty gate_difficulty(std::uint64_t seed, int index);
nlohmann::json to_json(const GateDifficulty& g);
Scenario suite_gate_scenario(const GateDifficulty& g, const std::string& name);

// A closed road from a TUMFTM CSV with `obstacles` seeded circles.
Scenario track_scenario(const std::filesystem::path& csv, const std::string& name, int obstacles,
                        std::uint64_t seed, double speed, double duration = 0.0);

// A generated scenario as a file: scenario_json() plus its provenance, with `generator` (the
// generator's name and arguments, "seed" among them) as the configuration; loading ignores it.
nlohmann::json generated_scenario_json(const Scenario& s, const nlohmann::json& generator,
                                       const std::string& track_ref = "");

}  // namespace tentacles::studies
