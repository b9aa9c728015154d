// The run viewer's files: a run's cycles (cycles.json), its page (viewer.html, the template
// studies/viewer/viewer.html with the cycles inlined) and a comparison's index (index.html).
#pragma once

#include <filesystem>
#include <nlohmann/json.hpp>

#include "tentacles/sim/scenario.hpp"
#include "tentacles/sim/simulation.hpp"

namespace tentacles::studies {

// Every planning cycle of a run recorded with SimConfig::record_cycles: its state, decision,
// fan, blocked cells and obstacles, with the world, the vehicle's footprint, the grid geometry,
// the trajectory and the metrics.
nlohmann::json cycles_json(const Scenario& s, const SimConfig& c, const RunResult& r);
// DIR/cycles.json and DIR/viewer.html (the page opens from disk and loads nothing).
void write_viewer(const std::filesystem::path& dir, const nlohmann::json& cycles);
// DIR/index.html: the runs of DIR/compare.json in a table sortable and filterable by family,
// scenario and outcome, with a link to each run's viewer where `runs_dir` (relative to DIR, ""
// for none) holds them, in run_folder's names.
void write_index(const std::filesystem::path& dir, const std::string& runs_dir);
// A run's folder name: "<scenario>_<family>", the family's '/' as '-' (circular-clothoid).
std::string run_folder(const std::string& scenario, const std::string& family);

}  // namespace tentacles::studies
