#include "study_tune_families.hpp"

#include <cstdio>

#include "external_solutions.hpp"
#include "mpi_runs.hpp"
#include "suites.hpp"
#include "tentacles/base/error.hpp"
#include "tentacles/base/io.hpp"
#include "tentacles/base/provenance.hpp"
#include "tentacles/formats/config_json.hpp"

namespace tentacles::studies {

using nlohmann::json;

namespace {

// A family's folder: its label, a zone's '/' turned '_' (circular/clothoid -> circular_clothoid).
std::string folder(const FamilySpec& f) {
  std::string s = f.label();
  for (char& ch : s)
    if (ch == '/') ch = '_';
  return s;
}

// One family's tune on the training half, from its defaults, over its own parameters.
json tune_family(const FamilySpec& family, const Paths& train, const Paths& test,
                 const SimConfig& base, const TuneOptions& options, const ScenarioLoad& root,
                 const std::filesystem::path& dir) {
  SimConfig config = base;
  family.apply(config);
  const FamilyTuning own = family_tuning(config);
  if (own.params.empty())
    throw InputError("tune --families: " + family.label() +
                     " has no parameters of its own to tune (family_tuning)");
  const TuneOutcome outcome =
      run_tuning(make_problem(own.params, "", own.bounds), train, test, config, options, root, dir);
  return {{"family", family.label()},
          {"tune", (std::filesystem::path(folder(family)) / "tune.json").string()},
          {"on_bound", outcome.on_bound}};
}

// The test half's runs of every family under its tune's best_params.json.
std::vector<CompareRun> tuned_runs(const std::vector<FamilySpec>& families, const Paths& test,
                                   const SimConfig& base, const ScenarioLoad& root, int threads,
                                   const std::filesystem::path& dir) {
  std::vector<CompareRun> out;
  for (const FamilySpec& f : families) {
    ScenarioLoad load = root;
    read_params_file((dir / folder(f) / "best_params.json").string(), load);
    std::vector<std::string> errors;  // the same files as the defaults' run reported
    const auto runs = run_comparison(test, {f}, base, load, threads, &errors);
    out.insert(out.end(), runs.begin(), runs.end());
  }
  return out;
}

// A family's successes of its runs, "k/n".
std::string success_cell(const json& outcomes, const std::string& family) {
  for (const auto& f : outcomes)
    if (f["family"] == family)
      return std::to_string(f["successes"].get<int>()) + "/" + std::to_string(f["n"].get<int>());
  return "";
}

std::string pair_cell(const json& pairs, const std::string& family) {
  for (const auto& p : pairs)
    if (p["family"] == family) {
      char b[96];
      std::snprintf(b, sizeof b, "%d better, %d worse, p = %.2g", p["better"].get<int>(),
                    p["worse"].get<int>(), p["sign_test_p"].get<double>());
      return b;
    }
  return "";
}

std::string summary_markdown(const json& summary, const std::vector<CompareRun>& defaults,
                             const std::vector<CompareRun>& tuned) {
  const json ok_default = family_outcomes(defaults), ok_tuned = family_outcomes(tuned);
  const json& pairs_default = summary["against_clothoid"]["defaults"];
  const json& pairs_tuned = summary["against_clothoid"]["tuned"];
  std::string md = "Each family tuned with " + std::to_string(summary["budget"].get<int>()) +
                   " evaluations (" + summary["algorithm"].get<std::string>() + ") on " +
                   std::to_string(summary["train"].size()) + " training files, judged on " +
                   std::to_string(summary["test"].size()) +
                   " test files (official success where the files are CommonRoad's).\n\n"
                   "| family | success, defaults | success, tuned | on a bound | vs clothoid, "
                   "defaults | vs clothoid, tuned |\n|---|---:|---:|---|---|---|\n";
  for (const auto& f : summary["families"]) {
    const std::string name = f["family"];
    std::string bound;
    for (const auto& b : f["on_bound"]) bound += (bound.empty() ? "" : ", ") + b.get<std::string>();
    md += "| " + name + " | " + success_cell(ok_default, name) + " | " +
          success_cell(ok_tuned, name) + " | " + (bound.empty() ? "none" : bound) + " | " +
          pair_cell(pairs_default, name) + " | " + pair_cell(pairs_tuned, name) + " |\n";
  }
  return md;
}

}  // namespace

std::string run_families_tuning(const std::vector<FamilySpec>& families, const Paths& train,
                                const Paths& test, const SimConfig& base,
                                const TuneOptions& options, const ScenarioLoad& root,
                                const std::filesystem::path& dir) {
  if (mpi::active())
    throw InputError("tune --families runs its comparisons with OpenMP; run it without --mpi");
  const auto names = [](const Paths& files) {
    json out = json::array();
    for (const auto& f : files) out.push_back(f.filename().string());
    return out;
  };
  json summary = {{"provenance", provenance(options.jobs, options.seed, sim_config_json(base))},
                  {"algorithm", options.algorithm},
                  {"budget", options.budget},
                  {"train", names(train)},
                  {"test", names(test)},
                  {"families", json::array()}};
  for (const FamilySpec& f : families)
    summary["families"].push_back(
        tune_family(f, train, test, base, options, root, dir / folder(f)));
  std::vector<std::string> errors;
  const auto defaults = run_comparison(test, families, base, root, options.jobs, &errors);
  write_comparison(dir / "test_default", defaults, base, options.jobs, errors);
  const auto tuned = tuned_runs(families, test, base, root, options.jobs, dir);
  write_comparison(dir / "test_tuned", tuned, base, options.jobs, errors);
  summary["load_errors"] = errors;
  summary["against_clothoid"] = {
      {"defaults", pairs_against_clothoid(defaults, options.seed, false)},
      {"tuned", pairs_against_clothoid(tuned, options.seed, false)}};
  const std::string md = summary_markdown(summary, defaults, tuned);
  write_file_atomic(dir / "families.json", summary.dump(1) + "\n");
  write_file_atomic(dir / "families.md", md);
  return md;
}

}  // namespace tentacles::studies
