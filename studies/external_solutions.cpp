#include "external_solutions.hpp"

#include <algorithm>
#include <cmath>
#include <map>

#include "statistics.hpp"
#include "tentacles/base/error.hpp"
#include "tentacles/formats/commonroad.hpp"
#include "tentacles/formats/commonroad_check.hpp"
#include "tentacles/formats/commonroad_vehicle.hpp"
#include "tentacles/sim/collision.hpp"

namespace tentacles::studies {

namespace fs = std::filesystem;
using nlohmann::json;

SolutionSet parse_solution_set(const std::string& arg) {
  const auto eq = arg.find('=');
  if (eq == std::string::npos || eq == 0 || eq + 1 == arg.size())
    throw InputError("--solutions \"" + printable(arg) + "\" is not NAME=DIR");
  SolutionSet s{arg.substr(0, eq), arg.substr(eq + 1)};
  bool builtin = true;
  try {
    (void)parse_family_spec(s.name);
  } catch (const InputError&) {
    builtin = false;
  }
  if (builtin) throw InputError("--solutions " + s.name + ": the name of a built-in family");
  if (!fs::is_directory(s.dir))
    throw InputError("--solutions " + s.name + "=" + s.dir.string() + ": not a folder");
  return s;
}

namespace {

// The set's solutions by scenario id; a file that does not read is an error, and so is a second
// solution for one scenario.
std::map<std::string, CommonRoadSolution> index_solutions(const SolutionSet& set,
                                                          std::vector<std::string>& errors) {
  std::vector<fs::path> files;
  for (const auto& e : fs::directory_iterator(set.dir))
    if (e.path().extension() == ".xml") files.push_back(e.path());
  std::sort(files.begin(), files.end());
  std::map<std::string, CommonRoadSolution> out;
  for (const fs::path& f : files) {
    try {
      CommonRoadSolution s = load_commonroad_solution(f);
      const std::string id = s.scenario_id;
      if (!out.emplace(id, std::move(s)).second)
        throw InputError(f.string() + ": a second solution for " + id +
                         " (the first: " + out.at(id).source + ")");
    } catch (const InputError& e) {
      errors.push_back(set.name + ": " + e.what());
    }
  }
  return out;
}

double rms(const std::vector<double>& v) {
  double s = 0.0;
  for (const double x : v) s += x * x;
  return v.empty() ? 0.0 : std::sqrt(s / static_cast<double>(v.size()));
}

double max_abs(const std::vector<double>& v) {
  double m = 0.0;
  for (const double x : v) m = std::max(m, std::abs(x));
  return m;
}

// The motion measures the loop's runs have, from the states at the time steps.
void measure_states(const Scenario& sc, const std::vector<KsSolutionState>& st,
                    const VehicleParams& p, double dt, RunMetrics& m) {
  const Polyline ref(sc.reference.points);
  std::vector<double> steer, steer_rate, accel, jerk, yaw, lateral, error;
  for (std::size_t k = 0; k < st.size(); ++k) {
    const KsSolutionState& s = st[k];
    steer.push_back(s.steer);
    yaw.push_back(s.v * std::tan(s.steer) / p.wheelbase());
    lateral.push_back(s.v * yaw.back());
    error.push_back(ref.project({s.x, s.y}).distance);
    const double t = s.time_step * dt;
    const std::vector<Vec2> rect = footprint(p, {s.x, s.y, s.psi});
    for (const Obstacle& o : sc.world.obstacles)
      if (obstacle_at_step(o, t, dt))
        m.min_clearance = std::min(m.min_clearance, footprint_distance(rect, o.snapshot(t)));
    if (k == 0) continue;
    m.distance += std::hypot(s.x - st[k - 1].x, s.y - st[k - 1].y);
    steer_rate.push_back((s.steer - st[k - 1].steer) / dt);
    accel.push_back((s.v - st[k - 1].v) / dt);
    if (accel.size() > 1) jerk.push_back((accel.back() - accel[accel.size() - 2]) / dt);
  }
  m.time = st.back().time_step * dt;
  m.rms_steer = rms(steer);
  m.rms_steering_rate = rms(steer_rate);
  m.rms_accel = rms(accel);
  m.rms_jerk = rms(jerk);
  m.rms_yaw_rate = rms(yaw);
  m.max_yaw_rate = max_abs(yaw);
  m.max_lateral_accel = max_abs(lateral);
  m.rms_lateral_error = rms(error);
  m.max_lateral_error = max_abs(error);
}

RunMetrics solution_metrics(const Scenario& sc, const CommonRoadSolution& s) {
  RunMetrics m;
  const double dt = sc.commonroad->dt;
  const SolutionVerdict v = check_solution(sc, s);
  record_verdict(v, m);
  m.has_goal = true;
  m.goal_reached = m.completed = v.check("goal_reached").passed;
  if (m.goal_reached) m.goal_time = v.goal_step * dt;
  for (const char* name : {"obstacle_collision", "boundary_collision"}) {
    const CheckVerdict& c = v.check(name);
    if (c.passed || m.collision) continue;
    m.collision = true;
    m.collision_with = c.name == "boundary_collision" ? "road edge" : c.detail;
    m.collision_time = c.first_failing_step * dt;
  }
  measure_states(sc, s.states, commonroad_vehicle(s.vehicle_type), dt, m);
  return m;
}

RunMetrics missing_solution() {
  RunMetrics m;
  m.official = true;
  m.official_failed = "no solution file";
  m.has_goal = true;
  return m;
}

}  // namespace

std::vector<CompareRun> judge_solution_set(const SolutionSet& set,
                                           const std::vector<fs::path>& scenarios,
                                           const ScenarioLoad& load,
                                           std::vector<std::string>& errors) {
  const std::map<std::string, CommonRoadSolution> solutions = index_solutions(set, errors);
  FamilySpec family(Family::clothoid);
  family.solutions = set.name;
  std::vector<CompareRun> out;
  for (const fs::path& file : scenarios) {
    if (file.extension() != ".xml") continue;
    try {
      SimConfig c;
      const Scenario sc = load_scenario(file, c, load);
      const auto it = solutions.find(sc.commonroad->benchmark_id);
      out.push_back(
          {sc.name, file.string(), family,
           it == solutions.end() ? missing_solution() : solution_metrics(sc, it->second)});
    } catch (const InputError& e) {
      errors.push_back(set.name + ": " + e.what());
    }
  }
  return out;
}

json pairs_against_clothoid(const std::vector<CompareRun>& runs, std::uint64_t seed,
                            bool solutions_only) {
  std::map<std::string, std::map<std::string, const CompareRun*>> by;  // family -> scenario
  for (const CompareRun& r : runs) by[r.family.label()][r.scenario] = &r;
  json out = json::array();
  for (const CompareRun& r : runs) {
    if ((solutions_only && r.family.solutions.empty()) || r.family.label() == "clothoid" ||
        by.count("clothoid") == 0)
      continue;
    if (std::any_of(out.begin(), out.end(),
                    [&](const json& e) { return e["family"] == r.family.label(); }))
      continue;
    std::vector<double> d;
    for (const auto& [scenario, ext] : by[r.family.label()])
      if (const auto c = by["clothoid"].find(scenario); c != by["clothoid"].end())
        d.push_back(double(ext->metrics.success()) - double(c->second->metrics.success()));
    const PairedSummary s = summarize_pairs(d, seed);
    out.push_back({{"family", r.family.label()},
                   {"against", "clothoid"},
                   {"metric", "success (1 valid, 0 not)"},
                   {"pairs", s.n},
                   {"better", s.positive},
                   {"worse", s.negative},
                   {"ties", s.ties},
                   {"median", s.median},
                   {"bootstrap_95", {s.interval.lo, s.interval.hi}},
                   {"sign_test_p", s.sign_p}});
  }
  return out;
}

}  // namespace tentacles::studies
