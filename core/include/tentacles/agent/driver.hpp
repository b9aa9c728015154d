// What the closed loop runs: any driving agent that turns an observation into a command, every
// control step. The tentacle agent (agent.hpp) is one; the peers (peers/) and a Python object
// (the Python module) are others. The loop makes one per run by name (sim/agents.hpp).
#pragma once

#include <vector>

#include "tentacles/agent/observation.hpp"
#include "tentacles/agent/speed_policy.hpp"
#include "tentacles/agent/tracking.hpp"
#include "tentacles/base/stage_timer.hpp"
#include "tentacles/planner/fan.hpp"
#include "tentacles/planner/select.hpp"

namespace tentacles {

// Why the steering command is what it is.
enum class SteerReason { tentacle, fallback, recovery };
template <>
struct EnumNames<SteerReason> {
  static constexpr std::array<const char*, 3> names{"tentacle", "fallback", "recovery"};
};

struct Command {
  double steer{0.0};    // [rad] the steering angle the tracking law asks for
  double speed{0.0};    // [m/s] the speed the vehicle's speed loop tracks (the command fed forward)
  double brake{0.0};    // [m/s²] a brake that overrides the speed loop, 0: none
  bool reverse{false};  // in reverse gear: the speed loop tracks a speed below zero
  double v_cmd{0.0};    // [m/s] the speed command itself (the adaptive profile, else the target)
  SpeedReason speed_reason{SpeedReason::target};
  SteerReason steer_reason{SteerReason::tentacle};
};

// What an agent decided and why, as of its last step. The tentacle fields (decision, searched,
// fan, speed) stay empty for an agent without tentacles.
struct AgentRecord {
  bool planned{false};               // the last step was a planning cycle
  Decision decision;                 // of the last planning cycle
  bool searched{false};              // its tentacle came from the speed search
  Fan fan;                           // its fan, with AgentParams::record_cycles
  TrackedPath path;                  // the path tracked (the chosen tentacle), world frame
  SpeedCommand speed;                // what the speed command moves toward
  double tracking_error{0.0};        // [m] from the tracked path, this step
  std::vector<double> latencies_us;  // the planning calls of this step [µs]
  std::size_t candidates{0};         // the candidates (tentacles, trajectories) they checked
};

class Driver {
 public:
  virtual ~Driver() = default;
  // One control step. A step that plans reads the observation's objects; the others need not.
  virtual Command step(const Observation& obs) = 0;
  // The next step plans: the loop gathers the objects and begins a scan only then.
  virtual bool plans_next() const = 0;
  virtual const AgentRecord& record() const = 0;
  // Splits the agent's time into the loop's stages (off: none).
  virtual void time_stages(StageTimer* /*timer*/, StageSeconds* /*stages*/) {}
};

}  // namespace tentacles
