// The default study, step by step:
//   1. fans/     the fan quantities and the Fig. 3-like figure data;
//   2. engine/   the table engines: memory, build time, agreement;
//   3. compare/  the five family specs on every shipped scenario, the claims;
//   4. tune/     a short tuning run on shipped and generated scenarios; tune_200x10/ the measured
//                200-evaluation tune on 10 scenarios;
//   5. compare_predict_moving/  the scenarios with moving obstacles, plain and predicted;
//   6. sweep_a0_a2/, sweep_dc_speed/  two parameter sweeps;
//   7. real/     every CommonRoad scenario of the data root, with a run folder each;
//   8. closed_loop/  the five family specs on the 25 track laps, the CommonRoad corpus, 100 roads
//                and 40 gates, and pooled;
//   9. tune_families/  every family tuned with one budget on the CommonRoad corpus's training half,
//                judged on its test half with defaults and tuned;
//  10. runs/     the paper's figures (Figs. 7 and 8, and the gate).
#include "default_study.hpp"

#include <algorithm>
#include <chrono>
#include <iostream>

#include "run_output.hpp"
#include "run_viewer.hpp"
#include "scenario_gen.hpp"
#include "study_compare.hpp"
#include "study_engine.hpp"
#include "study_fans.hpp"
#include "study_sweep.hpp"
#include "study_tune.hpp"
#include "study_tune_families.hpp"
#include "suites.hpp"
#include "tentacles/base/data_root.hpp"
#include "tentacles/base/io.hpp"
#include "tentacles/base/provenance.hpp"
#include "tentacles/formats/commonroad_solution.hpp"
#include "tentacles/formats/config_json.hpp"
#include "tentacles/formats/run.hpp"
#include "tentacles/formats/scenario_reader.hpp"

