// The closed loop of the paper's §III-A: every 100 ms the ego grid is cut from the world (or
// scanned by the simulated LIDAR), the planner picks a tentacle, and the controller tracks it,
// fixed in the world frame, until the next plan.
#pragma once

#include <cmath>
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
  // Fill the whole ego grid each cycle (rasterised or scanned) instead of only the planner's
  // reach (Planner::reach); the decisions are the same either way, which a test checks.
  bool rasterize_full{false};
};

void validate(const SimConfig& c);

// A goal region (CommonRoad's goal): reached at the first control step where one of its states
// holds: inside the time window, the CoG in one of the areas (none: anywhere), heading and speed in
// their ranges.
struct GoalState {
  double t_start{0.0}, t_end{INFINITY};  // [s]
  std::vector<std::vector<Vec2>> areas;  // polygons, world frame
  bool has_heading{false};
  double heading_lo{0.0}, heading_hi{0.0};  // [rad], compared modulo 2π
  bool has_speed{false};
  double speed_lo{0.0}, speed_hi{0.0};  // [m/s]

  bool reached(double t, const VehicleState& s) const;
};

struct GoalRegion {
  std::vector<GoalState> any_of;
  bool reached(double t, const VehicleState& s) const;
  double t_end() const;  // the latest end of a window
};

struct CommonRoadInfo;  // commonroad.hpp: lanelets, route and ids of an imported scenario

struct Scenario {
  std::string name;
  std::string source;     // the file it came from
  double duration{60.0};  // [s]
  World world;
  ReferencePath reference;  // world frame
  bool reference_closed{false};
  VehicleState ego;
  double target_speed{6.0};        // [m/s]
  double goal_distance{0.0};       // [m] along a closed road; 0: one lap
  std::optional<GoalRegion> goal;  // replaces "reach the end of the reference" when given
  std::shared_ptr<const CommonRoadInfo> commonroad;  // set for imported CommonRoad files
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
  std::string collision_with;  // "obstacle N" (or its label) or "road edge"
  double collision_time{0.0};
  double collision_speed{0.0};   // [m/s] ego speed at the collision
  std::string collision_side;    // where the obstacle was: "front", "side" or "rear"
  bool collision_moving{false};  // the obstacle was moving
  bool has_goal{false};
  bool goal_reached{false};
  double goal_time{NAN};  // [s]
  // Scenario-defined costs (CommonRoad JB1, SA1, SM1, WX1 and their partial terms), in order.
  std::vector<std::pair<std::string, double>> costs;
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
