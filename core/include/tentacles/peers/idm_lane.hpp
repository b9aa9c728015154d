// The floor every planner should clear: follow the route's lane centre, with IDM on the nearest
// object ahead in the lane and no avoidance. It is nuPlan's IDM baseline (nuplan-devkit
// `planning/simulation/planner/idm_planner.py`); its parameters are PDM-Closed's (Dauner et al.,
// CoRL 2023; tuplan_garage `pdm_closed_planner.yaml`: s0 1 m, T 1.5 s, a 1.5, b 3.0 m/s²).
#pragma once

#include "tentacles/agent/idm.hpp"
#include "tentacles/agent/mission.hpp"
#include "tentacles/agent/reference_tracker.hpp"
#include "tentacles/agent/tracking.hpp"
#include "tentacles/agent/vehicle.hpp"
#include "tentacles/base/field_table.hpp"
#include "tentacles/peers/peer_agent.hpp"

namespace tentacles {

struct IdmLaneParams {
  double min_gap{1.0};      // s0 [m]
  double headway{1.5};      // T [s]
  double accel_max{1.5};    // a [m/s²]
  double decel_max{3.0};    // b [m/s²], comfortable
  double lane_margin{0.3};  // [m] an object this near the car's side of the lane centre is in it
  double lookahead{80.0};   // [m] objects are looked for this far ahead on the route
};
const FieldTable<IdmLaneParams>& idm_lane_fields();
void validate(const IdmLaneParams& p);

IdmParams idm_of(const IdmLaneParams& p);

class IdmLaneAgent : public PeerAgent {
 public:
  IdmLaneAgent(const IdmLaneParams& params, const VehicleParams& vehicle,
               const ControllerParams& controller, const SpeedPolicyParams& speed,
               int controls_per_plan, const Mission& mission);
  Command step(const Observation& obs) override;

 private:
  void plan(const Observation& obs) override;

  IdmLaneParams p_;
  SpeedPolicyParams speed_;
  Mission mission_;
  ReferenceTracker reference_;
  double accel_{0.0};      // [m/s²] IDM's, held over the plan period
  bool following_{false};  // a lead (or the route's end) is in sight
};

}  // namespace tentacles