namespace tentacles::studies {

namespace {

// What every step shares.
struct Context {
  const DefaultStudy& study;
  SimConfig base;       // fast engine, nearest bin: the closed-loop commands' defaults
  std::string shipped;  // the shipped scenarios' folder, with a trailing '/'
  std::filesystem::path out(const std::string& sub) const { return study.out / sub; }
  std::filesystem::path scenario(const std::string& name) const { return shipped + name + ".json"; }
};

void fans_and_engine(const Context& c) {
  std::cout << "Fan quantities (clothoid and circular, delta0 = 0):\n"
            << run_fan_study(c.out("fans"), c.study.fan);
  const std::string engine = run_engine_study(c.out("engine"), c.study.fan);
  write_file_atomic(c.out("engine") / "tables.md", engine);
  std::cout << "\n" << engine;
}

// The three families and the shape × zone ablation: which of the two carries each claim.
const std::vector<FamilySpec> kFamilySpecs = {Family::clothoid,
                                              Family::circular,
                                              Family::vh2008,
                                              {Family::circular, ZoneRule::clothoid},
                                              {Family::clothoid, ZoneRule::circular}};

// The closed loop's agents: the five family specs and the two reference peers (peers/).
std::vector<FamilySpec> closed_loop_specs() {
  std::vector<FamilySpec> out = kFamilySpecs;
  for (const char* peer : {"idm_lane", "frenet"}) out.push_back(parse_family_spec(peer));
  return out;
}

// Returns the runs, which the closed loop's pooled comparison counts too.
std::vector<CompareRun> compare_shipped(const Context& c) {
  auto runs =
      run_comparison(scenario_list(c.shipped), closed_loop_specs(), c.base, c.study.data_root, 2);
  std::cout << "\n" << write_comparison(c.out("compare"), runs, c.base, 2);
  write_index(c.out("compare"), "");
  return runs;
}

// Random roads from seeds 1–4 (the arguments of the `tentacles generate` call that writes the
// same file are recorded in each).
Paths random_roads(const Context& c) {
  Paths out;
  for (const int seed : {1, 2, 3, 4}) {
    const std::filesystem::path f =
        c.out("tune") / "scenarios" / ("random_road_seed" + std::to_string(seed) + ".json");
    write_file_atomic(f, generated_scenario_json(random_road_scenario(seed, 6, 6.0),
                                                 {{"generator", "random_road"},
                                                  {"track", ""},
                                                  {"obstacles", 6},
                                                  {"seed", seed},
                                                  {"speed", 6.0},
                                                  {"duration", 0.0}})
                                 .dump(1) +
                             "\n");
    out.push_back(f);
  }
  return out;
}

TuneOptions short_tune() {
  TuneOptions tune;
  tune.algorithm = "GN_DIRECT_L+LN_BOBYQA";
  tune.budget = 30;
  tune.seed = 1;
  return tune;
}

// The paper's five parameters on a train/test split of shipped scenarios and random roads
// (train: seeds 1, 2; test: 3, 4).
void tune_short(const Context& c, const Paths& roads) {
  Paths train = {c.scenario("obstacle_avoidance_6mps"), c.scenario("narrow_gate_10mps"),
                 c.scenario("slalom_6mps"), roads[0], roads[1]};
  Paths test = {c.scenario("winding_road_6mps"), c.scenario("narrow_gate_15mps"),
                c.scenario("crossing_6mps"), roads[2], roads[3]};
  std::cout << "\n"
            << run_tuning(make_problem("a0,a1,a2,dc,Lc", ""), train, test, c.base, short_tune(),
                          c.study.data_root, c.out("tune"))
                   .markdown;
}

// The tuning-speed target, measured rather than projected: 200 evaluations on 10 scenarios
// (eight shipped ones, named so that new scenarios do not change the measure, and the random
// roads of seeds 1 and 2).
void tune_200x10(const Context& c, const Paths& roads) {
  Paths ten;
  for (const char* name :
       {"crossing_6mps", "map_tsudanuma_corridor_robot", "narrow_gate_10mps", "narrow_gate_15mps",
        "obstacle_avoidance_6mps", "oncoming_6mps", "slalom_6mps", "winding_road_6mps"})
    ten.push_back(c.scenario(name));
  ten.push_back(roads[0]);
  ten.push_back(roads[1]);
  TuneOptions bench = short_tune();
  bench.budget = 200;
  bench.plots = false;
  const auto t0 = std::chrono::steady_clock::now();
  run_tuning(make_problem("a0,a1,a2,dc,Lc", ""), ten, {roads[2]}, c.base, bench, c.study.data_root,
             c.out("tune_200x10"));
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  nlohmann::json names = nlohmann::json::array();
  for (const auto& f : ten) names.push_back(f.filename().string());
  write_file_atomic(
      c.out("tune_200x10") / "wall.json",
      nlohmann::json{{"provenance", provenance(bench.jobs, bench.seed, sim_config_json(c.base))},
                     {"algorithm", bench.algorithm},
                     {"scenarios", names},
                     {"evaluations", bench.budget},
                     {"wall_seconds", wall},
                     {"target_seconds", kTune200x10TargetSeconds},
                     {"jobs", bench.jobs}}
              .dump(1) +
          "\n");
}

// Prediction of moving obstacles against the plain grid, on the scenarios with moving ones.
void predict_moving(const Context& c) {
  SimConfig pm = c.base;
  pm.prediction.enabled = true;
  const Paths moving = {c.scenario("oncoming_6mps"), c.scenario("crossing_6mps")};
  const std::vector<FamilySpec> fams = {Family::clothoid, Family::circular};
  auto plain = run_comparison(moving, fams, c.base, c.study.data_root, 2);
  auto predicted = run_comparison(moving, fams, pm, c.study.data_root, 2);
  for (auto& r : predicted) r.scenario += " (predict_moving)";
  plain.insert(plain.end(), predicted.begin(), predicted.end());
  std::cout << "\n" << write_comparison(c.out("compare_predict_moving"), plain, pm, 2);
}

// The weights a0 × a2, and the dc scale × speed on the gate.
void sweeps(const Context& c) {
  std::cout << run_sweep({{"a0", 0.0, 1.0, 5}, {"a2", 0.0, 1.0, 5}},
                         {c.scenario("obstacle_avoidance_6mps"), c.scenario("slalom_6mps")}, c.base,
                         c.study.data_root, 2, c.out("sweep_a0_a2"), true);
  std::cout << run_sweep({{"dc", 0.7, 1.5, 5}, {"speed", 6.0, 15.0, 4}},
                         {c.scenario("narrow_gate_10mps")}, c.base, c.study.data_root, 2,
                         c.out("sweep_dc_speed"), true);
}

// One run per family, written with its plots (and a solution file for CommonRoad scenarios);
// with `viewer`, the clothoid run's cycles and viewer too (one, to keep results/ small).
void write_runs(const Context& c, const std::filesystem::path& file,
                const std::filesystem::path& dir, bool solution, bool viewer = false) {
  for (const Family fam : {Family::clothoid, Family::circular, Family::vh2008}) {
    SimConfig cfg = c.base;
    cfg.family = fam;
    cfg.record_cycles = viewer && fam == Family::clothoid;
    const Scenario sc = load_scenario(file, cfg, c.study.data_root);
    const RunResult r = run_scenario(sc, cfg);
    const std::filesystem::path run = dir / (sc.name + "_" + to_string(fam));
    write_run(run, sc, cfg, r, true);
    if (solution) write_file_atomic(run / "solution.xml", solution_xml(sc, cfg, r, "SM1"));
    if (cfg.record_cycles) write_viewer(run, cycles_json(sc, cfg, r));
  }
}

// Every CommonRoad scenario of the data root, per family, with a figure and a solution file.
void real_data(const Context& c) {
  const auto files =
      scenario_list(dataset_path("commonroad/scenarios", c.study.data_root).string());
  const std::vector<FamilySpec> fams = {Family::clothoid, Family::circular, Family::vh2008};
  std::cout << "\n"
            << write_comparison(c.out("real") / "commonroad",
                                run_comparison(files, fams, c.base, c.study.data_root, 2), c.base,
                                2);
  for (const auto& f : files) write_runs(c, f, c.out("real") / "commonroad_runs", true);
}

// The 25 TUMFTM tracks as lap scenarios: 12 seeded obstacles each, target 15 m/s, one lap (the
// `tentacles generate` arguments recorded in each file).
Paths lap_scenarios(const Context& c) {
  Paths out;
  for (const auto& csv : track_csvs(c.study.data_root)) {
    out.push_back(c.out("closed_loop") / "tracks" / (csv.stem().string() + ".json"));
    write_track_lap(csv, 7, csv.stem().string(), out.back());
  }
  return out;
}

// The closed loop with the five family specs and the two peers on the race tracks, the CommonRoad
// corpus (with recorded traffic, and again with reactive traffic, as nuPlan's CLS-NR and CLS-R), a
// 100-road slice of the roads suite and the gates suite; each suite's comparison in its folder, and
// all of them (recorded traffic) with the shipped scenarios' `shipped` pooled in all/, whose claims
// count every comparable pair (REPORT.md's closed-loop section reads them).
constexpr int kRoadsSlice = 100;  // roads of the roads suite the default study runs

void closed_loop(const Context& c, std::vector<CompareRun> shipped) {
  const std::vector<FamilySpec> fams = closed_loop_specs();
  const std::filesystem::path dir = c.out("closed_loop");
  std::vector<CompareRun> all = std::move(shipped);
  std::vector<std::string> all_errors;
  auto suite = [&](const std::string& name, const Paths& files, bool pooled = true,
                   const SimConfig* base = nullptr) {
    const SimConfig& cfg = base ? *base : c.base;
    std::vector<std::string> errors;
    const auto runs = run_comparison(files, fams, cfg, c.study.data_root, 2, &errors);
    write_comparison(dir / name, runs, cfg, 2, errors);
    if (pooled) {
      all.insert(all.end(), runs.begin(), runs.end());
      all_errors.insert(all_errors.end(), errors.begin(), errors.end());
    }
    std::cout << "Closed loop, " << name << ": " << runs.size() / fams.size()
              << " scenarios per family (" << errors.size() << " did not load)\n";
  };
  const bool full = c.study.full;
  suite("tracks",
        full ? suite_files("tracks", c.study.data_root, dir / "tracks") : lap_scenarios(c));
  suite("commonroad_corpus", commonroad_files(c.study.data_root));
  SimConfig reactive = c.base;
  reactive.traffic.mode = TrafficMode::reactive;
  suite("commonroad_corpus_reactive", commonroad_files(c.study.data_root), false, &reactive);
  suite("roads",
        write_road_suite(dir / "roads" / "scenarios", kRoadsSeed, full ? kRoads : kRoadsSlice));
  suite("gates", write_gate_suite(dir / "gates" / "scenarios", kGatesSeed, kGates));
  write_comparison(dir / "all", all, c.base, 2, all_errors);
}

// Every family at its best (tune --families): the five families, each over its own five
// parameters with one budget, on the corpus's files alternately to training and test, recorded
// traffic and the official verdicts.
constexpr int kFamiliesBudget = 40;

void tune_families(const Context& c) {
  TuneOptions o = short_tune();
  o.budget = kFamiliesBudget;
  const std::vector<FamilySpec> fams = {Family::clothoid, Family::circular, Family::vh2008,
                                        parse_family_spec("idm_lane"), parse_family_spec("frenet")};
  const auto [train, test] = split_alternately(commonroad_files(c.study.data_root));
  std::cout << "\n"
            << run_families_tuning(fams, train, test, c.base, o, c.study.data_root,
                                   c.out("tune_families"));
}

}  // namespace

void run_default_study(const DefaultStudy& study) {
  Context c{study, SimConfig{}, std::string(TENTACLES_SOURCE_DIR) + "/datasets/scenarios/"};
  c.base.fan = study.fan;
  c.base.engine.engine = Engine::fast;
  c.base.engine.off_bin = OffBin::nearest;
  nlohmann::json steps = nlohmann::json::object();
  const auto t0 = std::chrono::steady_clock::now();
  auto timed = [&](const char* name, auto&& step) {
    const auto t = std::chrono::steady_clock::now();
    step();
    steps[name] = std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
  };
  Paths roads;
  std::vector<CompareRun> shipped;
  timed("fans_engine", [&] { fans_and_engine(c); });
  timed("compare", [&] { shipped = compare_shipped(c); });
  timed("tune", [&] {
    roads = random_roads(c);
    tune_short(c, roads);
  });
  timed("tune_200x10", [&] { tune_200x10(c, roads); });
  timed("compare_predict_moving", [&] { predict_moving(c); });
  timed("sweeps", [&] { sweeps(c); });
  timed("real", [&] { real_data(c); });
  timed("closed_loop", [&] { closed_loop(c, std::move(shipped)); });
  timed("tune_families", [&] { tune_families(c); });
  timed("runs", [&] {
    for (const std::string name : {"obstacle_avoidance_6mps", "narrow_gate_10mps"})
      write_runs(c, c.scenario(name), c.out("runs"), false, name == "obstacle_avoidance_6mps");
  });
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  write_file_atomic(c.out("study.json"),
                    nlohmann::json{{"provenance", provenance(2, 1, sim_config_json(c.base))},
                                   {"full", study.full},
                                   {"wall_seconds", wall},
                                   {"step_seconds", steps}}
                            .dump(1) +
                        "\n");
}

}  // namespace tentacles::studies
