#include "study_tune.hpp"

#include <omp.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <exception>
#include <fstream>
#include <map>
#include <nlopt.hpp>
#include <sstream>

#include "mpi_runs.hpp"
#include "run_jobs.hpp"
#include "run_output.hpp"
#include "tentacles/base/csv.hpp"
#include "tentacles/base/data_root.hpp"
#include "tentacles/base/error.hpp"
#include "tentacles/base/io.hpp"
#include "tentacles/base/provenance.hpp"
#include "tentacles/formats/config_json.hpp"
#include "tentacles/formats/scenario_reader.hpp"
#include "tentacles/sim/agents.hpp"

namespace tentacles::studies {

using nlohmann::json;

ScenarioTerms scenario_objective(const RunMetrics& m, double duration, const ObjectiveWeights& w) {
  ScenarioTerms t{};
  t.penalty = m.success() ? 0.0 : w.failure_penalty;
  t.lateral_error = w.lateral_error * m.rms_lateral_error;
  t.steer = w.steer * m.rms_steer;
  t.steer_rate = w.steer_rate * m.rms_steering_rate;
  t.accel = w.accel * m.rms_accel;
  t.jerk = w.jerk * m.rms_jerk;
  t.time = w.time * m.time / duration;
  t.total = t.penalty + t.lateral_error + t.steer + t.steer_rate + t.accel + t.jerk + t.time;
  return t;
}

namespace {

// A params section's field by name, "section.field", set on a configuration as a params file's
// override would set it (its rule checked).
void set_field(const std::string& name, double value, SimConfig& c) {
  const auto dot = name.find('.');
  apply_sections(json{{name.substr(0, dot), {{name.substr(dot + 1), value}}}}, "", "tune", c);
}

// A "section.field" parameter: a real-valued field of a params section, from its default value,
// between 0 (a tenth of the default where the field's rule wants it positive) and twice the
// default (1 from a default of 0), unless --bounds says otherwise.
TuneParam field_param(const std::string& name) {
  const auto dot = name.find('.');
  const json defaults = sim_config_json(SimConfig{});
  const std::string section = name.substr(0, dot), key = name.substr(dot + 1);
  const json* v = nullptr;
  if (config_sections().count(section) && section != "simulation" && defaults.contains(section) &&
      defaults[section].contains(key))
    v = &defaults[section][key];
  if (!v || !v->is_number_float())
    throw InputError("params: '" + name + "' is not a real-valued field of a params section");
  const double start = v->get<double>();
  double lower = std::min(0.0, 2.0 * start);
  try {
    SimConfig probe;
    set_field(name, lower, probe);
  } catch (const InputError&) {
    lower = 0.1 * start;
  }
  return {name, lower, start > 0.0 ? 2.0 * start : 1.0, start};
}

bool tentacle_param(const std::string& name) {
  return name.find('.') == std::string::npos;
}

bool weight_param(const std::string& name) {  // a0, a1, a2: normalised together
  return tentacle_param(name) && name.size() == 2 && name[0] == 'a';
}

}  // namespace

SimConfig TuneProblem::configure(const SimConfig& base, const std::vector<double>& x) const {
  SimConfig c = base;
  double a[3] = {c.planner.a0, c.planner.a1, c.planner.a2};
  bool weights = false;
  for (std::size_t i = 0; i < params.size(); ++i) {
    const std::string& n = params[i].name;
    if (n == "a0")
      a[0] = x[i], weights = true;
    else if (n == "a1")
      a[1] = x[i], weights = true;
    else if (n == "a2")
      a[2] = x[i], weights = true;
    else if (n == "dc")
      c.fan.dc_scale = x[i];
    else if (n == "Lc")
      c.fan.lc_scale = x[i];
    else
      set_field(n, x[i], c);
  }
  if (weights) {
    const double sum = a[0] + a[1] + a[2];
    for (double& v : a) v = sum > 0 ? v / sum : 1.0 / 3.0;
  }
  c.planner.a0 = a[0];
  c.planner.a1 = a[1];
  c.planner.a2 = a[2];
  return c;
}

namespace {

// name=lower:upper,... on the problem's params; with `named_only`, bounds for params it does not
// tune are passed over (a family's defaults), else they are an error.
void apply_bounds(TuneProblem& p, const std::string& bounds, bool named_only) {
  std::stringstream bs(bounds);
  std::string item;
  while (std::getline(bs, item, ',')) {
    if (item.empty()) continue;
    const auto eq = item.find('='), colon = item.find(':');
    if (eq == std::string::npos || colon == std::string::npos || colon < eq)
      throw InputError("bounds: '" + item + "' is not name=lower:upper");
    const std::string name = item.substr(0, eq);
    auto it = std::find_if(p.params.begin(), p.params.end(),
                           [&](const TuneParam& q) { return q.name == name; });
    if (it == p.params.end() && named_only) continue;
    if (it == p.params.end())
      throw InputError("bounds: '" + name + "' is not among the tuned params");
    try {
      it->lower = std::stod(item.substr(eq + 1, colon - eq - 1));
      it->upper = std::stod(item.substr(colon + 1));
    } catch (const std::exception&) {
      throw InputError("bounds: '" + item + "' has a value that is not a number");
    }
    if (!std::isfinite(it->lower) || !std::isfinite(it->upper) || !(it->lower < it->upper))
      throw InputError("bounds: '" + item + "' needs finite lower < upper");
    if (weight_param(name) && (it->lower < 0))
      throw InputError("bounds: weights must be >= 0 in '" + item + "'");
    if ((name == "dc" || name == "Lc") && !(it->lower > 0.1 && it->upper <= 10))
      throw InputError("bounds: scales must lie in (0.1, 10] in '" + item + "'");
    if (!tentacle_param(name)) {  // both ends within the field's rule, checked now, not mid-tune
      SimConfig probe;
      for (const double v : {it->lower, it->upper}) try {
          set_field(name, v, probe);
        } catch (const InputError& e) {
          throw InputError("bounds: '" + item + "': " + e.what());
        }
    }
    it->start = std::clamp(it->start, it->lower, it->upper);
  }
}

}  // namespace

TuneProblem make_problem(const std::string& names, const std::string& bounds,
                         const std::string& defaults) {
  // Defaults: weights in [0, 1] from the paper's values; dc ×0.3–1.5 (a circular tune sat on
  // 0.7, the earlier floor); Lc ×0.5–1.5.
  const std::map<std::string, TuneParam> known = {{"a0", {"a0", 0.0, 1.0, 0.1}},
                                                  {"a1", {"a1", 0.0, 1.0, 0.2}},
                                                  {"a2", {"a2", 0.0, 1.0, 0.5}},
                                                  {"dc", {"dc", 0.3, 1.5, 1.0}},
                                                  {"Lc", {"Lc", 0.5, 1.5, 1.0}}};
  TuneProblem p;
  std::stringstream ss(names);
  std::string item;
  while (std::getline(ss, item, ',')) {
    if (item.empty()) continue;
    const auto it = known.find(item);
    if (it == known.end() && tentacle_param(item))
      throw InputError("params: '" + item +
                       "' is not one of a0, a1, a2, dc, Lc, nor a SECTION.FIELD of the params "
                       "sections");
    for (const auto& q : p.params)
      if (q.name == item) throw InputError("params: '" + item + "' given twice");
    p.params.push_back(it != known.end() ? it->second : field_param(item));
  }
  if (p.params.empty()) throw InputError("params = '" + names + "' names no parameter");
  apply_bounds(p, defaults, true);
  apply_bounds(p, bounds, false);
  return p;
}

FamilyTuning family_tuning(const SimConfig& config) {
  const std::string agent = agent_name(config);
  if (config.agent.empty()) return {"a0,a1,a2,dc,Lc", ""};  // a tentacle family
  if (agent == "frenet")  // Werling's weights; the defaults' 10 (k_jerk, k_time) or 5 times
    return {"frenet.k_jerk,frenet.k_time,frenet.k_offset,frenet.k_speed,frenet.k_lat",
            "frenet.k_jerk=0:1,frenet.k_time=0:1,frenet.k_offset=0:5,frenet.k_speed=0:5,"
            "frenet.k_lat=0:5"};
  if (agent == "idm_lane")  // about PDM-Closed's values ÷4 to ×2.5
    return {
        "idm_lane.headway,idm_lane.min_gap,idm_lane.accel_max,idm_lane.decel_max,"
        "idm_lane.lane_margin",
        "idm_lane.headway=0.3:4,idm_lane.min_gap=0.25:4,idm_lane.accel_max=0.4:4,"
        "idm_lane.decel_max=0.75:8,idm_lane.lane_margin=0:1.5"};
  return {};  // an added agent: its parameters are named by --params
}

void check_params_act(const TuneProblem& problem, const SimConfig& config) {
  const std::string agent = agent_name(config);
  const bool tentacles = config.agent.empty();
  for (const TuneParam& q : problem.params) {
    const std::string section = q.name.substr(0, q.name.find('.'));
    if (tentacle_param(q.name) && !tentacles)
      throw InputError("params: '" + q.name + "' is a tentacle parameter; agent " + agent +
                       " does not read it");
    if (!tentacle_param(q.name) && section != agent && is_agent(section))
      throw InputError("params: '" + q.name + "' is agent " + section + "'s; agent " + agent +
                       " does not read it");
  }
}

std::pair<std::vector<std::filesystem::path>, std::vector<std::filesystem::path>> split_alternately(
    const std::vector<std::filesystem::path>& files) {
  std::pair<std::vector<std::filesystem::path>, std::vector<std::filesystem::path>> sets;
  for (std::size_t i = 0; i < files.size(); ++i)
    (i % 2 ? sets.second : sets.first).push_back(files[i]);
  return sets;
}

ScenarioSet load_set(const std::vector<std::filesystem::path>& files, const SimConfig& base,
                     const ScenarioLoad& root, std::vector<std::string>* errors) {
  ScenarioSet l;
  for (const auto& f : files) {
    SimConfig c = base;
    try {
      l.scenarios.push_back(load_scenario(f, c, root));
    } catch (const InputError& e) {
      if (!errors) throw;
      errors->push_back(recorded_path(e.what()));
      std::fprintf(stderr, "tentacles: %s (left out)\n", e.what());
      continue;
    }
    l.configs.push_back(c);
  }
  return l;
}

// Mean objective over a set, the runs in parallel (common random numbers: every evaluation runs
// the same scenarios with the same seeds).
double evaluate(const TuneProblem& p, const std::vector<double>& x, const ScenarioSet& set,
                const ObjectiveWeights& w, int jobs, std::vector<ScenarioTerms>& terms) {
  const int n = static_cast<int>(set.scenarios.size());
  terms.assign(set.scenarios.size(), {});
  std::vector<Job> jobs_list;
  for (std::size_t k = 0; k < set.scenarios.size(); ++k) {
    jobs_list.push_back({&set.scenarios[k], p.configure(set.configs[k], x)});
    jobs_list.back().config.snapshot_every = 0;  // no plots, no stage times: the objective only
    jobs_list.back().config.time_stages = false;
  }
  const std::vector<RunMetrics> metrics = run_jobs(jobs_list, jobs);
  for (std::size_t k = 0; k < set.scenarios.size(); ++k)
    terms[k] = scenario_objective(metrics[k], set.scenarios[k].duration, w);
  double sum = 0;
  for (const auto& t : terms) sum += t.total;
  return sum / n;
}

namespace {

nlopt::algorithm parse_algorithm(const std::string& name) {
  static const std::map<std::string, nlopt::algorithm> known = {
      {"GN_DIRECT_L", nlopt::GN_DIRECT_L},     {"GN_CRS2_LM", nlopt::GN_CRS2_LM},
      {"G_MLSL_LDS", nlopt::G_MLSL_LDS},       {"LN_SBPLX", nlopt::LN_SBPLX},
      {"LN_COBYLA", nlopt::LN_COBYLA},         {"LN_BOBYQA", nlopt::LN_BOBYQA},
      {"LN_NELDERMEAD", nlopt::LN_NELDERMEAD}, {"GN_ISRES", nlopt::GN_ISRES}};
  const auto it = known.find(name);
  if (it == known.end())
    throw InputError("algorithm = '" + name +
                     "' is not one of GN_DIRECT_L, GN_CRS2_LM, G_MLSL_LDS, LN_SBPLX, LN_COBYLA, "
                     "LN_BOBYQA, LN_NELDERMEAD, GN_ISRES (or GLOBAL+LOCAL)");
  return it->second;
}

std::string fmt(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.17g", v);  // round-trips: a resumed study replays exactly
  return b;
}

std::string fmt_md(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.5g", v);
  return b;
}

// log.csv: the header names the study; each evaluation is one row, appended as it completes.
// Resume replays the logged evaluations in order (NLopt is deterministic for a fixed seed), so a
// killed study loses at most the evaluation in flight.
struct TuneLog {
  std::filesystem::path path;
  std::size_t params;   // tuned parameters: the columns after "eval"
  std::size_t columns;  // eval, the parameters, the objective, one per training scenario
  std::string header;
  std::vector<std::vector<double>> x;  // logged points, in order
  std::vector<double> f;               // their objectives

