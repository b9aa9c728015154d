// One scenario run: the closed loop (simulation.hpp), then the measures the scenario's format
// defines, added to the result as a post-run hook (CommonRoad files: their cost functions). Every
// command and study runs scenarios through here.
#pragma once

#include <memory>

#include "tentacles/sim/simulation.hpp"

namespace tentacles {

RunResult run_scenario(const Scenario& scenario, const SimConfig& config,
                       std::shared_ptr<FanTables> tables = nullptr);

// The format's measures of a finished run (nothing for the project's own JSON scenarios).
void add_format_measures(const Scenario& scenario, const SimConfig& config, RunResult& result);

}  // namespace tentacles
