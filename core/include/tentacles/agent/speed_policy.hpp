// The longitudinal layer the closed loop adds around the paper's planner, the same for every
// family. The paper fixes the path, not the speed: its runs hold a constant speed and brake only
// in fallback ("constant", kept for reproducing them). "adaptive" commands
// v = min(target, v_curve, v_navigable, v_stop, v_follow, v_limit), lifted to the speed of a
// faster car closing from behind, at least the creep speed while a tentacle is navigable, reached
// within comfort rates and jerk (SpeedProfile); where nothing is navigable at the current speed the
// loop plans the lower speeds too and slows toward the highest one with a navigable tentacle
// (simulation.cpp) before falling back to the paper's brake.
#pragma once

#include <string>

#include "tentacles/agent/mission.hpp"
#include "tentacles/agent/tracking.hpp"
#include "tentacles/base/field_table.hpp"
#include "tentacles/geometry/reference_path.hpp"
#include "tentacles/planner/select.hpp"

namespace tentacles {

// The paper's constant speed, or the loop's adaptive policy.
enum class SpeedMode { constant, adaptive };
template <>
struct EnumNames<SpeedMode> {
  static constexpr std::array<const char*, 2> names{"constant", "adaptive"};
};

struct SpeedPolicyParams {
  SpeedMode mode{SpeedMode::adaptive};
  // [m/s²] v_curve = sqrt(a / |κ|) over the chosen tentacle and the reference. Below the fan's
  // amax (3): a clothoid reaches κmax(v) only at Lc, so a bend at the fan's own limit is missed.
  double lateral_accel_max{2.0};
  double comfort_decel{2.0};  // [m/s²] v_stop = sqrt(2 a (d_free − margin)); the speed
                              // command falls at most this fast
  double comfort_accel{1.5};  // [m/s²] the speed command rises at most this fast (but
                              // rear_accel)
  // [m/s³] the command's acceleration changes at most this fast; except that braking for an
  // obstacle (stop, follow, search), letting a brake off, the rise while a faster car closes in
  // (rear_accel) and the fallback brake change it at brake_jerk_max, as in ACC, where comfort
  // yields to safety.
  double jerk_max{3.0};
  // [m/s³] the fastest the command's acceleration changes at all: the adaptive command is
  // jerk-limited throughout, the fallback brake's onset too (a house bound: 9 m/s² of braking
  // is reached in 0.9 s).
  double brake_jerk_max{10.0};
  double stop_margin{2.0};  // [m] v_stop stops this far before the first obstacle
  // [s] v_follow = (d_free − margin)/time_gap: behind a car on the chosen tentacle the gap
  // settles at margin + time_gap·v, a constant-time-gap ACC (ISO 15622 asks at least 0.8 s).
  double time_gap{1.5};
  // [m] a faster vehicle this close behind in the lane sets a floor: the command keeps up with its
  // speed, above the target, the reference's comfort bends and a searched speed, but never above
  // the limit, the chosen tentacle's bend or an obstacle's stop. Recorded traffic does not react,
  // and rear-ends a car slower than the flow. 0: off.
  double rear_range{30.0};
  // [m/s²] how fast the command rises while such a car closes in, whatever binds it, above
  // comfort_accel, and at once, without the jerk limit: comfort yields to safety, as in braking
  // for an obstacle (the vehicle's accel_max bounds it still).
  double rear_accel{3.0};
  double creep_speed{1.0};   // [m/s] the lowest speed searched, and the least command on a
                             // navigable tentacle: a stopped car restarts at it
  double search_step{0.5};   // [m/s] between the speeds searched below the current one
  double preview_time{2.0};  // [s] the reference's bends are read out to the braking
                             // distance plus this much driving
};

const FieldTable<SpeedPolicyParams>& speed_fields();  // field_table.hpp
void validate(const SpeedPolicyParams& p);

// Why the command is what it is (the binding limit).
enum class SpeedReason {
  target,
  curve,
  stop,
  follow,
  limit,
  creep,
  search,
  fallback,
  rear,
  navigable,
  recovery
};
template <>
struct EnumNames<SpeedReason> {
  static constexpr std::array<const char*, 11> names{"target", "curve",     "stop",    "follow",
                                                     "limit",  "creep",     "search",  "fallback",
                                                     "rear",   "navigable", "recovery"};
};

struct SpeedCommand {
  double speed{0.0};  // [m/s] what the speed tracking should reach
  SpeedReason reason{SpeedReason::target};
  // A faster car closes from behind: the command rises at rear_accel, whatever binds it.
  bool pressed{false};
};

// What bounds the adaptive command besides the decision [m/s].
struct SpeedBounds {
  double target{0.0};          // the scenario's target, or the speed the search found navigable
  double limit{INFINITY};      // the legal limit here (the scenario's and its zones')
  double rear{0.0};            // the speed of a faster car closing in from behind; 0: none
  double lag{0.0};             // [s] the vehicle's longitudinal lag: braking builds up after it
  double navigable{INFINITY};  // the highest speed whose Lc fits the chosen tentacle's free length
};

// The adaptive command on a navigable decision: min(target, v_curve, v_stop, v_follow), lifted
// to b.rear over the target and the reference's bends, at least creep.
// `path` is the chosen tentacle (its record gives the free length); `reference` the reference
// around the car in its frame, whose bends ahead limit v_curve too; v [m/s] the current speed.
// `tentacle_accel` [m/s²] is the
// fan's amax, for which its tentacles at v are drawn (κ ≤ amax/v²): the chosen tentacle bounds
// the speed by it, not by the lower lateral_accel_max. With the lower one every sharp tentacle
// would slow the car, a slower fan is sharper still (κmax grows as 1/v²), and the car would
// spiral down to the creep speed.
SpeedCommand adaptive_speed(const SpeedPolicyParams& p, const SpeedBounds& b, const Decision& d,
                            const TrackedPath& path, const ReferencePath& reference, double v,
                            double tentacle_accel);

// The command after a speed search (b.target: the speed found navigable), lifted to b.rear and
// bounded by the limit. The searched tentacle's own free length and bends do not bind:
// it was drawn for the lower speed, and the search is what slows the car toward it.
SpeedCommand searched_speed(const SpeedBounds& b);

// [m] how far ahead bends bound the speed: the braking distance at comfort deceleration plus
// preview_time of driving at v [m/s].
double preview_reach(const SpeedPolicyParams& p, double v);

// The bends of the reference ahead (vehicle frame), out to the braking distance plus the
// preview: the highest speed now from which the car still slows, at comfort deceleration, to
// sqrt(a_lat/|κ|) at each bend. Curvature is taken over chords of at least kChord metres, so the
// small kinks where lanelets join do not read as bends. INFINITY on a straight reference.
// With `onset` [s], the braking reaches the comfort deceleration only that long after it starts
// (the vehicle's lag and the command's jerk limit), and the car drives on meanwhile.
double reference_speed(const SpeedPolicyParams& p, const ReferencePath& reference, double v,
                       double onset = 0.0);

// [m/s] the highest speed from which the car still slows to √v_end_sq within d [m] at deceleration
// b [m/s²], its braking reaching b only `onset` [s] after it starts: v·onset + (v² − v_end²)/2b =
// d.
double braking_speed(double d, double v_end_sq, double b, double onset);
inline constexpr double kChord = 4.0;  // [m]

// [m/s] the speed limit at arc length s [m] of the reference: a zone's limit inside it, and
// before a zone the highest speed from which the car still enters it at its limit, slowing at
// half the comfort deceleration; INFINITY where no zone binds.
double zone_limit(const SpeedPolicyParams& p, const std::vector<SpeedZone>& zones, double s);

// [m/s] the speed that reaches a goal `remaining` [m] further along the reference at the middle
// of its window [t_start, t_end] [s] from time t [s] (at its end once the middle is less than
// `period` [s] away): the target re-timed every cycle, so that time lost slowing or searching is
// made up and time gained is given back. NAN when the goal lies behind (remaining <= 0) or its
// window has no end.
double schedule_speed(double remaining, double t, double t_start, double t_end, double period);

// The speed profile the vehicle tracks: moved toward the commanded speed within the comfort
// acceleration and deceleration, its acceleration changing at most jerk_max, and easing off so
// that it reaches the command without overshoot.
struct SpeedProfile {
  double speed{0.0};  // [m/s]
  double accel{0.0};  // [m/s²]

  // One step of dt [s] toward the command (its reason says how fast braking may build up).
  void step(const SpeedPolicyParams& p, const SpeedCommand& goal, double dt);
  // The vehicle's speed target: the profile's speed with its acceleration fed forward through
  // the vehicle's proportional speed loop (gain [1/s]). Without it the car lags the profile by
  // accel/gain (1.5 m/s at 1.5 m/s² and gain 1) and recorded traffic behind it runs into it.
  double vehicle_target(double gain) const { return speed + accel / gain; }
};

}  // namespace tentacles
