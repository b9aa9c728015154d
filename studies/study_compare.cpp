#include "study_compare.hpp"

#include <omp.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <type_traits>

#include "external_solutions.hpp"
#include "mpi_runs.hpp"
#include "run_jobs.hpp"
#include "run_output.hpp"
#include "run_viewer.hpp"
#include "statistics.hpp"
#include "tentacles/base/data_root.hpp"
#include "tentacles/base/error.hpp"
#include "tentacles/base/io.hpp"
#include "tentacles/base/provenance.hpp"
#include "tentacles/formats/config_json.hpp"
#include "tentacles/formats/run.hpp"
#include "tentacles/formats/scenario_reader.hpp"
#include "tentacles/sim/agents.hpp"

namespace tentacles::studies {

using nlohmann::json;

std::vector<std::filesystem::path> scenario_list(const std::string& arg) {
  std::vector<std::filesystem::path> out;
  std::error_code ec;
  if (std::filesystem::is_directory(arg, ec)) {
    for (const auto& e : std::filesystem::directory_iterator(arg))
      if (e.path().extension() == ".json" || e.path().extension() == ".xml")
        out.push_back(e.path());
    std::sort(out.begin(), out.end());
    if (out.empty()) throw InputError(arg + ": no scenario (.json, .xml) files in this folder");
    return out;
  }
  if (std::filesystem::path(arg).extension() == ".txt") {
    // A list file: one scenario path a line, relative to the list's folder; '#' comments.
    const std::filesystem::path list = arg;
    std::ifstream in(list);
    if (!in) throw InputError(arg + ": file not found");
    std::string line;
    int number = 0;
    while (std::getline(in, line)) {
      ++number;
      while (!line.empty() && (line.back() == '\r' || line.back() == ' ')) line.pop_back();
      if (line.empty() || line[0] == '#') continue;
      std::filesystem::path p = line;
      if (p.is_relative()) p = list.parent_path() / p;
      if (!std::filesystem::exists(p))
        throw InputError(arg + ":" + std::to_string(number) + ": " + line + ": file not found");
      if (p.extension() != ".json" && p.extension() != ".xml")
        throw InputError(arg + ":" + std::to_string(number) + ": " + line +
                         ": not a scenario file (.json or CommonRoad .xml)");
      out.push_back(p);
    }
    if (out.empty()) throw InputError(arg + ": lists no scenario");
    return out;
  }
  std::stringstream ss(arg);
  std::string item;
  while (std::getline(ss, item, ','))
    if (!item.empty()) {
      if (!std::filesystem::exists(item)) throw InputError(item + ": file not found");
      const auto ext = std::filesystem::path(item).extension();
      if (ext != ".json" && ext != ".xml")
        throw InputError(item + ": not a scenario file (.json or CommonRoad .xml)");
      out.push_back(item);
    }
  if (out.empty()) throw InputError("scenarios = '" + arg + "' names no file");
  return out;
}

std::string FamilySpec::label() const {
  if (!solutions.empty()) return solutions;
  if (!agent.empty()) return agent;
  return zone == ZoneRule::own ? to_string(shape) : to_string(shape) + "/" + to_string(zone);
}

void FamilySpec::apply(SimConfig& c) const {
  c.family = shape;
  c.agent = agent;
  if (zone != ZoneRule::own) c.fan.zone = zone;
}

FamilySpec parse_family_spec(const std::string& text) {
  const auto slash = text.find('/');
  if (slash == std::string::npos) {
    SimConfig c;
    set_agent(c, text);
    FamilySpec spec(c.family);
    spec.agent = c.agent;
    return spec;
  }
  const std::string zone = text.substr(slash + 1);
  if (zone != "clothoid" && zone != "circular")
    throw InputError("family '" + text + "': the zone after '/' must be clothoid or circular");
  return {parse_family(text.substr(0, slash)), *enum_from<ZoneRule>(zone)};
}

std::vector<FamilySpec> family_list(const std::string& arg) {
  std::vector<FamilySpec> out;
  std::stringstream ss(arg);
  std::string item;
  while (std::getline(ss, item, ','))
    if (!item.empty()) out.push_back(parse_family_spec(item));
  if (out.empty()) throw InputError("families = '" + arg + "' names no family");
  return out;
}

std::vector<CompareRun> run_comparison(const std::vector<std::filesystem::path>& files,
                                       const std::vector<FamilySpec>& families,
                                       const SimConfig& base, const ScenarioLoad& data_root,
                                       int threads, std::vector<std::string>* errors) {
  // Load (and validate) every scenario first.
  std::vector<Scenario> scenarios;
  std::vector<SimConfig> configs;
  std::vector<std::string> loaded;
  for (const auto& f : files) {
    SimConfig c = base;
    try {
      scenarios.push_back(load_scenario(f, c, data_root));
    } catch (const InputError& e) {
      if (!errors) throw;
      errors->push_back(recorded_path(e.what()));
      continue;
    }
    configs.push_back(c);
    loaded.push_back(f.string());
  }
  std::vector<CompareRun> runs;
  for (std::size_t s = 0; s < scenarios.size(); ++s) {
    const Passability pass = passability(scenarios[s]);
    for (const FamilySpec& fam : families)
      runs.push_back({scenarios[s].name, loaded[s], fam, {}, pass});
  }
  std::vector<Job> jobs;
  for (std::size_t i = 0; i < runs.size(); ++i) {
    const std::size_t s = i / families.size();
    Job j{&scenarios[s], configs[s]};
    runs[i].family.apply(j.config);
    j.config.engine.threads = 1;
    j.config.snapshot_every = 0;
    jobs.push_back(std::move(j));
  }
  const std::vector<RunMetrics> metrics = run_jobs(jobs, threads);
  for (std::size_t i = 0; i < runs.size(); ++i) runs[i].metrics = metrics[i];
  return runs;
}

void write_compare_runs(const std::filesystem::path& dir, const std::vector<CompareRun>& runs,
                        const SimConfig& base, const ScenarioLoad& data_root, int threads) {
  std::vector<std::string> failed(runs.size());
#pragma omp parallel for num_threads(threads) schedule(dynamic) if (threads > 1)
  for (std::size_t i = 0; i < runs.size(); ++i) {
    if (!runs[i].family.solutions.empty()) continue;  // judged from files: nothing to run
    SimConfig c = base;
    const Scenario sc = load_scenario(runs[i].file, c, data_root);
    runs[i].family.apply(c);
    c.engine.threads = 1;
    c.snapshot_every = 0;
    c.record_cycles = true;
    const RunResult r = run_scenario(sc, c);
    if (r.metrics.plan_cycles != runs[i].metrics.plan_cycles ||
        r.metrics.distance != runs[i].metrics.distance)
      failed[i] = runs[i].scenario + " " + runs[i].family.label();
    const std::filesystem::path run = dir / run_folder(sc.name, runs[i].family.label());
    write_run(run, sc, c, r, false);
    write_viewer(run, cycles_json(sc, c, r));
  }
  for (const std::string& f : failed)
    if (!f.empty()) throw std::logic_error("write_compare_runs: " + f + " ran differently again");
}

namespace {

double lsd_min(const RunMetrics& m) {
  return finite_min(m.lateral_security_distance);
}

// One compare.csv row: the scenario, the family and every metric with a CSV column.
std::string csv_row(const CompareRun& r) {
  std::string row = r.scenario + "," + r.family.label();
  char cell[64];
  auto put = [&](const char* format, auto v) {
    std::snprintf(cell, sizeof cell, format, v);
    row += std::string(",") + cell;
  };
  for_each_metric(r.metrics, [&](const MetricField& f, const auto& v) {
    using V = std::decay_t<decltype(v)>;
    if (!f.csv) return;
    if constexpr (std::is_same_v<V, bool>) put(f.csv_format, static_cast<int>(v));
    if constexpr (std::is_same_v<V, int> || std::is_same_v<V, double>) put(f.csv_format, v);
    if constexpr (std::is_same_v<V, std::vector<double>>) put(f.csv_format, finite_min(v));
  });
  return row + "\n";
}

json num(double v) {
  return std::isfinite(v) ? json(v) : json(nullptr);
}

// Runs by scenario, then family label.
using Pairs = std::map<std::string, std::map<std::string, const CompareRun*>>;

// The two families a claim compares, by label: the paper's clothoid against circular, or an
// ablation pair.
struct Duel {
  std::string first{"clothoid"}, second{"circular"};
};

// The first and the second family's run of a scenario (null where missing).
std::pair<const CompareRun*, const CompareRun*> pair_of(const Pairs& by, const std::string& s,
                                                        const Duel& p) {
  const auto& m = by.at(s);
  return {m.count(p.first) ? m.at(p.first) : nullptr, m.count(p.second) ? m.at(p.second) : nullptr};
}

// The paired differences d (clothoid − circular) of one metric, summarised, with the verdict
// their bootstrap interval gives for the claimed sign.
json paired_statistics(const std::vector<double>& d, Claimed claimed, std::uint64_t seed) {
  const PairedSummary s = summarize_pairs(d, seed);
  const Verdict v = verdict(s, claimed);
  return {{"n", s.n},
          {"positive", s.positive},
          {"negative", s.negative},
          {"ties", s.ties},
          {"median_difference", s.n ? json(s.median) : json(nullptr)},
          {"interval_95", s.n ? json::array({s.interval.lo, s.interval.hi}) : json(nullptr)},
          {"sign_test_p", s.sign_p},
          {"claimed_sign", claimed == Claimed::negative ? "negative" : "positive"},
          {"verdict", v.verdict},
          {"reason", v.reason}};
}

json claim(const std::string& text, json rows, json statistics, const std::string& verdict, int n) {
  return {{"claim", text},
          {"figures", std::move(rows)},
          {"statistics", std::move(statistics)},
          {"verdict", verdict},
          {"scenarios_compared", n}};
}

// Smaller lateral security distance, collision-free: where both passed an obstacle.
json claim_lateral_distance(const Pairs& by, const Duel& p, std::uint64_t seed) {
  json rows = json::array();
  std::vector<double> d;
  for (const auto& [s, m] : by) {
    const auto [c, r] = pair_of(by, s, p);
    if (!c || !r) continue;
    const double lc = lsd_min(c->metrics), lr = lsd_min(r->metrics);
    const bool comparable =
        std::isfinite(lc) && std::isfinite(lr) && !c->metrics.collision && !r->metrics.collision;
    json row = {{"scenario", s},
                {"clothoid", num(lc)},
                {"circular", num(lr)},
                {"clothoid_collision", c->metrics.collision},
                {"circular_collision", r->metrics.collision}};
    if (comparable) {
      row["difference"] = lc - lr;
      d.push_back(lc - lr);
    } else {
      row["why_not_compared"] = !std::isfinite(lr)   ? "circular never passed an obstacle"
                                : !std::isfinite(lc) ? "clothoid never passed an obstacle"
                                                     : "a collision";
    }
    rows.push_back(row);
  }
  json st = paired_statistics(d, Claimed::negative, seed);
  const std::string v = st["verdict"];
  return claim(
      "the clothoid planner takes a smaller lateral security distance around obstacles than the "
      "circular one, collision-free",
      std::move(rows), {{"lateral_security_distance", std::move(st)}}, v,
      static_cast<int>(d.size()));
}

// Smoother motion: where both completed without collision and at least one steered (rms
// steering angle above kSteered; a straight run on which neither steered says nothing either way:
// listed, not counted). Each metric has its own paired statistics; the claim holds only if all
// of them do. Lateral and longitudinal smoothness are judged apart: the speed controller, which
// every family shares, drives the longitudinal jerk, the tentacle's shape the lateral.
constexpr double kSteered = 1e-3;  // [rad]

using Metric = std::pair<const char*, double (*)(const RunMetrics&)>;

json claim_smooth(const Pairs& by, const Duel& p, std::uint64_t seed,
                  const std::vector<Metric>& metrics, const char* text) {
  json rows = json::array();
  std::vector<std::vector<double>> d(metrics.size());
  for (const auto& [s, m] : by) {
    const auto [c, r] = pair_of(by, s, p);
    if (!c || !r) continue;
    if (!(c->metrics.success() && r->metrics.success())) continue;
    json row = {{"scenario", s}};
    for (const auto& [name, get] : metrics)
      row[name] = {{"clothoid", get(c->metrics)}, {"circular", get(r->metrics)}};
    if (std::max(c->metrics.rms_steer, r->metrics.rms_steer) <= kSteered) {
      row["why_not_compared"] = "neither family steered";
    } else {
      for (std::size_t k = 0; k < metrics.size(); ++k)
        d[k].push_back(metrics[k].second(c->metrics) - metrics[k].second(r->metrics));
    }
    rows.push_back(row);
  }
  json st = json::object();
  std::size_t holds = 0, fails = 0;
  for (std::size_t k = 0; k < metrics.size(); ++k) {
    st[metrics[k].first] = paired_statistics(d[k], Claimed::negative, seed);
    holds += st[metrics[k].first]["verdict"] == "holds";
    fails += st[metrics[k].first]["verdict"] == "fails";
  }
  const std::string v = fails > 0 ? "fails" : (holds == metrics.size() ? "holds" : "undetermined");
  return claim(text, std::move(rows), std::move(st), v, static_cast<int>(d[0].size()));
}

json claim_smoothness(const Pairs& by, const Duel& p, std::uint64_t seed) {
  static const std::vector<Metric> kLateral = {
      {"rms_steering_rate", [](const RunMetrics& m) { return m.rms_steering_rate; }},
      {"rms_yaw_accel", [](const RunMetrics& m) { return m.rms_yaw_accel; }},
      {"max_sideslip", [](const RunMetrics& m) { return m.max_sideslip; }},
      {"rms_lat_jerk", [](const RunMetrics& m) { return m.lat_jerk.rms; }}};
  return claim_smooth(by, p, seed, kLateral,
                      "clothoid motion is smoother laterally: rms steering rate, rms yaw "
                      "acceleration, max sideslip, rms lateral jerk");
}

json claim_longitudinal(const Pairs& by, const Duel& p, std::uint64_t seed) {
  static const std::vector<Metric> kLongitudinal = {
      {"rms_long_jerk", [](const RunMetrics& m) { return m.long_jerk.rms; }}};
  return claim_smooth(by, p, seed, kLongitudinal,
                      "clothoid motion is smoother longitudinally: rms longitudinal jerk");
}

// The narrow gate at high speed: circular declares it impassable, clothoid passes. Per gate
// scenario d = [clothoid passes] − [circular passes], 1 where the claim's picture holds.
json claim_narrow_gate(const Pairs& by, const Duel& p, std::uint64_t seed) {
  json rows = json::array();
  std::vector<double> d;
  for (const auto& [s, m] : by) {
    if (s.find("narrow_gate") == std::string::npos) continue;
    const auto [c, r] = pair_of(by, s, p);
    if (!c || !r) continue;
    const bool clothoid_passes = c->metrics.completed && !c->metrics.collision;
    const bool circular_refuses =
        !r->metrics.completed && !r->metrics.collision && r->metrics.fallback_cycles > 0;
    rows.push_back({{"scenario", s},
                    {"clothoid_completed", c->metrics.completed},
                    {"clothoid_collision", c->metrics.collision},
                    {"circular_completed", r->metrics.completed},
                    {"circular_collision", r->metrics.collision},
                    {"circular_fallback_cycles", r->metrics.fallback_cycles}});
    d.push_back((clothoid_passes ? 1.0 : 0.0) - (circular_refuses ? 0.0 : 1.0));
  }
  json st = paired_statistics(d, Claimed::positive, seed);
  const std::string v = st["verdict"];
  return claim(
      "the circular planner declares the narrow gate impassable at high speed, while the "
      "clothoid planner passes it",
      std::move(rows), {{"passes", std::move(st)}}, v, static_cast<int>(d.size()));
}

// Per family: runs, successes, collisions; and over the passable and the impassable roads: runs
// and successes, runs and safe stops (no collision).
using OutcomeCounts = std::array<int, 7>;

json outcome_json(const std::string& family, const OutcomeCounts& c) {
  const Interval w = wilson_interval(c[1], c[0]);
  json j = {{"family", family},
            {"n", c[0]},
            {"successes", c[1]},
            {"success_rate", static_cast<double>(c[1]) / c[0]},
            {"success_wilson_95", {w.lo, w.hi}},
            {"collision_rate", static_cast<double>(c[2]) / c[0]},
            {"stop_rate", static_cast<double>(c[0] - c[1] - c[2]) / c[0]}};
  if (c[3] + c[5] == 0) return j;  // no scenario on a road
  j["passable"] = {{"n", c[3]}, {"successes", c[4]}};
  j["impassable"] = {{"n", c[5]}, {"safe_stops", c[6]}};
  return j;
}

}  // namespace

json family_outcomes(const std::vector<CompareRun>& runs) {
  std::vector<std::pair<std::string, OutcomeCounts>> count;
  for (const CompareRun& r : runs) {
    const std::string family = r.family.label();
    auto it =
        std::find_if(count.begin(), count.end(), [&](const auto& e) { return e.first == family; });
    if (it == count.end()) it = count.insert(count.end(), {family, {}});
    auto& c = it->second;
    ++c[0];
    c[1] += r.metrics.success();
    c[2] += r.metrics.collision;
    if (!r.passable.known) continue;
    if (r.passable.passable) {
      ++c[3];
      c[4] += r.metrics.success();
    } else {
      ++c[5];
      c[6] += !r.metrics.collision;
    }
  }
  json out = json::array();
  for (const auto& [family, c] : count) out.push_back(outcome_json(family, c));
  return out;
}

// The claims for one pair of families.
std::vector<json> claims_for(const Pairs& by, const Duel& p, std::uint64_t seed) {
  return {claim_lateral_distance(by, p, seed), claim_smoothness(by, p, seed),
          claim_narrow_gate(by, p, seed), claim_longitudinal(by, p, seed)};
}

// Which factor carries claim k: the shape if it holds with the zone fixed at either rule, the
// zone if it holds with the shape fixed at either; both, or neither.
json ablation(const Pairs& by, std::size_t k, std::uint64_t seed) {
  static const std::vector<std::pair<std::string, Duel>> kPairs = {
      {"shape, clothoid zone", {"clothoid", "circular/clothoid"}},
      {"shape, circular zone", {"clothoid/circular", "circular"}},
      {"zone, clothoid shape", {"clothoid", "clothoid/circular"}},
      {"zone, circular shape", {"circular/clothoid", "circular"}}};
  json out = json::object(), pairs = json::array();
  int shape = 0, zone = 0;
  for (const auto& [factor, duel] : kPairs) {
    const json c = claims_for(by, duel, seed)[k];
    pairs.push_back({{"factor", factor},
                     {"first", duel.first},
                     {"second", duel.second},
                     {"verdict", c["verdict"]},
                     {"scenarios_compared", c["scenarios_compared"]},
                     {"statistics", c["statistics"]}});
    (factor.rfind("shape", 0) == 0 ? shape : zone) += c["verdict"] == "holds";
  }
  out["pairs"] = pairs;
  out["carried_by"] = shape == 2 && zone == 2 ? "both"
                      : shape == 2            ? "shape"
                      : zone == 2             ? "zone"
                                              : "neither factor alone";
  return out;
}

json check_claims(const std::vector<CompareRun>& runs, std::uint64_t seed) {
  Pairs by;
  std::set<std::string> labels;
  for (const CompareRun& r : runs) {
    by[r.scenario][r.family.label()] = &r;
    labels.insert(r.family.label());
  }
  std::vector<json> claims = claims_for(by, Duel{}, seed);
  if (labels.count("circular/clothoid") && labels.count("clothoid/circular"))
    for (std::size_t k = 0; k < claims.size(); ++k) claims[k]["ablation"] = ablation(by, k, seed);
  return json(claims);
}

namespace {

// The outcomes table of compare.md, and each family against clothoid.
std::string outcomes_markdown(const json& outcomes, const json& external) {
  std::string md;
  char line[600];
  md +=
      "\n### Outcomes per family\n\nSuccess: completed (goal reached or end of the road) without "
      "collision; for a CommonRoad file, a valid solution by CommonRoad's own checks (start, KS "
      "feasibility, obstacles and road boundary at the time steps, goal); the interval is "
      "Wilson's, 95 %. On a road, a scenario is passable when beside every obstacle a free width "
      "of 2 dc_min + a cell (3.05 m) remains; on the impassable ones a safe stop (no collision) is "
      "the right outcome.\n\n| family | n | successes | success rate | 95 % interval | collision "
      "rate | stop rate | passable: successes | impassable: safe stops |\n"
      "|---|---:|---:|---:|---|---:|---:|---:|---:|\n";
  for (const json& f : outcomes) {
    auto split = [&](const char* key, const char* count) {
      return f.contains(key) ? std::to_string(f[key][count].get<int>()) + " of " +
                                   std::to_string(f[key]["n"].get<int>())
                             : std::string("–");
    };
    std::snprintf(
        line, sizeof line,
        "| %s | %d | %d | %.1f %% | [%.1f, %.1f] %% | %.1f %% | %.1f %% | %s | %s |\n",
        f["family"].get<std::string>().c_str(), f["n"].get<int>(), f["successes"].get<int>(),
        100 * f["success_rate"].get<double>(), 100 * f["success_wilson_95"][0].get<double>(),
        100 * f["success_wilson_95"][1].get<double>(), 100 * f["collision_rate"].get<double>(),
        100 * f["stop_rate"].get<double>(), split("passable", "successes").c_str(),
        split("impassable", "safe_stops").c_str());
    md += line;
  }
  for (const json& e : external)
    md += "\n" + e["family"].get<std::string>() + " against clothoid, success paired on " +
          std::to_string(e["pairs"].get<int>()) + " scenarios: better on " +
          std::to_string(e["better"].get<int>()) + ", worse on " +
          std::to_string(e["worse"].get<int>()) +
          "; sign test p = " + brief(e["sign_test_p"].get<double>(), 3) + ".\n";
  return md;
}

}  // namespace

std::string write_comparison(const std::filesystem::path& dir, const std::vector<CompareRun>& runs,
                             const SimConfig& base, int threads,
                             const std::vector<std::string>& errors) {
  json table = json::array();
  std::string csv = "scenario,family";
  const RunMetrics none;
  for_each_metric(none, [&](const MetricField& f, const auto&) {
    if (f.csv) csv += std::string(",") + f.csv;
  });
  csv += "\n";
  std::string md =
      "| scenario | family | outcome | time [s] | min clearance [m] | LSD [m] | rms e [m] | rms δ̇ "
      "[rad/s] | rms ψ̈ [rad/s²] | max β [rad] | fallback | p50 [µs] |\n"
      "|---|---|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|\n";
  char line[600];
  for (const CompareRun& r : runs) {
    const RunMetrics& m = r.metrics;
    json j = metrics_json(m);
    j["scenario"] = r.scenario;
    j["file"] = recorded_path(r.file);
    j["family"] = r.family.label();
    if (r.passable.known) {
      j["passable"] = r.passable.passable;
      j["narrowest_gap"] =
          std::isfinite(r.passable.narrowest) ? json(r.passable.narrowest) : json();
    }
    j.erase("real_time_factor");  // wall_seconds stays: a timing field, like the latencies
    table.push_back(j);
    csv += csv_row(r);
    const std::string outcome = m.collision
                                    ? "collision (" + m.collision_with + ")"
                                    : (m.completed ? "completed" : "stopped / not completed");
    std::snprintf(
        line, sizeof line,
        "| %s | %s | %s | %.1f | %.2f | %s | %.2f | %.4f | %.4f | %.4f | %d | %.0f |\n",
        r.scenario.c_str(), r.family.label().c_str(), outcome.c_str(), m.time, m.min_clearance,
        std::isfinite(lsd_min(m)) ? (std::to_string(lsd_min(m)).substr(0, 5)).c_str() : "–",
        m.rms_lateral_error, m.rms_steering_rate, m.rms_yaw_accel, m.max_sideslip,
        m.fallback_cycles, m.latency_p50_us);
    md += line;
  }
  const json claims = check_claims(runs, base.seed);
  const json outcomes = family_outcomes(runs);
  md +=
      "\nLSD: the smallest lateral security distance while passing an obstacle. Latency: planning "
      "only, per cycle "
      "(timing fields vary run to run).\n\n### The paper's claims\n\n";
  for (const json& c : claims) {
    md += "- **" + c["verdict"].get<std::string>() + "**: " + c["claim"].get<std::string>() + " (" +
          std::to_string(c["scenarios_compared"].get<int>()) +
          " paired scenario(s); figures in compare.json)\n";
    for (const auto& [metric, st] : c["statistics"].items())
      md += "  - " + metric + ": " + st["verdict"].get<std::string>() + ", " +
            st["reason"].get<std::string>() + "; sign test p = " + brief(st["sign_test_p"], 3) +
            "\n";
    if (!c.contains("ablation")) continue;
    md += "  - ablation, carried by: " + c["ablation"]["carried_by"].get<std::string>() + "\n";
    for (const json& a : c["ablation"]["pairs"])
      md += "    - " + a["factor"].get<std::string>() + " (" + a["first"].get<std::string>() +
            " against " + a["second"].get<std::string>() + "): " + a["verdict"].get<std::string>() +
            ", " + std::to_string(a["scenarios_compared"].get<int>()) + " pairs\n";
  }
  const json external = pairs_against_clothoid(runs, base.seed, true);
  const json against = pairs_against_clothoid(runs, base.seed, false);
  md += outcomes_markdown(outcomes, against);
  md +=
      "\nPlots: `compare_success.png` (success rate per family, Wilson 95 % interval), "
      "`compare_pairs.png` (paired differences per claim and metric).\n";
  if (!errors.empty()) {
    md += "\n### Files that did not load (" + std::to_string(errors.size()) + ")\n\n";
    for (const std::string& e : errors) md += "- " + e + "\n";
  }
  json out = {{"provenance", provenance(threads, base.seed, sim_config_json(base))},
              {"runs", table},
              {"families", outcomes},
              {"claims", claims},
              {"load_errors", errors}};
  if (!external.empty()) out["external"] = external;
  out["against_clothoid"] = against;
  if (mpi::active()) out["provenance"]["mpi_ranks"] = mpi::size();
  if (!mpi::is_root()) return md;  // rank 0 writes
  write_file_atomic(dir / "compare.json", out.dump(1) + "\n");
  write_file_atomic(dir / "compare.csv", csv);
  write_file_atomic(dir / "compare.md", md);
  run_plot_script("plot_compare.py", {dir.string()});  // compare_success.png, compare_pairs.png
  return md;
}

}  // namespace tentacles::studies
