// The closed loop of the paper's §III-A: every 100 ms the ego grid is cut from the world (or
// scanned by the simulated LIDAR), the planner picks a tentacle, and the controller tracks it,
// fixed in the world frame, until the next plan.
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "tentacles/fan_tables.hpp"
#include "tentacles/lidar.hpp"
#include "tentacles/planner.hpp"
#include "tentacles/reference_path.hpp"
#include "tentacles/tracking.hpp"
#include "tentacles/vehicle.hpp"
#include "tentacles/world.hpp"

namespace tentacles {

struct SensorParams {
  std::string mode{"map"};  // "map": rasterised from the world; "lidar": the simulated scanner
  LidarParams lidar;
  int grid_size{800};       // cells per side of the ego grid
  double resolution{0.25};  // [m]
};

struct SimConfig {
  Family family{Family::clothoid};
  EngineConfig engine;
  FanParams fan;
  PlannerParams planner;
  VehicleParams vehicle;
  ControllerParams controller;
  SensorParams sensor;
  double plan_period{0.1};      // [s] the paper's LIDAR period
  bool predict_moving{false};   // project moving obstacles' predicted positions into the grid
  double predict_horizon{3.0};  // [s]
  double predict_step{0.5};     // [s]
  std::uint64_t seed{1};        // LIDAR noise
  int snapshot_every{20};       // keep every n-th planned fan for the plots (0: none)
};

void validate(const SimConfig& c);

struct Scenario {
  std::string name;
  std::string source;     // the file it came from
  double duration{60.0};  // [s]
  World world;
  ReferencePath reference;  // world frame
  bool reference_closed{false};
  VehicleState ego;
  double target_speed{6.0};   // [m/s]
  double goal_distance{0.0};  // [m] along a closed road; 0: one lap
};

struct TrajectoryRow {
  double t, x, y, psi, v, yaw_rate, beta, steer, e;
  int selected;
  bool fallback;
};

struct PlannedSnapshot {
  double t;
  Pose2 pose;
  int selected;
  bool fallback;
  std::vector<std::vector<Vec2>> tentacles;  // world frame, coarse
};

struct RunMetrics {
  bool collision{false};
  std::string collision_with;  // "obstacle N" or "road edge"
  double collision_time{0.0};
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
  double rms_accel{0};                                // [m/s²]
  double rms_steer{0};                                // [rad]
  int fallback_cycles{0};
  int plan_cycles{0};
  double latency_p50_us{0}, latency_p99_us{0}, latency_max_us{0};
  double wall_seconds{0};  // real time of the run
};

struct RunResult {
  RunMetrics metrics;
  std::vector<TrajectoryRow> rows;
  std::vector<PlannedSnapshot> snapshots;
};

// `tables` may be shared between runs of the same family, parameters and grid.
RunResult simulate(const Scenario& scenario, const SimConfig& config,
                   std::shared_ptr<FanTables> tables = nullptr);

// The footprint rectangle at a pose (overhangs split evenly beyond the axles).
std::vector<Vec2> footprint(const VehicleParams& v, const Pose2& pose);
// Distance between a polygon and an obstacle; 0 when they touch or overlap.
double footprint_distance(const std::vector<Vec2>& poly, const Obstacle& o);
// Whether every corner of the footprint is on the road.
bool on_road(const Road& road, const std::vector<Vec2>& poly);

}  // namespace tentacles
