// What a closed-loop run measures: one record, its fields listed once (for_each_metric), and the
// accumulator that fills it control step by control step. JSON, CSV and MPI serialisation all
// walk the same list, so a new metric is added in one place.
#pragma once

#include <chrono>
#include <cmath>
#include <cstddef>
#include <string>
#include <utility>
#include <vector>

#include "tentacles/agent/vehicle.hpp"
#include "tentacles/base/stage_timer.hpp"
#include "tentacles/sim/collision.hpp"

namespace tentacles {

using Costs = std::vector<std::pair<std::string, double>>;  // name, value; in order

struct RunMetrics {
  bool collision{false};
  std::string collision_with;  // "obstacle N" (or its label), "road edge" or "map"
  double collision_time{0.0};
  double collision_speed{0.0};   // [m/s] ego speed at the collision
  std::string collision_side;    // where the obstacle was: "front", "side" or "rear"
  bool collision_moving{false};  // the obstacle was moving
  bool has_goal{false};
  bool goal_reached{false};
  double goal_time{NAN};  // [s]
  // Scenario-defined costs (CommonRoad JB1, SA1, SM1, WX1 and their partial terms), in order;
  // added after the run by whoever runs that format (commonroad_costs.hpp).
  Costs costs;
  // The format's own verdict, where it defines one (CommonRoad: its solution checker's, added
  // after the run, commonroad_check.hpp); it, not completed-without-collision, is success.
  bool official{false};         // judged by it
  bool official_valid{false};   // every check passed
  std::string official_failed;  // the checks that failed, in order, comma-separated
  int official_first_step{-1};  // the earliest time step a check fails at (-1: none)
  int official_feasible_pairs{0}, official_pairs{0};  // KS-feasible pairs of states
  bool completed{false};
  double time{0.0};                               // [s] simulated
  double distance{0.0};                           // [m] driven
  double min_clearance{INFINITY};                 // [m] footprint to any obstacle
  std::vector<double> lateral_security_distance;  // [m] per obstacle, smallest gap while passing;
                                                  // NaN if never passed
  double rms_lateral_error{0}, max_lateral_error{0};  // [m] to the reference
  double rms_yaw_rate{0}, max_yaw_rate{0};            // [rad/s]
  double rms_yaw_accel{0};                            // [rad/s²]
  double max_sideslip{0};                             // [rad]
  double rms_steering_rate{0};                        // [rad/s]
  double max_lateral_accel{0};                        // [m/s²]
  double rms_jerk{0};                                 // [m/s³] of the acceleration vector
  // [m/s³] the longitudinal and the lateral jerk apart, rms and max: at the control rate, and
  // from the accelerations every plan period (the 0.1 s a planner's output is judged at).
  struct Jerk {
    double rms{0}, max{0}, rms_plan{0}, max_plan{0};
  };
  Jerk long_jerk, lat_jerk;
  double rms_accel{0};  // [m/s²]
  double rms_steer{0};  // [rad]
  int fallback_cycles{0};
  int search_cycles{0};  // cycles whose tentacle came from the speed search (adaptive policy)
  int plan_cycles{0};
  int reacting_vehicles{0};  // reactive traffic: vehicles that left their recording
  double latency_p50_us{0}, latency_p99_us{0}, latency_max_us{0};  // planning only
  // The agent's whole planning step (its step() when it plans) [µs], and the candidates its
  // planning calls checked (tentacles, trajectories) per µs of those calls: timings.
  double cycle_p50_us{0}, cycle_p99_us{0}, candidates_per_us{0};
  double wall_seconds{0};  // real time of the run
  // [s] real time in each stage of the loop (simulation.cpp), added up over the run: the grid
  // filled (sense), moving obstacles predicted into it, packed, planned (every planner call,
  // those of the speed search too), the speed policy and the choice of path, the tracking
  // controller, the collision check, the metrics and log, and the vehicle steps.
  using Stages = StageSeconds;
  Stages stages;

