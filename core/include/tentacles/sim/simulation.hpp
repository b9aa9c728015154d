// The closed loop of the paper's §III-A. Every control step (10 ms), in this order:
//   1. sense    every plan period (100 ms): the observation at time t: the ego grid, from the
//               world or the simulated LIDAR, only inside the cells the agent asks for, and the
//               objects the sensor reports (sensing.hpp, observation.hpp);
//   2. plan     the agent (agent.hpp): its prediction drawn into the grid, the reference window
//               around the car moved around what blocks it, the planner (planner.hpp); the
//               chosen tentacle is fixed in the world frame; the speed policy sets the speed,
//               searching lower speeds where nothing is navigable (speed_policy.hpp), and
//               fallback brakes (fallback_brake.hpp);
//   3. track    the agent's tracking law on the fixed tentacle: the command (tracking.hpp);
//   4. check    the footprint against obstacles, road edge and map: one collision event
//               (collision.hpp, drivable_area.hpp);
//   5. measure  progress along the reference, errors, smoothness (run_metrics.hpp), and the end:
//               collision, goal region, lap or end of the reference (goal.hpp);
//   6. step     the vehicle model to the next control step (vehicle.hpp).
// The loop knows no file format: format-specific measures (CommonRoad costs) are added to the
// result afterwards by whoever runs that format (commonroad_costs.hpp).
#pragma once

#include <cstdint>
#include <memory>
#include <vector>

#include "tentacles/agent/agent.hpp"
#include "tentacles/agent/reference_offset.hpp"
#include "tentacles/agent/speed_policy.hpp"
#include "tentacles/agent/tracking.hpp"
#include "tentacles/agent/vehicle.hpp"
#include "tentacles/peers/frenet.hpp"
#include "tentacles/peers/idm_lane.hpp"
#include "tentacles/planner/fan_tables.hpp"
#include "tentacles/planner/planner.hpp"
#include "tentacles/sim/run_metrics.hpp"
#include "tentacles/sim/scenario.hpp"
#include "tentacles/sim/sensing.hpp"
#include "tentacles/sim/traffic.hpp"

namespace tentacles {

// The agent's configuration, and the simulator's own: its sensor, the noise seed and what the
// run keeps.
struct SimConfig : AgentParams {
  // The agent that drives, by name (agents.hpp); empty: the tentacle agent of `family`.
  std::string agent;
  IdmLaneParams idm_lane;  // the idm_lane peer's
  FrenetParams frenet;     // the frenet peer's
  SensorParams sensor;
  TrafficParams traffic;   // the other road users: replayed or reactive (traffic.hpp)
  std::uint64_t seed{1};   // LIDAR noise
  int snapshot_every{20};  // keep every n-th planned fan for the plots (0: none)
  // Keep every planning cycle's decision, fan, grid and obstacles (RunResult::cycles) for the
  // run viewer (AgentParams::record_cycles); the decisions are the same either way.
  // Time the loop's stages (RunMetrics::stages); off, they read 0. A tuner reports none of them.
  bool time_stages{true};
};

// The loop's own fields (plan_period, snapshot_every, rasterize_full); the structs have theirs.
const FieldTable<SimConfig>& simulation_fields();
void validate(const SimConfig& c);

struct TrajectoryRow {
  double t, x, y, psi, v, yaw_rate, beta, steer, e;
  int selected;
  bool fallback;
  double v_cmd;        // [m/s] the speed command (the adaptive profile, else the target)
  SpeedReason reason;  // what bound it (speed_policy.hpp)
};

struct PlannedSnapshot {
  double t;
  Pose2 pose;
  int selected;
  bool fallback;
  std::vector<std::vector<Vec2>> tentacles;  // world frame, coarse
};

// One planning cycle as the run viewer shows it.
struct CycleRecord {
  double t{0.0};
  Pose2 pose;
  double v{0.0}, steer{0.0};  // [m/s], [rad] the car's at t
  Decision decision;          // selected, fallback, every tentacle's record
  Fan fan;                    // the fan the decision is of (the speed searched, where it chose)
  CellBox box;                // the cells sensed this cycle (the planner's reach)
  // The cells of box the planner saw blocked (occupied or unknown), row by row from iy0 and ix0
  // up: run lengths alternating free and blocked, free first.
  std::vector<int> blocked_runs;
  std::vector<Obstacle> obstacles;  // where the world's were at t
  double v_cmd{0.0};                // [m/s] the speed command, and what bound it
  SpeedReason reason{SpeedReason::target};
  double steer_cmd{0.0};       // [rad] the tracker's first command after this plan
  double yaw_rate{0.0};        // [rad/s] at t
  double lateral_error{0.0};   // [m] from the reference at t, positive to its left
  double tracking_error{0.0};  // [m] from the tracked tentacle at t
};

struct RunResult {
  RunMetrics metrics;
  std::vector<TrajectoryRow> rows;
  std::vector<PlannedSnapshot> snapshots;
  std::vector<CycleRecord> cycles;  // with SimConfig::record_cycles
  // The world's obstacles as they drove, with reactive traffic (what a format's verdict judges
  // the run against); empty with recorded traffic.
  std::vector<Obstacle> traffic;
};

// `tables` may be shared between runs of the same family, parameters and grid
// (FanTables::key).
RunResult simulate(const Scenario& scenario, const SimConfig& config,
                   std::shared_ptr<FanTables> tables = nullptr);

// The zone tables a configuration's planner reads (null for the reference engine).
std::shared_ptr<FanTables> make_tables(const SimConfig& c);
std::string tables_key(const SimConfig& c);

}  // namespace tentacles
