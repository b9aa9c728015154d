// The study drivers: the claim checks on either side of each threshold, the objective's
// determinism, a short tune that improves on its start, and resume.
#include <algorithm>
#include <cmath>
#include <fstream>

#include "passability.hpp"
#include "scenario_gen.hpp"
#include "study_compare.hpp"
#include "study_tune.hpp"
#include "suites.hpp"
#include "tentacles/base/error.hpp"
#include "tentacles/formats/scenario_reader.hpp"
#include "tentacles/planner/fan.hpp"
#include "tentacles/sim/agents.hpp"
#include "test_support.hpp"

using namespace tentacles;
using namespace tentacles::studies;

namespace {

RunMetrics metrics(bool completed, bool collision, double lsd, double steer_rate, double yaw_accel,
                   double sideslip, int fallback) {
  RunMetrics m;
  m.completed = completed;
  m.collision = collision;
  m.lateral_security_distance = {lsd};
  m.rms_steering_rate = steer_rate;
  m.rms_yaw_accel = yaw_accel;
  m.max_sideslip = sideslip;
  m.fallback_cycles = fallback;
  return m;
}

std::string verdict(const nlohmann::json& claims, int k) {
  return claims[k]["verdict"].get<std::string>();
}

// n scenarios "s0", "s1", …, each run by both families with the metrics `make` gives for scenario
// i (a clothoid and a circular run).
template <class Make>
std::vector<CompareRun> paired_runs(int n, Make make, const std::string& prefix = "s") {
  std::vector<CompareRun> runs;
  for (int i = 0; i < n; ++i) {
    const auto [c, r] = make(i);
    runs.push_back({prefix + std::to_string(i), "", Family::clothoid, c});
    runs.push_back({prefix + std::to_string(i), "", Family::circular, r});
  }
  return runs;
}

// The verdict comes from the bootstrap interval of the paired differences, and needs 30 pairs.
TEST(Claims, LateralSecurityDistanceEitherSide) {
  auto lsd = [](int n, double clothoid) {
    return check_claims(paired_runs(n, [&](int i) {
      const double jitter = 0.01 * (i % 7);
      return std::pair{metrics(true, false, clothoid + jitter, 1, 1, 1, 0),
                       metrics(true, false, 1.1 + jitter, 1, 1, 1, 0)};
    }));
  };
  EXPECT_EQ(verdict(lsd(30, 1.0), 0), "holds");
  EXPECT_EQ(verdict(lsd(30, 1.2), 0), "fails");
  EXPECT_EQ(verdict(lsd(30, 1.1), 0), "undetermined");  // no difference
  const nlohmann::json few = lsd(29, 1.0);              // clear, but too few pairs
  EXPECT_EQ(verdict(few, 0), "undetermined");
  const nlohmann::json& st = few[0]["statistics"]["lateral_security_distance"];
  EXPECT_EQ(st["n"], 29);
  EXPECT_NEAR(st["median_difference"].get<double>(), -0.1, 1e-12);
  EXPECT_LT(st["interval_95"][1].get<double>(), 0.0);
  EXPECT_NEAR(st["sign_test_p"].get<double>(), 2.0 / std::pow(2.0, 29), 1e-15);
  // A collision takes the scenario out of the comparison.
  const nlohmann::json hit = check_claims(paired_runs(30, [](int) {
    return std::pair{metrics(true, true, 0.5, 1, 1, 1, 0), metrics(true, false, 1.1, 1, 1, 1, 0)};
  }));
  EXPECT_EQ(verdict(hit, 0), "undetermined");
  EXPECT_EQ(hit[0]["scenarios_compared"], 0);
}

TEST(Claims, SmoothnessNeedsAllFour) {
  // Both steered (rms 0.01 rad) unless `steered` is false; lateral jerk as the fourth metric.
  auto run = [](double sr, double ya, double ss, double jk, bool steered = true) {
    return check_claims(paired_runs(30, [&](int i) {
      const double j = 0.001 * (i % 5);
      RunMetrics c = metrics(true, false, 1, sr + j, ya + j, ss + j, 0);
      RunMetrics r = metrics(true, false, 1, 0.5 + j, 0.5 + j, 0.5 + j, 0);
      c.lat_jerk.rms = jk + j;
      r.lat_jerk.rms = 0.5 + j;
      c.long_jerk.rms = 0.7 + j;  // longitudinally rougher: its own claim, not this one
      r.long_jerk.rms = 0.5 + j;
      c.rms_steer = r.rms_steer = steered ? 0.01 : 0.0;
      return std::pair{c, r};
    }));
  };
  EXPECT_EQ(verdict(run(0.4, 0.4, 0.4, 0.4), 1), "holds");
  EXPECT_EQ(verdict(run(0.6, 0.4, 0.4, 0.4), 1), "fails");
  EXPECT_EQ(verdict(run(0.4, 0.6, 0.4, 0.4), 1), "fails");
  EXPECT_EQ(verdict(run(0.4, 0.4, 0.6, 0.4), 1), "fails");
  EXPECT_EQ(verdict(run(0.4, 0.4, 0.4, 0.6), 1), "fails");
  // No difference on one metric leaves the claim open.
  const nlohmann::json open = run(0.5, 0.4, 0.4, 0.4);
  EXPECT_EQ(verdict(open, 1), "undetermined");
  EXPECT_EQ(open[1]["statistics"]["rms_steering_rate"]["verdict"], "undetermined");
  EXPECT_EQ(open[1]["statistics"]["rms_yaw_accel"]["verdict"], "holds");
  EXPECT_EQ(open[1]["statistics"]["rms_lat_jerk"]["verdict"], "holds");
  EXPECT_EQ(verdict(open, 3), "fails");  // the longitudinal claim, judged apart
  // Where neither steered the motion says nothing either way: listed, not counted.
  const nlohmann::json straight = run(0.4, 0.4, 0.4, 0.4, false);
  EXPECT_EQ(straight[1]["scenarios_compared"], 0);
  EXPECT_EQ(straight[1]["figures"][0]["why_not_compared"], "neither family steered");
}

TEST(Claims, NarrowGate) {
  auto run = [](int n, bool clothoid_completes, bool circular_completes) {
    return check_claims(paired_runs(
        n,
        [&](int) {
          return std::pair{metrics(clothoid_completes, false, 1, 1, 1, 1, 0),
                           metrics(circular_completes, false, 1, 1, 1, 1, 50)};
        },
        "narrow_gate_"));
  };
  EXPECT_EQ(verdict(run(30, true, false), 2), "holds");
  EXPECT_EQ(verdict(run(30, false, true), 2), "fails");
  EXPECT_EQ(verdict(run(30, true, true), 2), "undetermined");  // both pass: no difference
  EXPECT_EQ(verdict(run(2, true, false), 2), "undetermined");  // the two shipped gates: too few
}

TEST(Compare, FamilySpecsNameAShapeAndAZone) {
  EXPECT_EQ(parse_family_spec("circular/clothoid").label(), "circular/clothoid");
  EXPECT_EQ(parse_family_spec("circular/clothoid").shape, Family::circular);
  EXPECT_EQ(to_string(parse_family_spec("clothoid").zone), "own");
  EXPECT_THROW(parse_family_spec("clothoid/square"), InputError);
  EXPECT_THROW(parse_family_spec("spline/clothoid"), InputError);
  // The zone swaps only dc: circular arcs with the clothoid's dc(v), and the reverse.
  FanParams p;
  const Fan own = make_fan(Family::circular, p, 8.0, 0.0);
  p.zone = ZoneRule::clothoid;
  const Fan swapped = make_fan(Family::circular, p, 8.0, 0.0);
  EXPECT_DOUBLE_EQ(swapped.dc, clothoid_dc(8.0));
  EXPECT_EQ(swapped.tentacles.size(), own.tentacles.size());
  EXPECT_EQ(swapped.tentacles.back().kappa0, own.tentacles.back().kappa0);
  p.zone = ZoneRule::circular;
  EXPECT_DOUBLE_EQ(make_fan(Family::clothoid, p, 8.0, 0.0).dc, own.dc);
}

// The ablation says which factor carries a claim: here the lateral distance shrinks with the
// clothoid's zone, whatever the shape.
TEST(Compare, TheAblationNamesTheFactorThatCarriesAClaim) {
  std::vector<CompareRun> runs;
  for (int i = 0; i < 30; ++i) {
    const std::string s = "s" + std::to_string(i);
    const double j = 0.01 * (i % 3);
    runs.push_back({s, "", {Family::clothoid}, metrics(true, false, 1.0 + j, 1, 1, 1, 0)});
    runs.push_back(
        {s, "", {Family::circular, ZoneRule::clothoid}, metrics(true, false, 1.0 + j, 1, 1, 1, 0)});
    runs.push_back(
        {s, "", {Family::clothoid, ZoneRule::circular}, metrics(true, false, 1.5 + j, 1, 1, 1, 0)});
    runs.push_back({s, "", {Family::circular}, metrics(true, false, 1.5 + j, 1, 1, 1, 0)});
  }
  const nlohmann::json claims = check_claims(runs);
  EXPECT_EQ(verdict(claims, 0), "holds");
  EXPECT_EQ(claims[0]["ablation"]["carried_by"], "zone");
  EXPECT_EQ(claims[0]["ablation"]["pairs"][0]["verdict"], "undetermined");  // shape: no effect
  EXPECT_EQ(claims[0]["ablation"]["pairs"][2]["verdict"], "holds");
}

TEST(Suites, PaperIsTheShippedScenariosAndAnUnknownNameIsRefused) {
  const std::filesystem::path shipped =
      std::filesystem::path(TENTACLES_TEST_SOURCE_DIR) / "datasets" / "scenarios";
  std::size_t count = 0;
  for (const auto& e : std::filesystem::directory_iterator(shipped))
    count += e.path().extension() == ".json";
  const auto dir = tentacles::testing::temp_dir("suites");
  const auto files = suite_files("paper", "", dir);
  EXPECT_EQ(files.size(), count);
  EXPECT_TRUE(std::is_sorted(files.begin(), files.end()));
  EXPECT_THROW(suite_files("nope", "", dir), InputError);
}

// The gates suite: reproducible, named for the gate claim, its gaps spread over kGateGaps, each
// gap the room the two blocks leave, loaded under the paper's gate conditions.
TEST(Suites, GatesAreReproducibleAndLeaveTheirDrawnGap) {
  const auto a = write_gate_suite(tentacles::testing::temp_dir("gates_a"), 3, 12);
  const auto b = write_gate_suite(tentacles::testing::temp_dir("gates_b"), 3, 12);
  ASSERT_EQ(a.size(), 12u);
  double narrowest = INFINITY, widest = 0.0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].filename(), b[i].filename());
    EXPECT_NE(a[i].filename().string().find("narrow_gate_s3_"), std::string::npos);
    std::ifstream fa(a[i]), fb(b[i]);
    const std::string ta((std::istreambuf_iterator<char>(fa)), {}),
        tb((std::istreambuf_iterator<char>(fb)), {});
    EXPECT_EQ(ta, tb);
    SimConfig cfg;
    const Scenario sc = load_scenario(a[i], cfg, "");
    EXPECT_EQ(to_string(cfg.speed.mode), "constant");
    EXPECT_EQ(to_string(cfg.controller.path_frame), "heading");
    EXPECT_EQ(cfg.vehicle.accel_max, 2.0);
    ASSERT_EQ(sc.world.obstacles.size(), 2u);
    const Obstacle &l = sc.world.obstacles[0], &r = sc.world.obstacles[1];
    const double gap = (l.center.y() - 0.5 * l.width) - (r.center.y() + 0.5 * r.width);
    const GateDifficulty g = gate_difficulty(3, static_cast<int>(i));
    EXPECT_NEAR(gap, g.gap, 1e-9);
    EXPECT_NEAR(l.center.y() + 0.5 * l.width, 5.25, 1e-9);  // the blocks reach the road's edges
    EXPECT_GE(std::min(l.width, r.width), 1.0 - 1e-9);
    EXPECT_GE(g.speed, 6.0);
    EXPECT_LE(g.speed, 15.0);
    narrowest = std::min(narrowest, gap);
    widest = std::max(widest, gap);
  }
  EXPECT_GE(narrowest, kGateGaps[0]);
  EXPECT_LE(widest, kGateGaps[1]);
  EXPECT_LT(narrowest, 2.0 * clothoid_dc(6.0));  // some admit no zone, some every one
  EXPECT_GT(widest, 2.0 * 2.0 * 1.8);
}

