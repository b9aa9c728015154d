// Another planner's CommonRoad solution files as one more family of a comparison (compare
// --solutions NAME=DIR): each file judged by CommonRoad's checks (commonroad_check.hpp), and
// measured from its states as the loop's own runs are, so the same tables and paired statistics
// take it.
#pragma once

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "study_compare.hpp"

namespace tentacles::studies {

struct SolutionSet {
  std::string name;  // the family's label
  std::filesystem::path dir;
};

// "NAME=DIR". Throws InputError for another form, a NAME that is a built-in family's, or a DIR
// that is not a folder.
SolutionSet parse_solution_set(const std::string& arg);

// One run per CommonRoad scenario of `scenarios`: its solution in the set's folder (any .xml there
// whose benchmark id names the scenario) judged and measured. A scenario without a solution is a
// run that failed ("no solution file"). A file that does not read, or a second solution for one
// scenario, is reported in `errors` and left out; files that are not CommonRoad scenarios are
// skipped.
std::vector<CompareRun> judge_solution_set(const SolutionSet& set,
                                           const std::vector<std::filesystem::path>& scenarios,
                                           const ScenarioLoad& load,
                                           std::vector<std::string>& errors);

// Each family (with `solutions_only`, each external one) against the clothoid runs on the
// scenarios both hold: the paired differences of success (1 valid, 0 not; family − clothoid),
// their median, bootstrap interval and sign test. Empty without such a family or without clothoid.
nlohmann::json pairs_against_clothoid(const std::vector<CompareRun>& runs, std::uint64_t seed,
                                      bool solutions_only);

}  // namespace tentacles::studies
