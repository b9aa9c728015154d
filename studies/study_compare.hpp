// Clothoid versus circular tentacles: every scenario with every family, the metrics table, and
// the paper's three qualitative claims checked with their figures.
#pragma once

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "tentacles/scenario_reader.hpp"
#include "tentacles/simulation.hpp"

namespace tentacles::studies {

struct CompareRun {
  std::string scenario, file;
  Family family;
  RunMetrics metrics;
};

// Runs every (scenario, family) pair, in parallel over `threads` (OpenMP, one run a thread).
std::vector<CompareRun> run_comparison(const std::vector<std::filesystem::path>& scenarios,
                                       const std::vector<Family>& families, const SimConfig& base,
                                       const ScenarioLoad& data_root, int threads);

// The three claims of the paper, each with its figures and a verdict.
nlohmann::json check_claims(const std::vector<CompareRun>& runs);

// Writes DIR/compare.{json,csv,md}; returns the markdown.
std::string write_comparison(const std::filesystem::path& dir, const std::vector<CompareRun>& runs,
                             const SimConfig& base, int threads);

// Scenario files from a folder (sorted) or a comma-separated list.
std::vector<std::filesystem::path> scenario_list(const std::string& arg);
std::vector<Family> family_list(const std::string& arg);

}  // namespace tentacles::studies