TEST(Compare, OutcomesPerFamilyCarryTheirWilsonInterval) {
  const auto dir = tentacles::testing::temp_dir("compare_outcomes");
  const std::vector<CompareRun> runs = paired_runs(10, [](int i) {
    return std::pair{metrics(i < 8, false, 1, 1, 1, 1, 0), metrics(true, i < 5, 1, 1, 1, 1, 0)};
  });
  write_comparison(dir, runs, SimConfig{}, 1);
  nlohmann::json out;
  std::ifstream(dir / "compare.json") >> out;
  const nlohmann::json& f = out["families"];
  ASSERT_EQ(f.size(), 2u);
  EXPECT_EQ(f[0]["family"], "clothoid");
  EXPECT_EQ(f[0]["successes"], 8);
  EXPECT_NEAR(f[0]["success_wilson_95"][0].get<double>(), 0.49016, 1e-4);  // 8 of 10
  EXPECT_NEAR(f[0]["stop_rate"].get<double>(), 0.2, 1e-12);
  EXPECT_EQ(f[1]["successes"], 5);
  EXPECT_NEAR(f[1]["collision_rate"].get<double>(), 0.5, 1e-12);
}

// A gate 3.6 m wide at 10 m/s: the paper's dc (1.88 m) makes a 3.76 m zone that does not fit, a
// smaller dc scale does.
std::filesystem::path tight_gate(const std::filesystem::path& dir) {
  std::ofstream(dir / "gate.json") << R"({"name": "tight_gate", "duration": 12,
    "road": {"centerline": [[-20, 0], [120, 0]], "width_left": 5.25, "width_right": 5.25},
    "obstacles": [{"shape": "rectangle", "center": [60, 3.45], "length": 2, "width": 3.6},
                  {"shape": "rectangle", "center": [60, -3.45], "length": 2, "width": 3.6}],
    "ego": {"x": 0, "y": 0, "heading": 0, "speed": 10}, "target_speed": 10})";
  return dir / "gate.json";
}

