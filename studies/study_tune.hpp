// Offline tuning of the planner: a0, a1, a2, a dc scale and an Lc scale, by NLopt, on a training
// set of scenarios, reported on a held-out test set. The problem is a plain object (names,
// bounds, start, objective); a small adapter hands it to NLopt.
#pragma once

#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "tentacles/base/field_table.hpp"
#include "tentacles/formats/scenario_reader.hpp"
#include "tentacles/sim/simulation.hpp"

namespace tentacles::studies {

// [s] the throughput target for a 200-evaluation tune on 10 scenarios, on 2 cores.
inline constexpr double kTune200x10TargetSeconds = 30.0;

// The per-scenario objective: a large fixed penalty per collision or failure to complete, plus
// CommonRoad-style terms (docs/PAPER_NOTES.md: lateral error, steering angle and rate, acceleration
// and jerk, time), each weighted here and nowhere else.
struct ObjectiveWeights {
  double failure_penalty{1000.0};  // collision, or not completed within the duration
  double lateral_error{1.0};       // × rms lateral error to the reference [m]
  double steer{1.0};               // × rms steering angle [rad]
  double steer_rate{1.0};          // × rms steering rate [rad/s]
  double accel{0.1};               // × rms acceleration [m/s²]
  double jerk{0.1};                // × rms jerk [m/s³]
  double time{1.0};                // × time / scenario duration
};

const FieldTable<ObjectiveWeights>& objective_fields();  // field_table.hpp

struct ScenarioTerms {
  double total, penalty, lateral_error, steer, steer_rate, accel, jerk, time;
};
ScenarioTerms scenario_objective(const RunMetrics& m, double duration, const ObjectiveWeights& w);

struct TuneParam {
  std::string name;  // a0, a1, a2, dc, Lc, or SECTION.FIELD
  double lower, upper, start;
};

struct TuneProblem {
  std::vector<TuneParam> params;
  // Applies x to a configuration: a0..a2 are normalised to sum 1 (only their ratios matter);
  // dc and Lc are scales of the paper's dc(v) and Lc(v).
  SimConfig configure(const SimConfig& base, const std::vector<double>& x) const;
};

// `bounds` (--bounds) over `defaults` (a family's, for the params it names among `names`).
TuneProblem make_problem(const std::string& names, const std::string& bounds,
                         const std::string& defaults = "");

// What an agent's tune varies when --params is not given (--bounds syntax for the bounds): the
// tentacle families their weights, dc and Lc; frenet its cost weights (k_lon keeps the scale);
// idm_lane its IDM parameters and lane margin. Every family five parameters.
struct FamilyTuning {
  std::string params, bounds;
};
FamilyTuning family_tuning(const SimConfig& config);  // of agent_name(config)
// An InputError for a parameter the agent does not read: a0..Lc off the tentacles, another
// agent's own section (frenet.*, idm_lane.*).
void check_params_act(const TuneProblem& problem, const SimConfig& config);

// A suite's files in order, alternately to training (the first) and test, so that both halves
// sample the whole suite.
std::pair<std::vector<std::filesystem::path>, std::vector<std::filesystem::path>> split_alternately(
    const std::vector<std::filesystem::path>& files);

// Mean objective of a parameter point over a scenario set (common random numbers), with the terms.
struct ScenarioSet {
  std::vector<Scenario> scenarios;
  std::vector<SimConfig> configs;  // each scenario's own overrides on top of the base
};
// Every file loaded; without `errors` a bad one throws, with it its message ("file: place:
// value") is recorded there and on stderr and the file left out.
ScenarioSet load_set(const std::vector<std::filesystem::path>& files, const SimConfig& base,
                     const ScenarioLoad& data_root, std::vector<std::string>* errors = nullptr);
double evaluate(const TuneProblem& p, const std::vector<double>& x, const ScenarioSet& set,
                const ObjectiveWeights& w, int jobs, std::vector<ScenarioTerms>& terms);

struct TuneOptions {
  std::string algorithm{"LN_BOBYQA"};  // or GLOBAL+LOCAL, e.g. GN_DIRECT_L+LN_BOBYQA
  int budget{40};                      // objective evaluations in all
  std::uint64_t seed{1};
  int jobs{2};  // scenario runs in parallel inside one evaluation
  bool resume{false};
  bool progress{true};  // a progress line on stderr
  bool plots{true};     // DIR/convergence.png
};

// Starts the tuned parameters from a params file's values (tune's best_params.json format:
// planner.a0/a1/a2, fan.dc_scale, fan.lc_scale); those it does not name keep their defaults. A
// value outside the parameter's bounds is an input error naming `file` and the key.
void start_from(const nlohmann::json& params, const std::string& file, TuneProblem& problem);

// What a tune found: its markdown, and the parameters whose best value lies on a bound (within
// 1 % of the range), where the family may not be at its best.
struct TuneOutcome {
  std::string markdown;
  std::vector<std::string> on_bound;
};

// Runs the study: writes DIR/log.csv (one row an evaluation, appended as it completes),
// DIR/tune.json, DIR/tune.md and DIR/best_params.json (the best point as a params file for
// --params).
TuneOutcome run_tuning(const TuneProblem& problem, const std::vector<std::filesystem::path>& train,
                       const std::vector<std::filesystem::path>& test, const SimConfig& base,
                       const TuneOptions& options, const ScenarioLoad& data_root,
                       const std::filesystem::path& dir);

}  // namespace tentacles::studies
