#include "tentacles/agent/recovery.hpp"

#include <algorithm>
#include <array>
#include <cmath>

#include "tentacles/base/error.hpp"

namespace tentacles {

const FieldTable<RecoveryParams>& recovery_fields() {
  using P = RecoveryParams;
  using R = Rule;
  static const FieldTable<P> t{
      "recovery",
      {field("enabled", &P::enabled, "", "reverse out of a stop with nothing navigable"),
       field("wait", &P::wait, "s", "standing with nothing navigable before reversing",
             R::non_negative()),
       field("distance", &P::distance, "m", "reversed at most, one manoeuvre", R::positive()),
       field("speed", &P::speed, "m/s", "reversing speed", R::range(0.1, 5.0)),
       field("clearance", &P::clearance, "m", "kept from blocked cells, reversing",
             R::non_negative()),
       field("traffic_range", &P::traffic_range, "m", "no moving object this close",
             R::non_negative()),
       field("attempts", &P::attempts, "", "manoeuvres in a row", R::range(0, 100)),
       field("progress", &P::progress, "m", "driven on: the next stop is a new one",
             R::positive())}};
  return t;
}

void validate(const RecoveryParams& p) {
  check_fields(recovery_fields(), p);
}

namespace {

constexpr double kSample = 0.25;   // [m] between the poses checked along the arc
constexpr double kLookBack = 1.0;  // [m] the stretch behind that must stay clear, reversing

// The ego-frame pose after reversing s [m] at curvature kappa [1/m] of the rear axle, which
// lies `rear_axle` [m] behind the reference point: back along the circle driven forward.
Pose2 reversed_pose(double s, double kappa, double rear_axle) {
  const double psi = -kappa * s;
  const double rx = std::abs(kappa) < 1e-9 ? -s : -std::sin(kappa * s) / kappa;
  const double ry = std::abs(kappa) < 1e-9 ? 0.0 : (1.0 - std::cos(kappa * s)) / kappa;
  return {-rear_axle + rx + rear_axle * std::cos(psi), ry + rear_axle * std::sin(psi), psi};
}

bool inside(const Vec2& q, const VehicleParams& car, double margin) {
  return q.x() <= car.body_front() + margin && q.x() >= -car.body_rear() - margin &&
         std::abs(q.y()) <= 0.5 * car.width + margin;
}

}  // namespace

CellBox reverse_region(const GridSpec& g, const VehicleParams& car, double distance,
                       double clearance) {
  // Any pose within `distance` of the start: a disk around the car's body.
  const double r = std::hypot(std::max(car.body_front(), car.body_rear()), 0.5 * car.width) +
                   distance + clearance + g.resolution;
  CellBox b;
  b.include(static_cast<int>(std::floor((-r - g.origin_x) / g.resolution)),
            static_cast<int>(std::floor((-r - g.origin_y) / g.resolution)));
  b.include(static_cast<int>(std::floor((r - g.origin_x) / g.resolution)),
            static_cast<int>(std::floor((r - g.origin_y) / g.resolution)));
  return b.clipped(g);
}

bool reverse_clear(const BitGrid& bits, const VehicleParams& car, double steer, double distance,
                   double clearance) {
  const GridSpec& g = bits.spec;
  const CellBox box = reverse_region(g, car, distance, clearance);
  const double kappa = std::tan(steer) / car.wheelbase();
  const double rear_axle = car.lr;  // the KS model's too (step_ks)
  const Pose2 start{0.0, 0.0, 0.0};
  const int n = static_cast<int>(std::ceil(distance / kSample));
  for (int iy = box.iy0; iy <= box.iy1; ++iy)
    for (int ix = box.ix0; ix <= box.ix1; ++ix) {
      if (!bits.blocked(ix, iy)) continue;
      const Vec2 c(g.centre_x(ix), g.centre_y(iy));
      // A cell already within the clearance where the car stands must not be touched.
      const double margin = inside(start.to_local(c), car, clearance) ? 0.0 : clearance;
      for (int k = 1; k <= n; ++k) {
        const Pose2 pose = reversed_pose(std::min(distance, k * kSample), kappa, rear_axle);
        if (inside(pose.to_local(c), car, margin)) return false;
      }
    }
  return true;
}

double reverse_steer(double heading_error, double steer_max) {
  // Reversing, ψ̇ = v·tan δ/ℓ with v < 0: the wheels turn against the heading wanted.
  return -steer_max * std::clamp(heading_error / 0.5, -1.0, 1.0);
}

bool Recovery::choose(double turn, double distance, const Clear& clear) {
  // The arc that turns the heading fully, half, or straight back: the first clear all the way,
  // else the first clear for the next stretch (the car then reverses as far as it stays clear).
  const std::array<double, 3> steers{turn, 0.5 * turn, 0.0};
  for (const double reach : {distance, std::min(distance, kLookBack)})
    for (const double d : steers)
      if (clear(d, reach)) {
        steer_ = d;
        return true;
      }
  return false;
}

bool Recovery::traffic_near(const RecoveryParams& p, const Observation& obs) const {
  const Vec2 here(obs.ego.x, obs.ego.y);
  for (const ObservedObject& o : obs.objects)
    if (o.moving && o.shape.distance(here) < p.traffic_range) return true;
  return false;
}

RecoveryPhase Recovery::update(const RecoveryParams& p, const Observation& obs, bool blocked,
                               double heading_error, double steer_max, double period,
                               const Clear& clear) {
  const VehicleState& st = obs.ego;
  const Vec2 here(st.x, st.y);
  const bool idle = phase_ == RecoveryPhase::none;  // so far: here it may begin
  if (idle) {
    if (attempts_ > 0 && (here - start_).norm() > p.progress) attempts_ = 0;  // a new stop
    standing_ = blocked && std::abs(st.vx) < 0.05 ? standing_ + period : 0.0;
    if (!p.enabled || standing_ < p.wait || attempts_ >= p.attempts || traffic_near(p, obs))
      return phase_;
    if (!choose(reverse_steer(heading_error, steer_max), p.distance, clear)) return phase_;
    phase_ = RecoveryPhase::steer;
    start_ = last_ = here;
    reversed_ = 0.0;
    ++attempts_;
  } else {
    reversed_ += (here - last_).norm();
    last_ = here;
  }
  const double left = p.distance - reversed_;
  // The wheels turn first, standing, so that the car drives the arc checked. It ends once the
  // distance is driven (a tentacle navigable a metre back would block again a metre on), the way
  // back closes or traffic comes near (all known clear as it begins: choose checked the arc).
  const bool reversing = phase_ == RecoveryPhase::reverse;
  const double ahead = std::min(left, kLookBack);
  if (!idle && (left <= 0.0 || traffic_near(p, obs) || !clear(steer_, ahead) ||
                (reversing && !clear(st.steer, ahead)))) {
    phase_ = RecoveryPhase::none;
    standing_ = 0.0;
  } else if (!reversing && std::abs(st.steer - steer_) < 0.02) {
    phase_ = RecoveryPhase::reverse;
  }
  return phase_;
}

}  // namespace tentacles