TEST(Tune, ObjectiveIsDeterministic) {
  const auto dir = tentacles::testing::temp_dir("tune_det");
  SimConfig base;
  base.engine.engine = Engine::fast;
  base.engine.off_bin = OffBin::nearest;
  const ScenarioSet set = load_set({tight_gate(dir)}, base, "");
  const TuneProblem p = make_problem("dc", "");
  std::vector<ScenarioTerms> a, b;
  EXPECT_EQ(evaluate(p, {0.9}, set, ObjectiveWeights{}, 2, a),
            evaluate(p, {0.9}, set, ObjectiveWeights{}, 1, b));
}

// tune --params FILE starts from the file's values (best_params.json's sections); a value
// outside the bounds is refused with the file and the key.
TEST(Tune, StartsFromAParamsFile) {
  TuneProblem p = make_problem("a0,a1,a2,dc,Lc", "");
  const auto j = nlohmann::json::parse(
      R"({"planner": {"a0": 0.3, "a1": 0.2, "a2": 0.5}, "fan": {"dc_scale": 1.2}})");
  start_from(j, "best.json", p);
  EXPECT_DOUBLE_EQ(p.params[0].start, 0.3);
  EXPECT_DOUBLE_EQ(p.params[3].start, 1.2);
  EXPECT_DOUBLE_EQ(p.params[4].start, 1.0);  // not in the file: the default
  const auto out = nlohmann::json::parse(R"({"fan": {"lc_scale": 4.0}})");
  try {
    start_from(out, "best.json", p);
    ADD_FAILURE() << "a start outside the bounds was accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("best.json: /fan/lc_scale = 4"), std::string::npos)
        << e.what();
  }
}

