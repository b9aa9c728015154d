// What the peers share around their own planning: a plan every `controls_per_plan` control steps,
// and the path it leaves tracked by pure pursuit, whatever law the tentacle agents use (robust to
// a sampled path's curvature noise).
#pragma once

#include <cstddef>

#include "tentacles/agent/driver.hpp"
#include "tentacles/agent/tracking.hpp"
#include "tentacles/agent/vehicle.hpp"

namespace tentacles {

class PeerAgent : public Driver {
 public:
  bool plans_next() const override { return steps_ % per_plan_ == 0; }
  const AgentRecord& record() const override { return record_; }

 protected:
  PeerAgent(const VehicleParams& vehicle, const ControllerParams& controller,
            int controls_per_plan);
  // A step's start: its plan when one is due, then the steering along the tracked path.
  Command steer(const Observation& obs);
  // Plans from the observation, leaving the path to track in record_.path.
  virtual void plan(const Observation& obs) = 0;

  VehicleParams vehicle_;
  ControllerParams controller_;
  int per_plan_;
  std::size_t steps_{0};
  AgentRecord record_;
};

}  // namespace tentacles