  TuneLog(const std::filesystem::path& dir, const TuneProblem& p, const ScenarioSet& train)
      : path(dir / "log.csv"),
        params(p.params.size()),
        columns(p.params.size() + 2 + train.scenarios.size()),
        header("eval") {
    for (const auto& q : p.params) header += "," + q.name;
    header += ",objective";
    for (const auto& sc : train.scenarios) header += "," + sc.name;
  }
  void start(bool resume) {
    if (resume && std::filesystem::exists(path))
      read();
    else if (mpi::is_root())
      std::ofstream(path, std::ios::trunc) << header << "\n";
  }
  void read() {
    // A study killed while writing leaves at most one partial last line: drop it (that
    // evaluation is computed again).
    std::string text = read_file(path);
    if (!text.empty() && text.back() != '\n' && mpi::is_root()) {
      text.erase(text.rfind('\n') == std::string::npos ? 0 : text.rfind('\n') + 1);
      write_file_atomic(path, text);
    }
    mpi::barrier();  // every rank reads the log as rank 0 left it
    std::ifstream in(path);
    std::string first_line;
    std::getline(in, first_line);
    if (first_line != header)
      throw InputError(path.string() +
                       ":1: header does not match this study (params or training set differ)");
    const int n = static_cast<int>(columns);
    for (const CsvRow& row : read_numeric_csv(path, n, n)) {
      if (static_cast<std::size_t>(row.values[0]) != x.size())
        throw InputError(path.string() + ":" + std::to_string(row.line) + ": eval = " +
                         show(row.values[0]) + ", expected " + std::to_string(x.size()));
      x.emplace_back(row.values.begin() + 1, row.values.begin() + 1 + static_cast<long>(params));
      f.push_back(row.values[1 + params]);
    }
  }
  void append(std::size_t eval, const std::vector<double>& point, double objective,
              const std::vector<ScenarioTerms>& terms) const {
    std::string line = std::to_string(eval);
    for (const double v : point) line += "," + fmt(v);
    line += "," + fmt(objective);
    for (const auto& t : terms) line += "," + fmt(t.total);
    if (mpi::is_root())
      std::ofstream(path, std::ios::app) << line << "\n" << std::flush;  // one whole line each
  }
};

// The objective NLopt calls: replayed from the log while it lasts, computed after; keeps the best
// point and prints progress.
struct Objective {
  const TuneProblem& p;
  const ScenarioSet& train;
  const ObjectiveWeights& w;
  const TuneOptions& o;
  const TuneLog& log;
  std::size_t evals{0}, computed{0};
  std::vector<double> best_x;
  double best_f{INFINITY};
  std::vector<ScenarioTerms> terms;
  std::chrono::steady_clock::time_point t_start{std::chrono::steady_clock::now()};
  // The NLopt run's last evaluation: NLopt reads a maxeval of 0 as no limit, and DIRECT may
  // overrun its maxeval, so the objective itself stops the run there.
  std::size_t limit{SIZE_MAX};
  // NLopt turns what the objective throws into its own failure: the error is kept here instead,
  // and rethrown once NLopt returns.
  std::exception_ptr error;