// Any real-valued field of a params section tunes by name: the frenet peer's cost weights,
// from their defaults, within [0, twice the default] unless bounded otherwise.
TEST(Tune, AFieldOfAnySectionTunesByName) {
  TuneProblem p = make_problem("frenet.k_jerk,speed_policy.jerk_max", "speed_policy.jerk_max=1:5");
  ASSERT_EQ(p.params.size(), 2u);
  EXPECT_DOUBLE_EQ(p.params[0].start, FrenetParams{}.k_jerk);
  EXPECT_DOUBLE_EQ(p.params[0].upper, 2.0 * FrenetParams{}.k_jerk);
  EXPECT_DOUBLE_EQ(p.params[1].lower, 1.0);
  const SimConfig c = p.configure(SimConfig{}, {0.15, 4.0});
  EXPECT_DOUBLE_EQ(c.frenet.k_jerk, 0.15);
  EXPECT_DOUBLE_EQ(c.speed.jerk_max, 4.0);
  start_from(nlohmann::json::parse(R"({"frenet": {"k_jerk": 0.12}})"), "best.json", p);
  EXPECT_DOUBLE_EQ(p.params[0].start, 0.12);
  for (const char* bad : {"frenet.offsets", "frenet.nope", "nowhere.k", "simulation.plan_period"})
    EXPECT_THROW(make_problem(bad, ""), InputError) << bad;
}

