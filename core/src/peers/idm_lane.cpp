#include "tentacles/peers/idm_lane.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>

#include "tentacles/base/stage_timer.hpp"
#include "tentacles/peers/route.hpp"

namespace tentacles {

const FieldTable<IdmLaneParams>& idm_lane_fields() {
  using P = IdmLaneParams;
  using R = Rule;
  static const FieldTable<P> t{
      "idm_lane",
      {field("min_gap", &P::min_gap, "m", "IDM s0", R::non_negative()),
       field("headway", &P::headway, "s", "IDM T", R::non_negative()),
       field("accel_max", &P::accel_max, "m/s^2", "IDM a", R::positive()),
       field("decel_max", &P::decel_max, "m/s^2", "IDM b (comfortable)", R::positive()),
       field("lane_margin", &P::lane_margin, "m", "beside the car's half width: in the lane",
             R::non_negative()),
       field("lookahead", &P::lookahead, "m", "objects looked for this far ahead", R::positive())}};
  return t;
}

void validate(const IdmLaneParams& p) {
  check_fields(idm_lane_fields(), p);
}

IdmParams idm_of(const IdmLaneParams& p) {
  return {p.min_gap, p.headway, p.accel_max, p.decel_max};
}

IdmLaneAgent::IdmLaneAgent(const IdmLaneParams& params, const VehicleParams& vehicle,
                           const ControllerParams& controller, const SpeedPolicyParams& speed,
                           int controls_per_plan, const Mission& mission)
    : PeerAgent(vehicle, controller, controls_per_plan),
      p_((validate(params), params)),
      speed_(speed),
      mission_(mission),
      reference_(mission_.reference, mission_.closed) {}

// Every plan period: the lane ahead, the lead in it (the route's end, when open, a standing
// one), and IDM toward the route's speed.
void IdmLaneAgent::plan(const Observation& obs) {
  const auto t0 = std::chrono::steady_clock::now();
  const VehicleState& st = obs.ego;
  const Pose2 pose{st.x, st.y, st.psi};
  const double s = reference_.project({st.x, st.y}).s;
  record_.path = route_window(reference_, pose, 10.0, p_.lookahead + 10.0);
  const double here = record_.path.project({st.x, st.y}).s;  // the car along the lane
  const double front = here + vehicle_.body_centre() + 0.5 * vehicle_.length;
  Lead lead = lead_on_path(record_.path, obs.objects, front, 0.5 * vehicle_.width + p_.lane_margin);
  if (!mission_.closed) {
    const double to_end = reference_.length() - s - (front - here);
    if (to_end < lead.gap) lead = {std::max(0.0, to_end), 0.0};
  }
  following_ = std::isfinite(lead.gap);
  const double v0 = std::min(
      {mission_.target_speed, mission_.speed_limit, zone_limit(speed_, mission_.speed_zones, s)});
  accel_ = idm_accel(idm_of(p_), st.vx, v0, lead.gap, lead.speed);
  record_.latencies_us.push_back(microseconds_since(t0));
  record_.candidates = 1;
}

Command IdmLaneAgent::step(const Observation& obs) {
  Command cmd = steer(obs);
  const VehicleState& st = obs.ego;
  // The speed loop's target that asks for IDM's acceleration, stopping rather than reversing.
  cmd.v_cmd = std::max(0.0, st.vx + accel_ * controller_.period);
  cmd.speed = std::max(0.0, st.vx + accel_ / vehicle_.speed_gain);
  cmd.speed_reason = following_ ? SpeedReason::follow : SpeedReason::target;
  ++steps_;
  return cmd;
}

}  // namespace tentacles