  double operator()(const std::vector<double>& x) {
    if (evals >= limit) throw nlopt::forced_stop();
    try {
      return evaluate_at(x);
    } catch (const InputError&) {
      error = std::current_exception();
      throw nlopt::forced_stop();
    }
  }
  double evaluate_at(const std::vector<double>& x) {
    double f;
    if (evals < log.x.size()) {
      for (std::size_t i = 0; i < x.size(); ++i)
        if (std::abs(x[i] - log.x[evals][i]) > 1e-9 * (1 + std::abs(x[i])))
          throw InputError(log.path.string() + ": evaluation " + std::to_string(evals) +
                           " does not replay (different seed, algorithm or code?)");
      f = log.f[evals];
    } else {
      f = evaluate(p, x, train, w, o.jobs, terms);
      log.append(evals, x, f, terms);
    }
    ++evals;
    if (f < best_f) {
      best_f = f;
      best_x = x;
    }
    if (evals > log.x.size()) ++computed;
    if (o.progress && mpi::is_root()) progress();
    return f;
  }
  void progress() const {
    const double elapsed =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start).count();
    const auto left = o.budget - static_cast<int>(std::min<std::size_t>(evals, o.budget));
    const double eta = computed ? elapsed / static_cast<double>(computed) * left : 0.0;
    std::fprintf(stderr, "\rtune: %zu/%d evaluations, best %.6g, ETA %.0f s   ", evals, o.budget,
                 best_f, eta);
    if (static_cast<int>(evals) >= o.budget) std::fprintf(stderr, "\n");
  }
};

// One NLopt run of `budget` evaluations from x within the problem's bounds; the objective keeps
// the best point, so NLopt's own stop (maxeval, a roundoff-limited step) is not an error.
void run_nlopt(nlopt::algorithm alg, std::vector<double> x, int budget, const TuneProblem& p,
               Objective& objective) {
  const unsigned n = static_cast<unsigned>(p.params.size());
  nlopt::opt opt(alg, n);
  std::vector<double> lo, hi, step;
  for (const auto& q : p.params) {
    lo.push_back(q.lower);
    hi.push_back(q.upper);
    step.push_back(0.25 * (q.upper - q.lower));
  }
  opt.set_lower_bounds(lo);
  opt.set_upper_bounds(hi);
  opt.set_maxeval(budget);
  opt.set_min_objective([](const std::vector<double>& xx, std::vector<double>&,
                           void* data) { return (*static_cast<Objective*>(data))(xx); },
                        &objective);
  if (alg == nlopt::G_MLSL_LDS) {
    nlopt::opt local(nlopt::LN_BOBYQA, n);
    local.set_xtol_rel(1e-3);
    local.set_maxeval(std::max(5, budget / 4));
    opt.set_local_optimizer(local);
  }
  opt.set_initial_step(step);
  objective.limit = objective.evals + static_cast<std::size_t>(budget);
  double f = 0;
  try {
    opt.optimize(x, f);
  } catch (const std::exception&) {
  }
  objective.limit = SIZE_MAX;
  if (objective.error) std::rethrow_exception(objective.error);
}

// What a finished tune reports (tune.json and tune.md).
struct TuneReport {
  const TuneProblem& p;
  const TuneOptions& o;
  const ObjectiveWeights& w;
  const ScenarioSet& train;
  const ScenarioSet& test;
  const Objective& objective;
  std::size_t replayed;
  std::vector<double> x0;
  double default_train, test_default, test_best, tune_seconds;
  std::vector<ScenarioTerms> t_default, t_best;
  SimConfig tuned;
  std::vector<std::string> on_bound;
};

bool tunes_weights(const TuneProblem& p) {
  return std::any_of(p.params.begin(), p.params.end(),
                     [](const TuneParam& q) { return weight_param(q.name); });
}

// The parameters whose best value lies within 1 % of the range from a bound.
std::vector<std::string> params_on_bound(const TuneProblem& p, const std::vector<double>& x) {
  std::vector<std::string> out;
  for (std::size_t i = 0; i < p.params.size(); ++i) {
    const TuneParam& q = p.params[i];
    const double tol = 0.01 * (q.upper - q.lower);
    if (x[i] <= q.lower + tol || x[i] >= q.upper - tol) out.push_back(q.name);
  }
  return out;
}

json tune_json(const TuneReport& r, const SimConfig& base) {
  json params_json = json::object();
  for (std::size_t i = 0; i < r.p.params.size(); ++i)
    params_json[r.p.params[i].name] = {{"best", r.objective.best_x[i]},
                                       {"start", r.x0[i]},
                                       {"lower", r.p.params[i].lower},
                                       {"upper", r.p.params[i].upper}};
  json test_rows = json::array();
  for (std::size_t i = 0; i < r.test.scenarios.size(); ++i)
    test_rows.push_back({{"scenario", r.test.scenarios[i].name},
                         {"default", r.t_default[i].total},
                         {"tuned", r.t_best[i].total}});
  json out = {
      {"provenance", provenance(r.o.jobs, r.o.seed, sim_config_json(base))},
      {"algorithm", r.o.algorithm},
      {"budget", r.o.budget},
      {"evaluations", r.objective.evals},
      {"resumed_evaluations", r.replayed},
      {"objective_weights", to_json(objective_fields(), r.w)},
      {"normalisation", "a0, a1, a2 divided by their sum before use"},
      {"params", params_json},
      {"on_bound", r.on_bound},
      {"train", {{"default", r.default_train}, {"best", r.objective.best_f}}},
      {"test", {{"default", r.test_default}, {"tuned", r.test_best}, {"scenarios", test_rows}}}};
  if (tunes_weights(r.p))
    out["tuned_weights"] = {
        {"a0", r.tuned.planner.a0}, {"a1", r.tuned.planner.a1}, {"a2", r.tuned.planner.a2}};
  if (mpi::active()) out["provenance"]["mpi_ranks"] = mpi::size();
  return out;
}

// The tuned values as a params file (the override sections of a scenario): what
// `simulate --params best_params.json` runs, on top of each scenario's own overrides.
json best_params_json(const TuneReport& r, const SimConfig& base) {
  json j = {{"provenance", provenance(r.o.jobs, r.o.seed, sim_config_json(base))}};
  for (const TuneParam& q : r.p.params) {
    if (q.name == "dc") j["fan"]["dc_scale"] = r.tuned.fan.dc_scale;
    if (q.name == "Lc") j["fan"]["lc_scale"] = r.tuned.fan.lc_scale;
    if (const auto dot = q.name.find('.'); dot != std::string::npos)
      j[q.name.substr(0, dot)][q.name.substr(dot + 1)] =
          sim_config_json(r.tuned)[q.name.substr(0, dot)][q.name.substr(dot + 1)];
    if (weight_param(q.name))  // normalised together: all three written
      j["planner"] = {
          {"a0", r.tuned.planner.a0}, {"a1", r.tuned.planner.a1}, {"a2", r.tuned.planner.a2}};
  }
  j["provenance"]["note"] = "tune " + r.o.algorithm + ": the best point, as override sections";
  return j;
}

std::string tune_markdown(const TuneReport& r) {
  const auto& params = r.p.params;
  std::string md = "Algorithm " + r.o.algorithm + ", budget " + std::to_string(r.o.budget) +
                   " evaluations (" + std::to_string(r.replayed) +
                   " replayed from the log), seed " + std::to_string(r.o.seed) + ".\n\n";
  md += "| parameter | start | best | bounds |\n|---|---:|---:|---|\n";
  for (std::size_t i = 0; i < params.size(); ++i)
    md += "| " + params[i].name + " | " + fmt_md(r.x0[i]) + " | " + fmt_md(r.objective.best_x[i]) +
          " | [" + fmt_md(params[i].lower) + ", " + fmt_md(params[i].upper) + "] |\n";
  if (tunes_weights(r.p))
    md += "\nWeights used (normalised to sum 1): a0 = " + fmt_md(r.tuned.planner.a0) +
          ", a1 = " + fmt_md(r.tuned.planner.a1) + ", a2 = " + fmt_md(r.tuned.planner.a2) + ".\n";
  if (!r.on_bound.empty()) {
    md += "\nOn a bound (the family may do better past it):";
    for (const auto& n : r.on_bound) md += " " + n;
    md += ".\n";
  }
  md += "\n| set | default | tuned |\n|---|---:|---:|\n";
  md += "| train (" + std::to_string(r.train.scenarios.size()) + " scenarios) | " +
        fmt_md(r.default_train) + " | " + fmt_md(r.objective.best_f) + " |\n";
  md += "| test (" + std::to_string(r.test.scenarios.size()) + " scenarios) | " +
        fmt_md(r.test_default) + " | " + fmt_md(r.test_best) + " |\n";
  if (r.objective.computed) {
    const double per_run =
        r.tune_seconds / static_cast<double>(r.objective.computed * r.train.scenarios.size());
    md += "\nTiming (not a test): " + fmt_md(r.tune_seconds) + " s for " +
          std::to_string(r.objective.computed) + " computed evaluations, " + fmt_md(per_run) +
          " s a scenario run with " +
          (mpi::active() ? std::to_string(mpi::size()) + " MPI ranks"
                         : std::to_string(r.o.jobs) + " in parallel") +
          "; a 200-evaluation run on 10 such "
          "scenarios would take about " +
          fmt_md(2000.0 * per_run) + " s (target ≤ " + fmt_md(kTune200x10TargetSeconds) +
          " s; it depends on the scenarios' length).\n";
  }
  md += "\nObjective per scenario: " + fmt_md(r.w.failure_penalty) +
        " per collision or failure to complete, plus rms lateral error + rms steering + rms "
        "steering rate + 0.1 rms "
        "acceleration + 0.1 rms jerk + time/duration; the mean over the set.\n";
  return md;
}

}  // namespace

