// The longitudinal layer the closed loop adds around the paper's planner, the same for every
// family. The paper fixes the path, not the speed: its runs hold a constant speed and brake only
// in fallback ("constant", kept for reproducing them). "adaptive" commands
// v = min(target, v_curve, v_stop), at least the creep speed while a tentacle is navigable,
// reached at comfort rates; and where nothing is navigable at the current speed the loop plans
// the lower speeds too and slows toward the highest one with a navigable tentacle (simulation.cpp)
// before falling back to the paper's brake.
#pragma once

#include <string>

#include "tentacles/field_table.hpp"
#include "tentacles/reference_path.hpp"
#include "tentacles/select.hpp"
#include "tentacles/tracking.hpp"

namespace tentacles {

struct SpeedPolicyParams {
  std::string mode{"constant"};   // "constant" (the paper's runs) or "adaptive"
  double lateral_accel_max{3.0};  // [m/s²] v_curve = sqrt(a / |κ|) over the chosen tentacle
  double comfort_decel{2.0};      // [m/s²] v_stop = sqrt(2 a (d_free − margin)); the speed
                                  // command falls at most this fast
  double comfort_accel{1.5};      // [m/s²] the speed command rises at most this fast
  double stop_margin{2.0};        // [m] v_stop stops this far before the first obstacle
  double creep_speed{1.0};        // [m/s] the lowest speed searched, and the least command on a
                                  // navigable tentacle: a stopped car restarts at it
  double search_step{0.5};        // [m/s] between the speeds searched below the current one
  double preview_time{2.0};       // [s] the reference's bends are read out to the braking
                                  // distance plus this much driving
};

const FieldTable<SpeedPolicyParams>& speed_fields();  // field_table.hpp
void validate(const SpeedPolicyParams& p);

// Why the command is what it is (the binding limit).
enum class SpeedReason { target, curve, stop, creep, search, fallback };
std::string to_string(SpeedReason r);

struct SpeedCommand {
  double speed{0.0};  // [m/s] what the speed tracking should reach
  SpeedReason reason{SpeedReason::target};
};

// The adaptive command on a navigable decision: min(target, v_curve, v_stop), at least creep.
// `path` is the chosen tentacle (its record gives the free length); `reference` the reference
// around the car in its frame, whose bends ahead limit v_curve too; v [m/s] the current speed.
SpeedCommand adaptive_speed(const SpeedPolicyParams& p, double target, const Decision& d,
                            const TrackedPath& path, const ReferencePath& reference, double v);

// The bends of the reference ahead (vehicle frame), out to the braking distance plus the
// preview: the highest speed now from which the car still slows, at comfort deceleration, to
// sqrt(a_lat/|κ|) at each bend. Curvature is taken over chords of at least kChord metres, so the
// small kinks where lanelets join do not read as bends. INFINITY on a straight reference.
double reference_speed(const SpeedPolicyParams& p, const ReferencePath& reference, double v);
inline constexpr double kChord = 4.0;  // [m]

// The speed the vehicle is told to track, moved from `now` toward `goal` at the comfort rates
// over dt [s].
double ramp_speed(const SpeedPolicyParams& p, double now, double goal, double dt);

}  // namespace tentacles
