// A Frenet-frame sampling planner after Werling, Ziegler, Kammel and Thrun (ICRA 2010), the
// method Frenetix uses: every plan period, quintic lateral offsets d(t) and quartic
// velocity-keeping profiles s(t) from the car's state along the route to a grid of end states
// (lateral offset × end time × end speed); each candidate costs
//   k_lat·(k_jerk·∫d⃛² + k_time·T + k_offset·d1²) + k_lon·(k_jerk·∫s⃛² + k_time·T + k_speed·(ṡ1 −
//   v)²),
// and the cheapest one that is kinematically feasible (speed, acceleration, curvature, the
// friction circle's lateral acceleration) and clear of the ego grid and of the observed moving
// objects, each predicted at constant velocity, is tracked until the next plan. As Werling's:
// the route is a cubic spline through the mission's reference (route.hpp), the car's state
// enters the Frenet frame with the factor 1 − κ_r·d, and a replan starts from the last plan's
// state where the car is on it, its lateral acceleration included. Its end speeds
// reach up to the desired speed, capped where the route bends ahead at the comfortable lateral
// acceleration (the speed policy's lateral_accel_max, which the tentacles' curve speed reads too).
// The cost weights are house starting values (the paper gives the form, not the numbers); `tune
// --family frenet` tunes them.
#pragma once

#include <vector>

#include "tentacles/agent/mission.hpp"
#include "tentacles/agent/reference_tracker.hpp"
#include "tentacles/agent/speed_policy.hpp"
#include "tentacles/agent/tracking.hpp"
#include "tentacles/agent/vehicle.hpp"
#include "tentacles/base/field_table.hpp"
#include "tentacles/peers/peer_agent.hpp"
#include "tentacles/planner/fan.hpp"

namespace tentacles {

struct FrenetParams {
  double max_offset{3.5};  // [m] end offsets from −max to +max of the route ...
  int offsets{15};         // ... this many (odd: the route itself among them)
  double t_min{2.0};       // [s] end times from t_min to t_max ...
  double t_max{5.0};
  int times{4};        // ... this many
  int speeds{7};       // end speeds from 0 to the desired speed, this many
  double k_jerk{0.1};  // cost weights
  double k_time{0.1};
  double k_offset{1.0};
  double k_speed{1.0};
  double k_lat{1.0};
  double k_lon{1.0};
  double sample_step{0.1};  // [s] between the points a candidate is checked at
  double margin{0.3};       // [m] clearance beyond the car's covering circles, where it can be had
  double low_speed{3.0};    // [m/s] below it the offset follows the arc, not the time
};
const FieldTable<FrenetParams>& frenet_fields();
void validate(const FrenetParams& p);

// One candidate, sampled: world positions, speeds and accelerations every sample_step.
struct FrenetTrajectory {
  std::vector<Vec2> points;
  std::vector<double> speed, accel;
  std::vector<double> lateral_accel;  // d̈ [m/s²], where the next plan starts on this one
  double cost{0.0};
};

struct FrenetCandidate;  // frenet.cpp
struct FrenetStart;

class FrenetAgent : public PeerAgent {
 public:
  FrenetAgent(const FrenetParams& params, const VehicleParams& vehicle,
              const ControllerParams& controller, const SpeedPolicyParams& speed,
              double lateral_accel_max, int controls_per_plan, const Mission& mission);
  Command step(const Observation& obs) override;

 private:
  void plan(const Observation& obs) override;
  double curve_speed(const TrackedPath& route, double s0, double reach) const;
  FrenetStart start_state(const VehicleState& st, const TrackedPath& route, double v_des) const;
  std::vector<FrenetCandidate> candidates(const FrenetStart& start) const;
  // Within the car's limits, from the car's velocity heading, and never faster than `v_max` or
  // than it starts.
  bool feasible(const FrenetTrajectory& c, double heading, double v_max) const;
  bool grid_hit(const OccupancyGrid& grid, const Pose2& pose, const Vec2& centre, const Vec2& dir,
                double margin, const Observation& obs) const;
  // Clear by `margin` of the grid taken at `pose` and of the moving objects where each will be.
  bool clear(const FrenetTrajectory& c, const Observation& obs, const OccupancyGrid& grid,
             const Pose2& pose, double heading, double margin) const;

  FrenetParams p_;
  SpeedPolicyParams speed_;
  double lateral_accel_max_;
  Mission mission_;
  ReferenceTracker reference_;  // the spline through the mission's reference
  double dt_;
  double since_plan_{0.0};  // [s]
  bool braking_{false};     // no candidate was clear: brake along the last path
  FrenetTrajectory chosen_;
};

}  // namespace tentacles