const FieldTable<ObjectiveWeights>& objective_fields() {
  using W = ObjectiveWeights;
  using R = Rule;
  static const FieldTable<W> t{
      "objective",
      {field("failure_penalty", &W::failure_penalty, "", "per collision or failure to complete",
             R::non_negative()),
       field("lateral_error", &W::lateral_error, "1/m", "x rms lateral error", R::non_negative()),
       field("steer", &W::steer, "1/rad", "x rms steering angle", R::non_negative()),
       field("steer_rate", &W::steer_rate, "s/rad", "x rms steering rate", R::non_negative()),
       field("accel", &W::accel, "s^2/m", "x rms acceleration", R::non_negative()),
       field("jerk", &W::jerk, "s^3/m", "x rms jerk", R::non_negative()),
       field("time", &W::time, "", "x time / scenario duration", R::non_negative())}};
  return t;
}

void start_from(const nlohmann::json& params, const std::string& file, TuneProblem& problem) {
  for (TuneParam& q : problem.params) {
    const bool weight = q.name[0] == 'a', field = q.name.find('.') != std::string::npos;
    const std::string section = field    ? q.name.substr(0, q.name.find('.'))
                                : weight ? "planner"
                                         : "fan";
    const std::string key = field    ? q.name.substr(q.name.find('.') + 1)
                            : weight ? q.name
                                     : (q.name == "dc" ? "dc_scale" : "lc_scale");
    if (!params.contains(section) || !params[section].contains(key)) continue;
    const double v = params[section][key].get<double>();  // read_params_file checked the type
    if (!(v >= q.lower && v <= q.upper))
      throw InputError(file + ": /" + section + "/" + key + " = " + show(v) +
                       ": a start point outside the bounds [" + show(q.lower) + ", " +
                       show(q.upper) + "] of " + q.name);
    q.start = v;
  }
}