// Each family tunes its own five by default, within bounds its rules accept at both ends; a
// parameter the agent does not read is refused.
TEST(Tune, EachFamilyTunesItsOwnParameters) {
  for (const char* agent : {"clothoid", "circular", "vh2008", "idm_lane", "frenet"}) {
    SimConfig c;
    set_agent(c, agent);
    const FamilyTuning own = family_tuning(c);
    const TuneProblem p = make_problem(own.params, "", own.bounds);
    EXPECT_EQ(p.params.size(), 5u) << agent;
    EXPECT_NO_THROW(check_params_act(p, c)) << agent;
    std::vector<double> lo, hi;
    for (const TuneParam& q : p.params) {
      EXPECT_TRUE(q.lower <= q.start && q.start <= q.upper) << agent << " " << q.name;
      lo.push_back(q.lower);
      hi.push_back(q.upper);
    }
    EXPECT_NO_THROW(p.configure(c, lo)) << agent;
    EXPECT_NO_THROW(p.configure(c, hi)) << agent;
  }
  SimConfig frenet;
  set_agent(frenet, "frenet");
  EXPECT_THROW(check_params_act(make_problem("a0", ""), frenet), InputError);
  EXPECT_THROW(check_params_act(make_problem("idm_lane.headway", ""), frenet), InputError);
  EXPECT_NO_THROW(check_params_act(make_problem("speed_policy.jerk_max", ""), frenet));
  // A field that must be positive starts its default bounds at a tenth of its value, not at 0.
  EXPECT_DOUBLE_EQ(make_problem("idm_lane.accel_max", "").params[0].lower,
                   0.1 * IdmLaneParams{}.accel_max);
  EXPECT_THROW(make_problem("idm_lane.accel_max", "idm_lane.accel_max=0:2"), InputError);
  // The family's bounds give way to --bounds, and pass over the params not tuned.
  SimConfig idm;
  set_agent(idm, "idm_lane");
  const TuneProblem q =
      make_problem("idm_lane.headway", "idm_lane.headway=1:2", family_tuning(idm).bounds);
  EXPECT_DOUBLE_EQ(q.params[0].lower, 1.0);
  const auto [train, test] = split_alternately({"a", "b", "c"});
  EXPECT_EQ(train, (Paths{"a", "c"}));
  EXPECT_EQ(test, Paths{"b"});
}

