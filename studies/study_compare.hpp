// Clothoid versus circular tentacles: every scenario with every family, the metrics table, and
// the paper's three qualitative claims checked with their figures.
#pragma once

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "passability.hpp"
#include "tentacles/formats/scenario_reader.hpp"
#include "tentacles/sim/simulation.hpp"

namespace tentacles::studies {

// A compared family: the tentacles' shape, and whose dc rule classifies them (FanParams::zone).
// Written "SHAPE" or "SHAPE/ZONE": circular/clothoid is circular arcs classified with the
// clothoid's dc(v), clothoid/circular clothoids with the circular fan's 2 × width.
struct FamilySpec {
  FamilySpec(Family s, ZoneRule z = ZoneRule::own) : shape(s), zone(z) {}
  Family shape;
  ZoneRule zone;
  // Set for another planner's solution files (compare --solutions): the family's name; its runs
  // are judged from the files, never simulated.
  std::string solutions;
  // Set for an agent other than the tentacles (agents.hpp): its name.
  std::string agent;
  std::string label() const;       // "clothoid", "circular/clothoid", ..., `agent` or `solutions`
  void apply(SimConfig& c) const;  // the family's agent, shape and zone on a configuration
  bool operator<(const FamilySpec& o) const { return label() < o.label(); }
};
// SHAPE, SHAPE/ZONE or any agent's name; throws InputError, naming the text.
FamilySpec parse_family_spec(const std::string& text);

struct CompareRun {
  std::string scenario, file;
  FamilySpec family;
  RunMetrics metrics;
  Passability passable;  // of the scenario's road (passability.hpp); not known off a road
};

// Runs every (scenario, family) pair, in parallel over `threads` (OpenMP, one run a thread).
// Every file is loaded first. Without `errors` a bad file stops the batch before any run; with
// it, each bad file's message ("file: place: value") is recorded there and the rest run.
std::vector<CompareRun> run_comparison(const std::vector<std::filesystem::path>& scenarios,
                                       const std::vector<FamilySpec>& families,
                                       const SimConfig& base, const ScenarioLoad& data_root,
                                       int threads, std::vector<std::string>* errors = nullptr);

// The three claims of the paper, each with its figures, the paired statistics of its metrics
// (clothoid − circular on the comparable scenarios, statistics.hpp) and the verdict their
// bootstrap interval gives; `seed` seeds the bootstrap. Where the runs hold the ablation families
// (circular/clothoid, clothoid/circular), each claim also gets "ablation": its verdict for the
// shape at either zone and for the zone with either shape, and the factor that carries it.
nlohmann::json check_claims(const std::vector<CompareRun>& runs, std::uint64_t seed = 1);

// Per family, in the order first run: its runs, successes, collisions, success rate (Wilson
// interval) and, on roads, its passable successes and impassable safe stops (compare.json's
// "families").
nlohmann::json family_outcomes(const std::vector<CompareRun>& runs);

// Writes DIR/compare.{json,csv,md}; returns the markdown.
// `errors`: the files that did not load, listed in compare.json ("load_errors") and the markdown.
std::string write_comparison(const std::filesystem::path& dir, const std::vector<CompareRun>& runs,
                             const SimConfig& base, int threads,
                             const std::vector<std::string>& errors = {});

// Every run of a comparison again, its cycles recorded: DIR/<run_folder>/ with the run's files
// (run_output.hpp), cycles.json and viewer.html (run_viewer.hpp). Throws std::logic_error if a
// run's metrics differ from the comparison's (the loop is deterministic).
void write_compare_runs(const std::filesystem::path& dir, const std::vector<CompareRun>& runs,
                        const SimConfig& base, const ScenarioLoad& data_root, int threads);

// Scenario files from a folder (sorted) or a comma-separated list.
std::vector<std::filesystem::path> scenario_list(const std::string& arg);
std::vector<FamilySpec> family_list(const std::string& arg);

}  // namespace tentacles::studies
