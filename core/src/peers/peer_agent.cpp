#include "tentacles/peers/peer_agent.hpp"

namespace tentacles {

PeerAgent::PeerAgent(const VehicleParams& vehicle, const ControllerParams& controller,
                     int controls_per_plan)
    : vehicle_(vehicle), controller_(controller), per_plan_(controls_per_plan) {
  controller_.law = SteeringLaw::pure_pursuit;
}

Command PeerAgent::steer(const Observation& obs) {
  record_.latencies_us.clear();
  record_.candidates = 0;
  record_.planned = plans_next();
  if (record_.planned) plan(obs);
  const VehicleState& st = obs.ego;
  const TrackedPath::Projection proj = record_.path.project({st.x, st.y});
  Command cmd;
  cmd.steer = steering_command(controller_, vehicle_, st, record_.path, proj);
  record_.tracking_error = proj.e;
  return cmd;
}

}  // namespace tentacles