  // Success: the format's verdict when it gives one, else completed without a collision.
  bool success() const { return official ? official_valid : completed && !collision; }
};

// How each view shows a field. `json` is the key in metrics.json ('/' nests: "a/b" is a.b);
// `csv` the column in compare.csv, with its printf format (null: not a column); `shown` when the
// JSON key carries a value (collision details are null without a collision; the goal's keys
// exist only for a scenario with a goal; `never` is bookkeeping the views read otherwise).
struct MetricField {
  enum class Shown { always, if_collision, if_goal, if_official, never };
  const char* json;
  const char* csv;
  const char* csv_format;
  Shown shown;
};

// Calls f(field, member) for every member of RunMetrics in declaration order; the one list.
template <class Metrics, class F>
void for_each_metric(Metrics& m, F&& f) {
  using S = MetricField::Shown;
  f(MetricField{"collision", "collision", "%d", S::always}, m.collision);
  f(MetricField{"collision_with", nullptr, nullptr, S::if_collision}, m.collision_with);
  f(MetricField{"collision_time", nullptr, nullptr, S::if_collision}, m.collision_time);
  f(MetricField{"collision_speed", nullptr, nullptr, S::if_collision}, m.collision_speed);
  f(MetricField{"collision_side", nullptr, nullptr, S::if_collision}, m.collision_side);
  f(MetricField{"collision_moving", nullptr, nullptr, S::if_collision}, m.collision_moving);
  f(MetricField{"has_goal", nullptr, nullptr, S::never}, m.has_goal);
  f(MetricField{"goal_reached", nullptr, nullptr, S::if_goal}, m.goal_reached);
  f(MetricField{"goal_time", nullptr, nullptr, S::if_goal}, m.goal_time);
  f(MetricField{"commonroad_costs", nullptr, nullptr, S::always}, m.costs);
  f(MetricField{"official", nullptr, nullptr, S::never}, m.official);
  f(MetricField{"official/valid", nullptr, nullptr, S::if_official}, m.official_valid);
  f(MetricField{"official/failed", nullptr, nullptr, S::if_official}, m.official_failed);
  f(MetricField{"official/first_failing_step", nullptr, nullptr, S::if_official},
    m.official_first_step);
  f(MetricField{"official/feasible_pairs", nullptr, nullptr, S::if_official},
    m.official_feasible_pairs);
  f(MetricField{"official/pairs", nullptr, nullptr, S::if_official}, m.official_pairs);
  f(MetricField{"completed", "completed", "%d", S::always}, m.completed);
  f(MetricField{"time", "time", "%.2f", S::always}, m.time);
  f(MetricField{"distance", "distance", "%.2f", S::always}, m.distance);
  f(MetricField{"min_clearance", "min_clearance", "%.3f", S::always}, m.min_clearance);
  // JSON: the list and its smallest finite value; CSV: the smallest value.
  f(MetricField{"lateral_security_distance", "lateral_security_distance_min", "%.3f", S::always},
    m.lateral_security_distance);
  f(MetricField{"rms_lateral_error", "rms_lateral_error", "%.4f", S::always}, m.rms_lateral_error);
  f(MetricField{"max_lateral_error", "max_lateral_error", "%.4f", S::always}, m.max_lateral_error);
  f(MetricField{"rms_yaw_rate", "rms_yaw_rate", "%.5f", S::always}, m.rms_yaw_rate);
  f(MetricField{"max_yaw_rate", nullptr, nullptr, S::always}, m.max_yaw_rate);
  f(MetricField{"rms_yaw_accel", "rms_yaw_accel", "%.5f", S::always}, m.rms_yaw_accel);
  f(MetricField{"max_sideslip", "max_sideslip", "%.5f", S::always}, m.max_sideslip);
  f(MetricField{"rms_steering_rate", "rms_steering_rate", "%.5f", S::always}, m.rms_steering_rate);
  f(MetricField{"max_lateral_accel", "max_lateral_accel", "%.4f", S::always}, m.max_lateral_accel);
  f(MetricField{"rms_jerk", "rms_jerk", "%.4f", S::always}, m.rms_jerk);
  f(MetricField{"long_jerk/rms", "rms_long_jerk", "%.4f", S::always}, m.long_jerk.rms);
  f(MetricField{"long_jerk/max", nullptr, nullptr, S::always}, m.long_jerk.max);
  f(MetricField{"long_jerk/rms_plan", nullptr, nullptr, S::always}, m.long_jerk.rms_plan);
  f(MetricField{"long_jerk/max_plan", nullptr, nullptr, S::always}, m.long_jerk.max_plan);
  f(MetricField{"lat_jerk/rms", "rms_lat_jerk", "%.4f", S::always}, m.lat_jerk.rms);
  f(MetricField{"lat_jerk/max", nullptr, nullptr, S::always}, m.lat_jerk.max);
  f(MetricField{"lat_jerk/rms_plan", nullptr, nullptr, S::always}, m.lat_jerk.rms_plan);
  f(MetricField{"lat_jerk/max_plan", nullptr, nullptr, S::always}, m.lat_jerk.max_plan);
  f(MetricField{"rms_accel", nullptr, nullptr, S::always}, m.rms_accel);
  f(MetricField{"rms_steer", nullptr, nullptr, S::always}, m.rms_steer);
  f(MetricField{"fallback_cycles", "fallback_cycles", "%d", S::always}, m.fallback_cycles);
  f(MetricField{"search_cycles", nullptr, nullptr, S::always}, m.search_cycles);
  f(MetricField{"plan_cycles", nullptr, nullptr, S::always}, m.plan_cycles);
  f(MetricField{"reacting_vehicles", nullptr, nullptr, S::always}, m.reacting_vehicles);
  f(MetricField{"planning_latency_us/p50", "latency_p50_us", "%.1f", S::always}, m.latency_p50_us);
  f(MetricField{"planning_latency_us/p99", "latency_p99_us", "%.1f", S::always}, m.latency_p99_us);
  f(MetricField{"planning_latency_us/max", nullptr, nullptr, S::always}, m.latency_max_us);
  f(MetricField{"agent_cycle/p50_us", nullptr, nullptr, S::always}, m.cycle_p50_us);
  f(MetricField{"agent_cycle/p99_us", nullptr, nullptr, S::always}, m.cycle_p99_us);
  f(MetricField{"agent_cycle/candidates_per_us", nullptr, nullptr, S::always}, m.candidates_per_us);
  f(MetricField{"wall_seconds", nullptr, nullptr, S::always}, m.wall_seconds);
  f(MetricField{"stage_seconds/sense", nullptr, nullptr, S::always}, m.stages.sense);
  f(MetricField{"stage_seconds/predict", nullptr, nullptr, S::always}, m.stages.predict);
  f(MetricField{"stage_seconds/pack", nullptr, nullptr, S::always}, m.stages.pack);
  f(MetricField{"stage_seconds/plan", nullptr, nullptr, S::always}, m.stages.plan);
  f(MetricField{"stage_seconds/policy", nullptr, nullptr, S::always}, m.stages.policy);
  f(MetricField{"stage_seconds/track", nullptr, nullptr, S::always}, m.stages.track);
  f(MetricField{"stage_seconds/check", nullptr, nullptr, S::always}, m.stages.check);
  f(MetricField{"stage_seconds/measure", nullptr, nullptr, S::always}, m.stages.measure);
  f(MetricField{"stage_seconds/step", nullptr, nullptr, S::always}, m.stages.step);
}

// The smallest finite entry; INFINITY when there is none.
double finite_min(const std::vector<double>& v);

// The q-quantile (0 ≤ q ≤ 1) of sorted values: the element at index ⌊q·n⌋, the last for q = 1.
double percentile(const std::vector<double>& sorted, double q);

// The clearance metrics of one control step: min_clearance over every gap, and the lateral
// security distance of each obstacle the car is passing (beside it, within half a car length
// plus the obstacle's own size).
void record_gaps(const std::vector<ObstacleGap>& gaps, const VehicleParams& v, RunMetrics& m);

// What one control step contributes to the smoothness and tracking metrics.
struct StepSample {
  const VehicleState* state;
  double lateral_error;  // [m] unsigned, to the reference
};

// Sums of squares and maxima over the control steps of a run; finish() writes the rms values.
class MetricsAccumulator {
 public:
  // dt [s] between control steps; every plan_every-th step is a planning step.
  MetricsAccumulator(const VehicleState& start, double dt, int plan_every)
      : prev_(start), dt_(dt), plan_every_(plan_every) {}
  void add(const StepSample& sample, RunMetrics& m);
  void add_latency(double microseconds) { latencies_.push_back(microseconds); }
  // One planning step of the agent: its whole step [µs], and the candidates its planning calls
  // checked in `planning_us`.
  void add_cycle(double microseconds, std::size_t candidates, double planning_us) {
    cycles_.push_back(microseconds);
    candidates_ += candidates;
    planning_us_ += planning_us;
  }
  void finish(RunMetrics& m);

 private:
  VehicleState prev_;  // the state of the step before (steering, yaw rate, accelerations)
  double dt_;          // [s] between control steps
  int plan_every_;
  bool first_{true};
  std::size_t n_{0};
  double sq_e_{0}, sq_r_{0}, sq_sr_{0}, sq_ra_{0}, sq_j_{0}, sq_a_{0}, sq_d_{0};
  // The longitudinal and lateral jerk: sums of squares at the control rate and at the plan
  // rate, with the accelerations of the last planning step.
  double sq_jx_{0}, sq_jy_{0}, sq_px_{0}, sq_py_{0};
  double plan_ax_{0}, plan_ay_{0};
  std::size_t plans_{0};
  std::vector<double> latencies_, cycles_;
  std::size_t candidates_{0};
  double planning_us_{0};
};

}  // namespace tentacles
