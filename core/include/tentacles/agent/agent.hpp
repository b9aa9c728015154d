// The driving agent: the stack that turns what the car observes into a command, every control
// step. It owns the reference window and its offset, the prediction, the planner, the speed
// policy and its search, the fallback brake and the tracking law; the simulator owns the world,
// the sensors, the vehicle, the checks and the metrics, and builds the observation
// (simulation.hpp). Nothing here reads the world (observation.hpp).
#pragma once

#include <memory>
#include <vector>

#include "tentacles/agent/driver.hpp"
#include "tentacles/agent/lane_prediction.hpp"
#include "tentacles/agent/mission.hpp"
#include "tentacles/agent/observation.hpp"
#include "tentacles/agent/prediction.hpp"
#include "tentacles/agent/recovery.hpp"
#include "tentacles/agent/reference_offset.hpp"
#include "tentacles/agent/reference_tracker.hpp"
#include "tentacles/agent/speed_policy.hpp"
#include "tentacles/agent/tracking.hpp"
#include "tentacles/agent/vehicle.hpp"
#include "tentacles/base/field_table.hpp"
#include "tentacles/base/stage_timer.hpp"
#include "tentacles/planner/planner.hpp"

namespace tentacles {

// The piece of the reference the planner's trajectory critic reads, around the car: from
// `behind` metres back to t0·ahead_speed + ahead_margin metres ahead (the tentacle length at
// ahead_speed, L = t0·v − L0, and more: 125 m with the paper's t0 = 7 s).
struct ReferenceWindow {
  double behind{10.0};        // [m]
  double ahead_speed{15.0};   // [m/s]
  double ahead_margin{20.0};  // [m]
};
const FieldTable<ReferenceWindow>& window_fields();  // field_table.hpp

// Everything the agent is configured by.
struct AgentParams {
  Family family{Family::clothoid};
  EngineConfig engine;
  FanParams fan;
  PlannerParams planner;
  VehicleParams vehicle;  // the car's own: its wheelbase, limits and speed loop
  ControllerParams controller;
  PredictionParams prediction;
  SpeedPolicyParams speed;
  OffsetParams offset;
  RecoveryParams recovery;  // the adaptive mode's way out of a stop (recovery.hpp)
  ReferenceWindow window;
  double plan_period{0.1};  // [s] the paper's LIDAR period
  // Ask for the whole ego grid each cycle instead of only the planner's reach (Planner::reach);
  // the decisions are the same either way, which a test checks.
  bool rasterize_full{false};
  // Keep each planning cycle's fan (AgentRecord::fan) for the run viewer.
  bool record_cycles{false};
};
void validate(const AgentParams& p);

// The control clock the agent and the simulator share: the controller's period rounded to whole
// vehicle steps, as that many vehicle steps and as seconds; and the plan period in control steps.
int vehicle_steps_per_control(const AgentParams& p);
double control_period(const AgentParams& p);
int control_steps_per_plan(const AgentParams& p);

class Agent : public Driver {
 public:
  Agent(const AgentParams& params, const Mission& mission, const GridSpec& grid,
        std::shared_ptr<FanTables> tables = nullptr);

  // One control step: plans every plan period (the first step included), tracks every step.
  Command step(const Observation& obs) override;
  // The next step plans (it reads the observation's objects; other steps do not).
  bool plans_next() const override { return steps_ % controls_per_plan_ == 0; }
  const AgentRecord& record() const override { return record_; }
  const Fan& fan() const { return planner_.fan(); }
  const BitGrid& grid() const { return bits_; }  // the grid the last plan read, predictions in
  const Planner& planner() const { return planner_; }
  // Splits the agent's time into the loop's stages (off: none).
  void time_stages(StageTimer* timer, StageSeconds* stages) override;

 private:
  void plan(const Observation& obs, const Polyline::Projection& near);
  RecoveryPhase recover(const Observation& obs, double heading, CellBox region);
  void reverse(const VehicleState& st, Command& cmd);
  const BitGrid& sense(const Observation& obs, const CellBox& region, double v);
  SpeedBounds bounds(const Observation& obs, double s, double v, double searched) const;
  double search(const Observation& obs, double v, double steer, CellBox region,
                const ReferencePath& local);
  Decision timed(const BitGrid& bits, double v, double steer, const ReferencePath& local);
  TrackedPath chosen_path(const VehicleState& st, const Decision& d);
  double planned_brake(const Decision& d, double v) const;

  AgentParams p_;
  Mission mission_;
  Planner planner_;
  ReferenceTracker reference_;
  ReferenceOffset offset_;
  LanePredictor lanes_;
  bool adaptive_, velocity_frame_;
  int controls_per_plan_;
  double dt_;  // [s] a control step
  std::size_t steps_{0};
  BitGrid bits_;
  SpeedProfile profile_;
  double brake_{0.0};      // [m/s²] the adaptive policy's fallback brake, set where it is planned
  bool emergency_{false};  // it is applied at once, not jerk-limited
  Recovery recovery_;
  RecoveryPhase phase_{RecoveryPhase::none};
  AgentRecord record_;
  struct Samples;  // the chosen tentacles sampled for tracking
  std::shared_ptr<Samples> samples_;
  StageTimer own_timer_{false};
  StageTimer* timer_{&own_timer_};
  StageSeconds own_stages_{};
  StageSeconds* stages_{&own_stages_};
};

}  // namespace tentacles
