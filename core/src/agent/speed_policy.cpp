#include "tentacles/agent/speed_policy.hpp"

#include <algorithm>
#include <cmath>

#include "tentacles/base/error.hpp"

namespace tentacles {

const FieldTable<SpeedPolicyParams>& speed_fields() {
  using P = SpeedPolicyParams;
  using R = Rule;
  static const FieldTable<P> t{
      "speed_policy",
      {field("mode", &P::mode, "", "the speed policy"),
       field("lateral_accel_max", &P::lateral_accel_max, "m/s^2", "v_curve = sqrt(a/|kappa|)",
             R::positive()),
       field("comfort_decel", &P::comfort_decel, "m/s^2", "v_stop and the command's fall",
             R::positive()),
       field("comfort_accel", &P::comfort_accel, "m/s^2", "the command's rise", R::positive()),
       field("jerk_max", &P::jerk_max, "m/s^3", "the command's change of acceleration",
             R::positive()),
       field("brake_jerk_max", &P::brake_jerk_max, "m/s^3",
             "its change braking, releasing, pressed from behind and in fallback", R::positive()),
       field("stop_margin", &P::stop_margin, "m", "v_stop stops this far before an obstacle",
             R::non_negative()),
       field("time_gap", &P::time_gap, "s", "v_follow = (d_free - margin)/time_gap", R::positive()),
       field("rear_range", &P::rear_range, "m",
             "the command keeps up with a faster car this close behind", R::non_negative()),
       field("rear_accel", &P::rear_accel, "m/s^2", "the command's rise while such a car closes in",
             R::positive()),
       field("creep_speed", &P::creep_speed, "m/s", "the lowest speed searched; restarts",
             R::positive()),
       field("search_step", &P::search_step, "m/s", "between the speeds searched",
             R::range(0.05, 30.0)),
       field("preview_time", &P::preview_time, "s",
             "reference bends read out to the braking distance plus this", R::non_negative())}};
  return t;
}

void validate(const SpeedPolicyParams& p) {
  check_fields(speed_fields(), p);
  if (p.brake_jerk_max < p.jerk_max)
    fail_value("speed_policy brake_jerk_max", p.brake_jerk_max, "must be >= jerk_max");
}

double preview_reach(const SpeedPolicyParams& p, double v) {
  return v * v / (2.0 * p.comfort_decel) + p.preview_time * v;
}

double braking_speed(double d, double v_end_sq, double b, double onset) {
  const double bt = b * onset;
  return -bt + std::sqrt(bt * bt + v_end_sq + 2.0 * b * std::max(0.0, d));
}

double reference_speed(const SpeedPolicyParams& p, const ReferencePath& ref, double v,
                       double onset) {
  const std::vector<Vec2>& pts = ref.points;
  const double reach = preview_reach(p, v) + kChord;
  // From the first point ahead of the car; s is the distance driven to reach each point.
  std::size_t i = 0;
  while (i < pts.size() && pts[i].x() <= 0.0) ++i;
  double limit = INFINITY, s = i < pts.size() ? pts[i].norm() : 0.0;
  for (; i < pts.size() && s <= reach; ++i) {
    // A chord back and a chord on from point i.
    std::size_t a = i, c = i;
    while (a > 0 && (pts[i] - pts[a]).norm() < kChord) --a;
    while (c + 1 < pts.size() && (pts[c] - pts[i]).norm() < kChord) ++c;
    const Vec2 u = pts[i] - pts[a], w = pts[c] - pts[i];
    const double lu = u.norm(), lw = w.norm(), lc = (pts[c] - pts[a]).norm();
    if (lu >= kChord && lw >= kChord && lc > 0.0) {
      const double kappa = 2.0 * std::abs(u.x() * w.y() - u.y() * w.x()) / (lu * lw * lc);
      if (kappa > 0.0)
        limit =
            std::min(limit, braking_speed(s, p.lateral_accel_max / kappa, p.comfort_decel, onset));
    }
    if (i + 1 < pts.size()) s += (pts[i + 1] - pts[i]).norm();
  }
  return limit;
}

namespace {

// A command from the comfort bounds, lifted to the speed of a closing car and then bounded by the
// limit. Recorded traffic does not react: slowing for comfort in front of a closing car gets the
// car hit. The floor lifts only the comfort bounds; the limit, grip and obstacles still bind.
SpeedCommand lifted(SpeedCommand c, const SpeedBounds& b) {
  if (b.rear > c.speed) c = {b.rear, SpeedReason::rear};
  if (b.limit < c.speed) c = {b.limit, SpeedReason::limit};
  c.pressed = b.rear > 0.0;
  return c;
}

}  // namespace

double zone_limit(const SpeedPolicyParams& p, const std::vector<SpeedZone>& zones, double s) {
  double v = INFINITY;
  for (const SpeedZone& z : zones) {
    if (s > z.s_end) continue;
    const double ahead = std::max(0.0, z.s_start - s);
    // At half the comfort deceleration: the jerk-limited profile eases into braking, and lags a
    // command planned at the full rate.
    v = std::min(v, std::sqrt(z.limit * z.limit + p.comfort_decel * ahead));
  }
  return v;
}

double schedule_speed(double remaining, double t, double t_start, double t_end, double period) {
  if (!(remaining > 0.0) || !std::isfinite(t_end)) return NAN;
  const double mid = 0.5 * (t_start + t_end);
  const double aim = mid - t >= period ? mid : t_end;
  return remaining / std::max(aim - t, period);
}

SpeedCommand adaptive_speed(const SpeedPolicyParams& p, const SpeedBounds& b, const Decision& d,
                            const TrackedPath& path, const ReferencePath& reference, double v,
                            double tentacle_accel) {
  SpeedCommand c{b.target, SpeedReason::target};
  // The brake builds up over the lag and at the command's jerk limit (half its ramp's time is
  // lost).
  const double comfort_onset = b.lag + 0.5 * p.comfort_decel / p.jerk_max;
  const double obstacle_onset = b.lag + 0.5 * p.comfort_decel / p.brake_jerk_max;
  const double v_bend = reference_speed(p, reference, v, comfort_onset);
  if (v_bend < c.speed) c = {v_bend, SpeedReason::curve};
  if (b.navigable < c.speed) c = {b.navigable, SpeedReason::navigable};
  c = lifted(c, b);
  // The tentacle is re-planned every cycle: only the part the car reaches before it could stop
  // (plus the preview) bounds the speed, not the far end of an outer tentacle.
  const double reach = preview_reach(p, std::max(v, p.creep_speed));
  double kappa = 0.0;
  for (std::size_t i = 0; i < path.kappa.size() && path.s[i] <= reach; ++i)
    kappa = std::max(kappa, std::abs(path.kappa[i]));
  if (kappa > 0.0) {
    const double v_curve = std::sqrt(std::max(p.lateral_accel_max, tentacle_accel) / kappa);
    if (v_curve < c.speed) c = {v_curve, SpeedReason::curve};
  }
  const auto& free = d.chosen_free();
  if (free) {
    const double v_stop =
        braking_speed(*free - p.stop_margin, 0.0, p.comfort_decel, obstacle_onset);
    if (v_stop < c.speed) c = {v_stop, SpeedReason::stop};
    const double v_follow = std::max(0.0, *free - p.stop_margin) / p.time_gap;
    if (v_follow < c.speed) c = {v_follow, SpeedReason::follow};
  }
  // The planner found this tentacle navigable: creeping along it is safe, and keeps a stopped
  // car from waiting for ever in front of what it can drive around.
  if (c.speed < p.creep_speed && b.target >= p.creep_speed) c = {p.creep_speed, SpeedReason::creep};
  c.pressed = b.rear > 0.0;
  return c;
}

SpeedCommand searched_speed(const SpeedBounds& b) {
  return lifted({b.target, SpeedReason::search}, b);
}

void SpeedProfile::step(const SpeedPolicyParams& p, const SpeedCommand& goal, double dt) {
  const double e = goal.speed - speed;
  // The largest acceleration that still eases to zero, at jerk_max in steps of dt, by the goal:
  // a²/2j + a·dt = |e| (the discrete sum is at most that); and proportional within a step of it, so
  // it settles, not chatters.
  const double jd = p.jerk_max * dt;
  const double ease =
      std::min(0.5 * (std::sqrt(4.0 * jd * jd + 8.0 * p.jerk_max * std::abs(e)) - 2.0 * jd),
               std::abs(e) / dt);
  const double up = goal.pressed ? p.rear_accel : p.comfort_accel;
  const double wanted = std::clamp(std::copysign(ease, e), -p.comfort_decel, up);
  const bool obstacle = goal.reason == SpeedReason::stop || goal.reason == SpeedReason::follow ||
                        goal.reason == SpeedReason::navigable || goal.reason == SpeedReason::search;
  const double jb = p.brake_jerk_max * dt;
  const double jd_fall = obstacle ? jb : jd;
  // A brake is let off at brake_jerk_max: holding it at the comfort jerk would slow the car below
  // what the way needs, to where the fan is so short that the car creeps into what it slowed for.
  const double rise_to =
      goal.pressed ? accel + jb : std::max(accel + jd, std::min(accel + jb, std::min(0.0, wanted)));
  accel = std::clamp(wanted, accel - jd_fall, rise_to);
  speed = std::max(0.0, speed + accel * dt);
}

}  // namespace tentacles