TEST(Tune, ShortTuneImprovesAndResumes) {
  const auto dir = tentacles::testing::temp_dir("tune_short");
  SimConfig base;
  base.engine.engine = Engine::fast;
  base.engine.off_bin = OffBin::nearest;
  const auto gate = tight_gate(dir);
  TuneOptions o;
  o.algorithm = "LN_BOBYQA";
  o.budget = 8;
  o.progress = false;
  o.plots = false;
  const TuneProblem p = make_problem("dc", "");
  run_tuning(p, {gate}, {gate}, base, o, "", dir / "run");
  const auto j = nlohmann::json::parse(std::ifstream(dir / "run" / "tune.json"));
  EXPECT_GE(j["train"]["default"].get<double>(), 1000.0);  // the paper's dc stops before the gate
  EXPECT_LT(j["train"]["best"].get<double>(), 100.0);      // a smaller one passes
  // Interrupted after 4 evaluations: the log keeps them, resume replays them and ends the same.
  std::ifstream in(dir / "run" / "log.csv");
  std::string text, line;
  for (int k = 0; k < 5 && std::getline(in, line); ++k) text += line + "\n";
  std::filesystem::create_directories(dir / "cut");
  std::ofstream(dir / "cut" / "log.csv") << text;
  o.resume = true;
  run_tuning(p, {gate}, {gate}, base, o, "", dir / "cut");
  const auto k = nlohmann::json::parse(std::ifstream(dir / "cut" / "tune.json"));
  EXPECT_EQ(k["resumed_evaluations"].get<int>(), 4);
  EXPECT_EQ(k["train"]["best"], j["train"]["best"]);
  EXPECT_EQ(k["params"]["dc"]["best"], j["params"]["dc"]["best"]);
}

// A budget of 2 with GLOBAL+LOCAL leaves the global phase a share of 0, which NLopt would read as
// no limit at all: the tune stops after its 2 evaluations all the same.
TEST(Tune, EveryBudgetIsKeptWhateverItsSplit) {
  const auto dir = tentacles::testing::temp_dir("tune_budget");
  SimConfig base;
  base.engine.engine = Engine::fast;
  const auto gate = tight_gate(dir);
  TuneOptions o;
  o.algorithm = "GN_DIRECT_L+LN_BOBYQA";
  o.progress = false;
  o.plots = false;
  for (const int budget : {1, 2, 3}) {
    o.budget = budget;
    const auto out = dir / ("b" + std::to_string(budget));
    run_tuning(make_problem("dc", ""), {gate}, {gate}, base, o, "", out);
    std::ifstream in(out / "log.csv");
    int lines = 0;
    for (std::string line; std::getline(in, line);) ++lines;
    EXPECT_EQ(lines, 1 + budget) << "budget " << budget;  // a header and one line an evaluation
  }
  // A log that the run does not replay is refused, though NLopt calls the objective that finds
  // it (NLopt would turn the error into its own failure and stop quietly).
  std::ifstream in(dir / "b3" / "log.csv");
  std::string header, first, rest;
  std::getline(in, header);
  std::getline(in, first);
  std::getline(in, rest);
  std::filesystem::create_directories(dir / "bad");
  std::ofstream(dir / "bad" / "log.csv")
      << header << "\n"
      << first << "\n"
      << "1,0.123456" << rest.substr(rest.find(',', 2)) << "\n";  // dc
  o.resume = true;
  try {
    run_tuning(make_problem("dc", ""), {gate}, {gate}, base, o, "", dir / "bad");
    ADD_FAILURE() << "a log that does not replay was accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("evaluation 1 does not replay"), std::string::npos)
        << e.what();
  }
}

}  // namespace

