// The world's other road users over a run: replayed as recorded, or reactive (nuPlan's CLS-R,
// Caesar et al. 2021; Karnchanachari et al., ICRA 2024). A reactive vehicle keeps its recorded
// path and replays its recording until the ego, or a vehicle that has left its own recording, is
// ahead on that path within IDM's desired gap; from then on its speed along the path follows IDM
// (Treiber, Hennecke, Helbing 2000) toward its recorded speed of the moment, behind the nearest
// object ahead on its path. The IDM equations, their clamp and their defaults are nuPlan's
// (nuplan-devkit, simulation/observation/idm/idm_policy.py and
// script/config/simulation/observation/idm_agents_observation.yaml).
#pragma once

#include <cmath>
#include <vector>

#include "tentacles/base/enum_table.hpp"
#include "tentacles/base/field_table.hpp"
#include "tentacles/sim/world.hpp"

namespace tentacles {

enum class TrafficMode { recorded, reactive };
template <>
struct EnumNames<TrafficMode> {
  static constexpr std::array<const char*, 2> names{"recorded", "reactive"};
};

struct TrafficParams {
  TrafficMode mode{TrafficMode::recorded};
  double min_gap{1.0};     // [m] s0, nuPlan's min_gap_to_lead_agent
  double headway{1.5};     // [s] T, nuPlan's headway_time
  double accel_max{1.0};   // [m/s²] a, nuPlan's accel_max (also the clamp)
  double decel_max{2.0};   // [m/s²] b, nuPlan's decel_max (also the clamp)
  double lookahead{60.0};  // [m] how far ahead on its path a vehicle looks for a leader
  double period{0.1};      // [s] between updates (nuPlan's 0.1 s simulation step)
};

const FieldTable<TrafficParams>& traffic_fields();  // section "traffic"
void validate(const TrafficParams& p);

// The ego as the traffic sees it at one update: its footprint and velocity (world frame).
struct EgoOutline {
  std::vector<Vec2> footprint;
  Vec2 velocity{0.0, 0.0};
};

class Traffic {
 public:
  // In recorded mode the world is replayed as it is; in reactive mode every moving circle or
  // rectangle with a recorded path (or a constant velocity, over `duration` seconds) reacts.
  Traffic(const World& world, const TrafficParams& p, double duration);

  // The world as driven so far: a reacting vehicle's waypoints are its past, its position at the
  // next update, and a straight run at its current speed beyond it (what the recorded oracle
  // then hands over). The reference stays valid for the traffic's life.
  const World& world() const { return world_; }
  // Whether an update is due at control time t (every period).
  bool due(double t) const;
  // Moves every reactive vehicle from t to t + period, given the ego at t.
  void update(double t, const EgoOutline& ego);
  int reacting() const;  // vehicles that have left their recording

 private:
  // One reactive vehicle: its recorded path by arc length, and its state along it.
  struct Vehicle {
    std::size_t index{0};          // in world_.obstacles
    std::vector<Vec2> path;        // the recorded positions
    std::vector<double> arc;       // [m] along the path at each
    std::vector<double> times;     // [s] recorded at each
    std::vector<double> headings;  // [rad] recorded at each, or empty (the path's direction)
    double half_length{0.0}, half_width{0.0};  // [m]
    bool reacting{false};
    double s{0.0}, v{0.0};  // [m], [m/s] once reacting

    Pose2 pose(double at) const;  // at arc length `at`, clamped to the path's ends
  };
  // The nearest object ahead on a vehicle's path: its gap [m] from the vehicle's front along the
  // path (INFINITY: none) and its speed along the path [m/s].
  struct Leader {
    double gap{INFINITY};
    double speed{0.0};
  };
  struct Candidate;
  std::vector<Candidate> candidates(double t, const EgoOutline& ego) const;
  Leader leader(const Vehicle& v, const std::vector<Candidate>& around, bool deviated_only) const;
  void advance(Vehicle& v, double t, const std::vector<Candidate>& around);
  void truncate(const Vehicle& v, double t);
  void push(const Vehicle& v, double t, double s);
  void rewrite(const Vehicle& v, double t_next);

  TrafficParams p_;
  World world_;
  std::vector<Vehicle> vehicles_;
};

}  // namespace tentacles