TuneOutcome run_tuning(const TuneProblem& p, const std::vector<std::filesystem::path>& train_files,
                       const std::vector<std::filesystem::path>& test_files, const SimConfig& base,
                       const TuneOptions& o, const ScenarioLoad& root,
                       const std::filesystem::path& dir) {
  if (o.budget < 1 || o.budget > 100000) fail_value("budget", o.budget, "must be in [1, 100000]");
  if (o.jobs < 1 || o.jobs > 64) fail_value("jobs", o.jobs, "must be in [1, 64]");
  const std::size_t plus = o.algorithm.find('+');
  const nlopt::algorithm first = parse_algorithm(o.algorithm.substr(0, plus));
  const std::optional<nlopt::algorithm> polish =
      plus == std::string::npos ? std::nullopt
                                : std::optional(parse_algorithm(o.algorithm.substr(plus + 1)));
  // A file that does not load is reported and left out; the batch goes on (a set left empty
  // stops it).
  std::vector<std::string> errors;
  const ScenarioSet train = load_set(train_files, base, root, &errors),
                    test = load_set(test_files, base, root, &errors);
  if (train.scenarios.empty() || test.scenarios.empty())
    throw InputError(std::string(train.scenarios.empty() ? "train" : "test") +
                     ": no scenario loaded (" + std::to_string(errors.size()) + " did not)");
  const ObjectiveWeights w;
  std::filesystem::create_directories(dir);
  TuneLog log(dir, p, train);
  log.start(o.resume);
  Objective objective{p, train, w, o, log};
  nlopt::srand(o.seed);
  TuneReport r{p, o, w, train, test, objective, log.x.size(), {}, 0, 0, 0, 0, {}, {}, {}, {}};
  for (const auto& q : p.params) r.x0.push_back(q.start);
  const auto wall0 = std::chrono::steady_clock::now();
  r.default_train = objective(r.x0);  // evaluation 0: the paper's values
  const int remaining = o.budget - 1;
  if (remaining > 0 && polish) {
    run_nlopt(first, r.x0, remaining / 2, p, objective);
    run_nlopt(*polish, objective.best_x, remaining - remaining / 2, p, objective);
  } else if (remaining > 0) {
    run_nlopt(first, r.x0, remaining, p, objective);
  }
  r.tune_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  // The held-out test set: defaults against the best point.
  r.test_default = evaluate(p, r.x0, test, w, o.jobs, r.t_default);
  r.test_best = evaluate(p, objective.best_x, test, w, o.jobs, r.t_best);
  r.tuned = p.configure(base, objective.best_x);
  r.on_bound = params_on_bound(p, objective.best_x);
  const std::string md = tune_markdown(r);
  if (mpi::is_root()) {  // under MPI every rank computed the same; rank 0 writes
    json tj = tune_json(r, base);
    tj["load_errors"] = errors;
    write_file_atomic(dir / "tune.json", tj.dump(1) + "\n");
    write_file_atomic(dir / "best_params.json", best_params_json(r, base).dump(1) + "\n");
    write_file_atomic(dir / "tune.md", md);
    if (o.plots) run_plot_script("plot_tune.py", {dir.string()});
  }
  return {md, r.on_bound};
}

}  // namespace tentacles::studies