// The closed loop rasterises only the planner's reach each cycle (SimConfig::rasterize_full off);
// a run is bit-identical to one that fills the whole 800 × 800 grid: random roads at 6 and
// 10 m/s for every family, the reference engine, off-bin exact, predicted obstacles, the noisy
// simulated LIDAR, a ROS map and a CommonRoad recording.
TEST(ClosedLoop, RasterisingOnlyTheReachGivesTheSameRun) {
  struct Case {
    std::string name;
    Scenario scenario;
    SimConfig cfg;
  };
  std::vector<Case> cases;
  for (const Family f : {Family::clothoid, Family::circular, Family::vh2008})
    for (const std::uint64_t seed : {1u, 2u}) {
      SimConfig cfg;
      cfg.family = f;
      cfg.engine.engine = Engine::fast;
      cfg.engine.off_bin = OffBin::nearest;
      cases.push_back({to_string(f) + " seed " + std::to_string(seed),
                       random_road_scenario(seed, 10, seed == 1 ? 6.0 : 10.0, 25.0), cfg});
    }
  SimConfig exact;
  exact.engine.engine = Engine::fast;
  exact.engine.off_bin = OffBin::exact;
  exact.prediction.enabled = true;
  cases.push_back({"off-bin exact, predicted", random_road_scenario(3, 12, 8.0, 20.0), exact});
  SimConfig lidar;
  lidar.sensor.mode = SensorMode::lidar;
  lidar.sensor.lidar.noise_std = 0.05;
  lidar.seed = 7;
  cases.push_back({"lidar with noise", random_road_scenario(5, 10, 6.0, 20.0), lidar});
  SimConfig reference;
  reference.engine.engine = Engine::reference;
  cases.push_back({"reference", random_road_scenario(4, 10, 6.0, 8.0), reference});
  const auto shipped = std::filesystem::path(TENTACLES_TEST_SOURCE_DIR) / "datasets" / "scenarios";
  for (const std::filesystem::path& f :
       {shipped / "map_tsudanuma_corridor_robot.json",
        std::filesystem::path(TENTACLES_TEST_DATA_ROOT) / "commonroad" / "scenarios" /
            "USA_US101-4_1_T-1.xml"}) {
    SimConfig cfg;
    cfg.engine.engine = Engine::fast;
    cfg.engine.off_bin = OffBin::nearest;
    Scenario sc = load_scenario(f, cfg, TENTACLES_TEST_DATA_ROOT);
    cases.push_back({f.filename().string(), std::move(sc), cfg});
  }
  for (Case& c : cases) {
    SCOPED_TRACE(c.name);
    c.cfg.snapshot_every = 0;
    c.cfg.rasterize_full = true;
    const RunResult full = simulate(c.scenario, c.cfg);
    c.cfg.rasterize_full = false;
    const RunResult reach = simulate(c.scenario, c.cfg);
    ASSERT_GT(full.rows.size(), 20u);
    ASSERT_EQ(full.rows.size(), reach.rows.size());
    for (std::size_t i = 0; i < full.rows.size(); ++i) {
      const TrajectoryRow &a = full.rows[i], &b = reach.rows[i];
      ASSERT_TRUE(a.t == b.t && a.x == b.x && a.y == b.y && a.psi == b.psi && a.v == b.v &&
                  a.yaw_rate == b.yaw_rate && a.beta == b.beta && a.steer == b.steer &&
                  a.e == b.e && a.selected == b.selected && a.fallback == b.fallback)
          << "row " << i;
    }
    EXPECT_EQ(full.metrics.collision, reach.metrics.collision);
    EXPECT_EQ(full.metrics.completed, reach.metrics.completed);
    EXPECT_EQ(full.metrics.fallback_cycles, reach.metrics.fallback_cycles);
  }
}

// The gap of a gate against the paper's smallest zone, 2 × 1.4 m plus a 0.25 m cell.
TEST(Passability, AGateNarrowerThanTheSmallestZoneIsImpassable) {
  GateDifficulty g;
  g.speed = 6.0;
  g.offset = 0.5;
  g.at = 100.0;
  g.gap = 2.4;
  const Passability narrow = passability(suite_gate_scenario(g, "g"));
  ASSERT_TRUE(narrow.known);
  EXPECT_FALSE(narrow.passable);
  EXPECT_NEAR(narrow.narrowest, 2.4, 1e-9);
  EXPECT_DOUBLE_EQ(narrow.needed, 3.05);
  g.gap = 3.1;
  EXPECT_TRUE(passability(suite_gate_scenario(g, "g")).passable);
  // Blocks side by side on one stretch count together: 0.5 m on either side of one in the gap
  // is no way past.
  Scenario two = suite_gate_scenario(g, "g");
  Obstacle middle = two.world.obstacles[0];
  middle.center = {100.0, 0.5};
  middle.width = 2.1;
  two.world.obstacles.push_back(middle);
  EXPECT_FALSE(passability(two).passable);
  EXPECT_FALSE(passability(Scenario{}).known);  // no road to measure across
}
