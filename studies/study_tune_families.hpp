// Every family at its best: each tuned with the same budget on a training set, all then judged
// on a test set twice, with their defaults and tuned, and paired against clothoid
// (tune --families, and the default study's tune_families/).
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "study_compare.hpp"
#include "study_tune.hpp"

namespace tentacles::studies {

// Writes, under DIR:
//   <family>/       each family's tune (study_tune.hpp), its own parameters (family_tuning);
//   test_default/, test_tuned/  the comparisons on the test set (study_compare.hpp), the tuned
//                   runs under each family's best_params.json, as `simulate --params` runs it;
//   families.json, families.md  the summary: what each tune found, what sits on a bound, the
//                   test successes and the paired statistics against clothoid, both ways.
// A file that does not load is reported and left out (compare.json's load_errors). Returns the
// markdown.
std::string run_families_tuning(const std::vector<FamilySpec>& families,
                                const std::vector<std::filesystem::path>& train,
                                const std::vector<std::filesystem::path>& test,
                                const SimConfig& base, const TuneOptions& options,
                                const ScenarioLoad& data_root, const std::filesystem::path& dir);

}  // namespace tentacles::studies
