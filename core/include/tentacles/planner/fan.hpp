// Tentacle fans (the paper's §II-B, §II-C): clothoid tentacles from the current speed and steering,
// the circular baseline, and von Hundelshausen's original speed sets.
#pragma once

#include <string>
#include <vector>

#include "tentacles/base/field_table.hpp"
#include "tentacles/geometry/clothoid.hpp"

namespace tentacles {

enum class Family { clothoid, circular, vh2008 };
template <>
struct EnumNames<Family> {
  static constexpr std::array<const char*, 3> names{"clothoid", "circular", "vh2008"};
};

inline Family parse_family(const std::string& name) {
  return parse_enum<Family>(name, "family");
}

// Every tunable number of the fans. Defaults are the paper's, or the project's choice where the
// paper gives none (see docs/PAPER_NOTES.md).
// Whose dc rule classifies the tentacles (FanParams::zone).
enum class ZoneRule { own, clothoid, circular };
template <>
struct EnumNames<ZoneRule> {
  static constexpr std::array<const char*, 3> names{"own", "clothoid", "circular"};
};

struct FanParams {
  int count{41};                       // tentacles per fan (clothoid, circular)
  double t0{7.0};                      // [s]   length L(v) = t0·v − L0 for v > 1 m/s
  double L0{5.0};                      // [m]
  double low_speed_length{2.0};        // [m]   L(v) for v <= 1 m/s
  double wheelbase{2.61};              // [m]   Peugeot 308
  double vehicle_width{1.8};           // [m]
  double steer_max{0.5};               // [rad] δmax
  double lateral_accel_max{3.0};       // [m/s²] amax: κmax = amax/v² (paper gives none)
  double comfort_decel_max{1.5};       // [m/s²] acmax: Lc = v²/acmax (eq. 6)
  double collision_distance_min{2.0};  // [m]   floor of Lc at low speed
  double circular_dc_factor{2.0};      // circular/vh2008 classification radius = factor × width
  double speed_max{30.0};              // [m/s] speeds above are refused as input errors
  double dc_scale{1.0};                // multiplies every family's dc (tuning; 1 = the paper's)
  double lc_scale{1.0};                // multiplies Lc(v) (tuning; 1 = the paper's eq. 6)
  // Whose dc rule classifies the tentacles: "own" (the family's), "clothoid" (dc(v) of §II-C) or
  // "circular" (circular_dc_factor × width). The circular baseline differs from the clothoid
  // fan in shape and in zone at once; swapping the zone separates the two (the ablation).
  ZoneRule zone{ZoneRule::own};

  // von Hundelshausen 2008 speed sets, as restated in docs/PAPER_NOTES.md (not verified against the
  // original).
  int vh_speed_sets{16};
  int vh_count{81};
  double vh_speed_start{0.25};   // [m/s] v_s, speed of set 0
  double vh_speed_end{10.0};     // [m/s] v_e, speed of the last set
  double vh_base_length{8.0};    // [m]
  double vh_length_gain{33.5};   // [m]
  double vh_radius_ratio{1.15};  // ρ
};

// Every field: name, unit, help and rule (field_table.hpp).
const FieldTable<FanParams>& fan_fields();
// Throws InputError naming the first bad field and its value.
void validate(const FanParams& p);

// The closed-form quantities of the fan at speed v [m/s].
double tentacle_length(const FanParams& p, double v);     // L(v) [m]
double collision_distance(const FanParams& p, double v);  // Lc(v) [m]
// [m/s] the highest speed whose Lc(v) is at most d [m], the inverse of collision_distance: a
// tentacle free for d stays navigable up to it. 0 when d is below Lc's floor.
double navigable_speed(const FanParams& p, double d);
double kappa_limit(const FanParams& p);                  // tan(δmax)/ℓ [1/m]
double kappa_max(const FanParams& p, double v);          // min(amax/v², κlim) [1/m]
double clothoid_dc(double v);                            // dc(v) of §II-C [m]
double initial_kappa(const FanParams& p, double steer);  // tan(δ0)/ℓ [1/m]

struct Tentacle {
  int index{0};           // 0 is the rightmost tentacle
  double kappa0{0.0};     // curvature at s = 0 [1/m]
  double sharpness{0.0};  // σ [1/m²], 0 for arcs
  double length{0.0};     // [m]
  ClothoidPath path;      // starts at the centre of gravity, heading +x
};

struct Fan {
  Family family{Family::clothoid};
  double speed{0.0};               // [m/s]
  double steer{0.0};               // [rad] δ0
  double length{0.0};              // [m] L(v) (vh2008: the speed set's base length)
  double collision_distance{0.0};  // [m] Lc
  double kappa0{0.0};              // [1/m] curvature of the current steering
  double kappa_max{0.0};           // [1/m]
  double kappa_limit{0.0};         // [1/m]
  double dc{0.0};                  // [m] classification radius
  int speed_set{-1};               // vh2008 only: the speed set used
  std::vector<Tentacle> tentacles;
};

// Refuses a speed outside [0, speed_max], |steer| > steer_max, NaN or inf.
void validate_state(const FanParams& p, double speed, double steer);

// Builds the fan of a family at speed v and steering δ0. Throws InputError on bad input.
Fan make_fan(Family family, const FanParams& p, double speed, double steer);
// The zone half-width dc [m] of a family's fan at `speed` (its own rule, or the one p.zone names).
double zone_dc(Family family, const FanParams& p, double speed);

}  // namespace tentacles
