// The loop's way out of a stop that the paper's rule never leaves (issue 35). Every tentacle
// starts at the car, so a car that stands with a road edge or an obstacle within dc of its first
// metre finds nothing navigable for ever: facing the edge at the outside of a bend, or boxed in
// beside an obstacle. After standing `wait` seconds with nothing navigable and no moving object
// near, the car turns its wheels and reverses along an arc that turns its heading toward the
// reference's (or half as much, or straight back, whichever is clear), while its body swept back
// keeps `clearance` from every blocked cell, for `distance` or as far as it stays clear; then it
// drives on as before. The same for every tentacle family; the paper's constant-speed mode keeps
// its literal stop.
#pragma once

#include <functional>

#include "tentacles/agent/observation.hpp"
#include "tentacles/agent/vehicle.hpp"
#include "tentacles/base/field_table.hpp"
#include "tentacles/geometry/geometry.hpp"
#include "tentacles/perception/grid.hpp"

namespace tentacles {

struct RecoveryParams {
  bool enabled{true};
  double wait{2.0};            // [s] standing with nothing navigable before reversing
  double distance{4.0};        // [m] reversed at most, one manoeuvre
  double speed{1.0};           // [m/s] reversing speed
  double clearance{0.3};       // [m] kept by the body swept back from any blocked cell
  double traffic_range{20.0};  // [m] no moving object observed this close (traffic is waited for)
  int attempts{3};             // manoeuvres in a row, before the car has driven on `progress` m
  double progress{10.0};       // [m]
};

const FieldTable<RecoveryParams>& recovery_fields();  // field_table.hpp
void validate(const RecoveryParams& p);

// The cells, in the ego frame's grid, that a reverse of `distance` [m] can sweep.
CellBox reverse_region(const GridSpec& g, const VehicleParams& car, double distance,
                       double clearance);

// Whether the car's body stays off every blocked cell of `bits` while reversing `distance` [m]
// from the ego frame's origin with its wheels at `steer` [rad] (the kinematic bicycle about the
// rear axle), and `clearance` [m] from every blocked cell not already that close where it stands.
bool reverse_clear(const BitGrid& bits, const VehicleParams& car, double steer, double distance,
                   double clearance);

// The wheel angle [rad] that, reversing, turns the heading by `heading_error` [rad] (reference
// heading − the car's): full lock at half a radian and more, proportional below.
double reverse_steer(double heading_error, double steer_max);

// What the recovery asks of the car until the next planning cycle.
enum class RecoveryPhase { none, steer, reverse };

class Recovery {
 public:
  // One planning cycle `period` [s] after the last: the car's state, whether the plan found
  // nothing navigable, the heading error to the reference, and `clear(steer, distance)`, whether
  // the body stays clear reversing that far at that wheel angle.
  using Clear = std::function<bool(double steer, double distance)>;
  RecoveryPhase update(const RecoveryParams& p, const Observation& obs, bool blocked,
                       double heading_error, double steer_max, double period, const Clear& clear);
  double steer() const { return steer_; }  // [rad] the manoeuvre's wheel angle

 private:
  bool traffic_near(const RecoveryParams& p, const Observation& obs) const;
  bool choose(double turn, double distance, const Clear& clear);  // sets steer_

  RecoveryPhase phase_{RecoveryPhase::none};
  double standing_{0.0};  // [s] standing with nothing navigable
  double steer_{0.0};
  Vec2 start_{0.0, 0.0};  // where the last manoeuvre began
  double reversed_{0.0};  // [m] this manoeuvre
  Vec2 last_{0.0, 0.0};
  int attempts_{0};
};

}  // namespace tentacles
