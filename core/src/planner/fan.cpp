#include "tentacles/planner/fan.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "tentacles/base/error.hpp"
#include "tentacles/base/field_table.hpp"

namespace tentacles {

const FieldTable<FanParams>& fan_fields() {
  using P = FanParams;
  using R = Rule;
  static const FieldTable<P> t{
      "fan",
      {field("count", &P::count, "", "tentacles per fan", R::range(2, 10001)),
       field("t0", &P::t0, "s", "length gain: L = t0*v - L0", R::positive()),
       field("L0", &P::L0, "m", "length offset", R::positive()),
       field("low_speed_length", &P::low_speed_length, "m", "length at v <= 1 m/s", R::positive()),
       field("wheelbase", &P::wheelbase, "m", "", R::positive()),
       field("vehicle_width", &P::vehicle_width, "m", "", R::positive()),
       field("steer_max", &P::steer_max, "rad", "steering limit, < pi/2", R::positive()),
       field("lateral_accel_max", &P::lateral_accel_max, "m/s^2", "amax: kmax = amax/v^2",
             R::positive()),
       field("comfort_decel_max", &P::comfort_decel_max, "m/s^2", "acmax: Lc = v^2/acmax",
             R::positive()),
       field("collision_distance_min", &P::collision_distance_min, "m", "floor of Lc",
             R::positive()),
       field("circular_dc_factor", &P::circular_dc_factor, "",
             "circular and vh2008 classification radius, in vehicle widths", R::positive()),
       field("speed_max", &P::speed_max, "m/s", "higher speeds are refused", R::positive()),
       field("dc_scale", &P::dc_scale, "", "multiplies every family's dc", R::range(0.1, 10.0)),
       field("lc_scale", &P::lc_scale, "", "multiplies Lc(v)", R::range(0.1, 10.0)),
       field("zone", &P::zone, "", "whose dc rule classifies"),
       field("vh_speed_sets", &P::vh_speed_sets, "", "vh2008 speed sets", R::range(2, 1e9)),
       field("vh_count", &P::vh_count, "", "vh2008 arcs per set, odd", R::range(3, 10001)),
       field("vh_speed_start", &P::vh_speed_start, "m/s", "vh2008 speed of set 0",
             R::non_negative()),
       field("vh_speed_end", &P::vh_speed_end, "m/s", "vh2008 speed of the last set",
             R::positive()),
       field("vh_base_length", &P::vh_base_length, "m", "vh2008 base length", R::positive()),
       field("vh_length_gain", &P::vh_length_gain, "m", "vh2008 length gain", R::non_negative()),
       field("vh_radius_ratio", &P::vh_radius_ratio, "", "vh2008 radius ratio rho",
             R::positive())}};
  return t;
}

void validate(const FanParams& p) {
  check_fields(fan_fields(), p);
  if (p.steer_max >= std::numbers::pi / 2)
    fail_value("fan steer_max", p.steer_max, "must be < pi/2");
  if (p.vh_count % 2 == 0) fail_value("fan vh_count", p.vh_count, "must be odd");
  if (!(p.vh_speed_end > p.vh_speed_start))
    fail_value("fan vh_speed_end", p.vh_speed_end, "must be > vh_speed_start");
}

double tentacle_length(const FanParams& p, double v) {
  return v > 1.0 ? p.t0 * v - p.L0 : p.low_speed_length;
}

double collision_distance(const FanParams& p, double v) {
  return std::max(p.lc_scale * v * v / p.comfort_decel_max, p.collision_distance_min);
}

double navigable_speed(const FanParams& p, double d) {
  if (d < p.collision_distance_min) return 0.0;
  return std::sqrt(d * p.comfort_decel_max / p.lc_scale);
}

double kappa_limit(const FanParams& p) {
  return std::tan(p.steer_max) / p.wheelbase;
}

double kappa_max(const FanParams& p, double v) {
  const double lim = kappa_limit(p);
  return v > 0.0 ? std::min(p.lateral_accel_max / (v * v), lim) : lim;
}

double clothoid_dc(double v) {
  return v < 3.0 ? 1.4 + 0.2 * v / 3.0 : 1.6 + 0.6 * (v - 3.0) / 15.0;
}

double initial_kappa(const FanParams& p, double steer) {
  return std::tan(steer) / p.wheelbase;
}

namespace {

// u_i = (2i − (n − 1))/(n − 1), uniform in [−1, 1] and exactly antisymmetric: u_{n−1−i} = −u_i.
double mirror_unit(int i, int n) {
  return static_cast<double>(2 * i - (n - 1)) / static_cast<double>(n - 1);
}

Tentacle make_tentacle(int index, double kappa0, double sigma, double length, double kappa_lim) {
  return {index, kappa0, sigma, length, saturated_clothoid(kappa0, sigma, length, kappa_lim)};
}

// The speed set of von Hundelshausen 2008 nearest to v: its index, speed, base length and the
// curvatures of its arcs, ordered from rightmost to leftmost.
struct SpeedSet {
  int index;
  double length;
  std::vector<double> curvatures;
};

SpeedSet vh2008_speed_set(const FanParams& p, double v) {
  const int n = p.vh_speed_sets;
  int best = 0;
  double best_gap = INFINITY;
  for (int j = 0; j < n; ++j) {
    const double q = static_cast<double>(j) / (n - 1);
    const double vj = p.vh_speed_start + std::pow(q, 1.2) * (p.vh_speed_end - p.vh_speed_start);
    if (std::abs(v - vj) < best_gap) {
      best_gap = std::abs(v - vj);
      best = j;
    }
  }
  const double q = static_cast<double>(best) / (n - 1);
  const double length = p.vh_base_length + p.vh_length_gain * std::pow(q, 1.2);
  const double dphi = 1.2 * std::numbers::pi / 2.0;
  // 1/R_j written as a curvature, so the last set (q = 1, R = ∞) is straight without dividing by 0.
  const double seed_curvature = dphi * (1.0 - std::pow(q, 0.9)) / length;
  const int half = p.vh_count / 2;  // 40 for 81 arcs: k < 40 one side, 40 straight, k > 40 other
  // k < half: radius ρ^k·R_j (left); k = half: straight; k > half: radius −ρ^(k−half−1)·R_j.
  std::vector<double> curv;
  curv.reserve(p.vh_count);
  for (int k = 0; k < p.vh_count; ++k) {
    if (k < half)
      curv.push_back(seed_curvature / std::pow(p.vh_radius_ratio, k));
    else if (k == half)
      curv.push_back(0.0);
    else
      curv.push_back(-seed_curvature / std::pow(p.vh_radius_ratio, k - half - 1));
  }
  // The original numbering is not monotone in curvature; sort so that index 0 is the rightmost.
  std::sort(curv.begin(), curv.end());
  return {best, length, curv};
}

}  // namespace

void validate_state(const FanParams& p, double speed, double steer) {
  require_range("speed", speed, 0.0, p.speed_max);
  require_finite("steer", steer);
  if (std::abs(steer) > p.steer_max)
    fail_value("steer", steer, "must satisfy |steer| <= steer_max = " + show(p.steer_max));
}

Fan make_fan(Family family, const FanParams& p, double speed, double steer) {
  validate(p);
  validate_state(p, speed, steer);

  Fan fan;
  fan.family = family;
  fan.speed = speed;
  fan.steer = steer;
  fan.length = tentacle_length(p, speed);
  if (!(fan.length > 0.0))
    fail_value("tentacle length t0*v - L0", fan.length, "must be > 0 (check t0 and L0)");
  fan.collision_distance = collision_distance(p, speed);
  fan.kappa0 = initial_kappa(p, steer);
  fan.kappa_limit = kappa_limit(p);
  fan.kappa_max = kappa_max(p, speed);

  switch (family) {
    case Family::clothoid: {
      const double lc = fan.collision_distance;
      // σ_i = (−κmax − κ0)/Lc + i·(2κmax/Lc)/(count − 1), written as (u_i·κmax − κ0)/Lc with
      // u_i = (2i − (count − 1))/(count − 1): the numerator is an exact integer, so the fan at −δ0
      // is the bit-exact mirror of the fan at δ0 (the table engine relies on it).
      for (int i = 0; i < p.count; ++i)
        fan.tentacles.push_back(make_tentacle(
            i, fan.kappa0, (mirror_unit(i, p.count) * fan.kappa_max - fan.kappa0) / lc, fan.length,
            fan.kappa_limit));
      break;
    }
    case Family::circular: {
      for (int i = 0; i < p.count; ++i)
        fan.tentacles.push_back(make_tentacle(i, mirror_unit(i, p.count) * fan.kappa_max, 0.0,
                                              fan.length, fan.kappa_limit));
      break;
    }
    case Family::vh2008: {
      const SpeedSet set = vh2008_speed_set(p, speed);
      fan.speed_set = set.index;
      fan.length = set.length;
      fan.kappa_max = std::max(std::abs(set.curvatures.front()), std::abs(set.curvatures.back()));
      for (std::size_t i = 0; i < set.curvatures.size(); ++i) {
        // The original arcs are kept as they are, even beyond this car's steering limit.
        Tentacle t{static_cast<int>(i), set.curvatures[i], 0.0, set.length, {}};
        t.path.segments.push_back({0.0, 0.0, 0.0, set.curvatures[i], 0.0, set.length});
        fan.tentacles.push_back(std::move(t));
      }
      break;
    }
  }
  fan.dc = zone_dc(family, p, speed);
  return fan;
}

double zone_dc(Family family, const FanParams& p, double speed) {
  const bool clothoid =
      p.zone == ZoneRule::own ? family == Family::clothoid : p.zone == ZoneRule::clothoid;
  return clothoid ? p.dc_scale * clothoid_dc(speed)
                  : p.dc_scale * p.circular_dc_factor * p.vehicle_width;
}

}  // namespace tentacles
