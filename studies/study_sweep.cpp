#include "study_sweep.hpp"

#include <cmath>
#include <cstdio>

#include "mpi_runs.hpp"
#include "run_output.hpp"
#include "study_tune.hpp"
#include "tentacles/base/error.hpp"
#include "tentacles/base/io.hpp"
#include "tentacles/base/provenance.hpp"
#include "tentacles/formats/config_json.hpp"
#include "tentacles/formats/scenario_reader.hpp"

namespace tentacles::studies {

using nlohmann::json;

SweepAxis parse_axis(const std::string& name, const std::string& range, const std::string& flag) {
  static const std::vector<std::string> known = {"a0", "a1", "a2", "dc", "Lc", "speed"};
  if (std::find(known.begin(), known.end(), name) == known.end())
    throw InputError(flag + ": param '" + name + "' is not one of a0, a1, a2, dc, Lc, speed");
  SweepAxis a{name, 0, 0, 0};
  const auto c1 = range.find(':'), c2 = range.rfind(':');
  if (c1 == std::string::npos || c1 == c2)
    throw InputError(flag + " = '" + range + "' is not LO:HI:N");
  try {
    std::size_t used = 0;
    a.lo = std::stod(range.substr(0, c1));
    a.hi = std::stod(range.substr(c1 + 1, c2 - c1 - 1));
    a.n = std::stoi(range.substr(c2 + 1), &used);
    if (used != range.size() - c2 - 1) throw std::invalid_argument("n");
  } catch (const std::exception&) {
    throw InputError(flag + " = '" + range + "' is not LO:HI:N with numbers");
  }
  if (!std::isfinite(a.lo) || !std::isfinite(a.hi) || !(a.lo <= a.hi))
    throw InputError(flag + " = '" + range + "': needs finite LO <= HI");
  if (a.n < 1 || a.n > 200) throw InputError(flag + " = '" + range + "': N must be in [1, 200]");
  if (name == "speed" && !(a.lo >= 0 && a.hi <= 30))
    throw InputError(flag + " = '" + range + "': speeds must lie in [0, 30] m/s");
  if ((name == "dc" || name == "Lc") && !(a.lo > 0.1 && a.hi <= 10))
    throw InputError(flag + " = '" + range + "': scales must lie in (0.1, 10]");
  if (name[0] == 'a' && a.lo < 0)
    throw InputError(flag + " = '" + range + "': weights must be >= 0");
  return a;
}

std::string run_sweep(const std::vector<SweepAxis>& axes,
                      const std::vector<std::filesystem::path>& files, const SimConfig& base,
                      const ScenarioLoad& root, int jobs, const std::filesystem::path& dir,
                      bool plots) {
  const ScenarioSet set0 = load_set(files, base, root);
  const ObjectiveWeights w;
  // The swept weights replace the configured ones (normalised with the others to sum 1).
  std::string names;
  for (const auto& a : axes)
    if (a.name != "speed") names += (names.empty() ? "" : ",") + a.name;
  TuneProblem problem = names.empty() ? TuneProblem{} : make_problem(names, "");
  const int n0 = axes[0].n, n1 = axes.size() > 1 ? axes[1].n : 1;
  std::string csv =
      axes[0].name + (axes.size() > 1 ? "," + axes[1].name : "") + ",objective,failures";
  for (const auto& s : set0.scenarios) csv += "," + s.name;
  csv += "\n";
  json points = json::array();
  double best = INFINITY;
  std::string best_at;
  for (int i = 0; i < n0; ++i)
    for (int j = 0; j < n1; ++j) {
      std::vector<double> x;
      double speed = -1;
      const double v0 = axes[0].at(i), v1 = axes.size() > 1 ? axes[1].at(j) : 0.0;
      for (std::size_t k = 0; k < axes.size(); ++k) {
        const double v = k == 0 ? v0 : v1;
        if (axes[k].name == "speed")
          speed = v;
        else
          x.push_back(v);
      }
      ScenarioSet set = set0;
      if (speed >= 0)
        for (Scenario& s : set.scenarios) {
          s.target_speed = speed;
          s.ego.vx = speed;
        }
      std::vector<ScenarioTerms> terms;
      const double f = problem.params.empty() ? evaluate(TuneProblem{}, {}, set, w, jobs, terms)
                                              : evaluate(problem, x, set, w, jobs, terms);
      int failures = 0;
      for (const auto& t : terms) failures += t.penalty > 0;
      char line[128];
      std::snprintf(line, sizeof line, "%.6g%s,%.8g,%d", v0,
                    axes.size() > 1 ? ("," + std::to_string(v1)).c_str() : "", f, failures);
      csv += line;
      json terms_json = json::array();
      for (const auto& t : terms) {
        std::snprintf(line, sizeof line, ",%.8g", t.total);
        csv += line;
        terms_json.push_back(t.total);
      }
      csv += "\n";
      json pt = {
          {axes[0].name, v0}, {"objective", f}, {"failures", failures}, {"scenarios", terms_json}};
      if (axes.size() > 1) pt[axes[1].name] = v1;
      points.push_back(pt);
      if (f < best) {
        best = f;
        best_at = axes[0].name + " = " + std::to_string(v0) +
                  (axes.size() > 1 ? ", " + axes[1].name + " = " + std::to_string(v1) : "");
      }
    }
  json axes_json = json::array();
  for (const auto& a : axes)
    axes_json.push_back({{"name", a.name}, {"lo", a.lo}, {"hi", a.hi}, {"n", a.n}});
  json scen = json::array();
  for (const auto& s : set0.scenarios) scen.push_back(s.name);
  if (!mpi::is_root()) return "";  // rank 0 writes
  write_file_atomic(dir / "sweep.csv", csv);
  write_file_atomic(dir / "sweep.json",
                    json{{"provenance", provenance(jobs, base.seed, sim_config_json(base))},
                         {"axes", axes_json},
                         {"scenarios", scen},
                         {"points", points},
                         {"best", best},
                         {"best_at", best_at}}
                            .dump(1) +
                        "\n");
  if (plots) run_plot_script("plot_sweep.py", {dir.string()});
  return "sweep over " + axes_json.dump() + ": best objective " + std::to_string(best) + " at " +
         best_at + "\n";
}

}  // namespace tentacles::studies
