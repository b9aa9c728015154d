#include "tentacles/tracking.hpp"

#include <algorithm>
#include <cmath>

#include "tentacles/error.hpp"

namespace tentacles {

void validate(const ControllerParams& p) {
  if (p.law != "ii" && p.law != "pure_pursuit")
    throw InputError("controller law = '" + p.law + "' is not one of ii, pure_pursuit");
  require_positive("controller K", p.K);
  require_positive("controller lambda", p.lambda);
  require_positive("controller lookahead_time", p.lookahead_time);
  require_positive("controller lookahead_min", p.lookahead_min);
  require_positive("controller period", p.period);
  require_non_negative("controller preview_time", p.preview_time);
  if (p.period > 0.1) fail_value("controller period", p.period, "must be <= 0.1 s");
}

TrackedPath TrackedPath::from_tentacle(const ClothoidPath& tentacle, const Pose2& at, double step) {
  const SampledPath sp = sample(tentacle, step);
  TrackedPath p;
  for (std::size_t k = 0; k < sp.size(); ++k) {
    const Vec2 w = at.to_world({sp.x[k], sp.y[k]});
    p.s.push_back(sp.s[k]);
    p.x.push_back(w.x());
    p.y.push_back(w.y());
    p.theta.push_back(sp.theta[k] + at.psi);
    p.kappa.push_back(sp.kappa[k]);
  }
  return p;
}

TrackedPath::Projection TrackedPath::project(double px, double py) const {
  const std::size_t n = x.size();
  double best = INFINITY;
  Projection out{0, theta.front(), kappa.front(), 0};
  for (std::size_t i = 0; i + 1 < n; ++i) {
    const double ax = x[i], ay = y[i], dx = x[i + 1] - ax, dy = y[i + 1] - ay;
    const double len2 = dx * dx + dy * dy;
    if (len2 <= 0.0) continue;
    const bool last = i + 2 == n;
    double t = ((px - ax) * dx + (py - ay) * dy) / len2;
    t = last ? std::max(t, 0.0) : std::clamp(t, 0.0, 1.0);  // the last segment extends straight
    const double qx = ax + t * dx, qy = ay + t * dy;
    const double d2 = (px - qx) * (px - qx) + (py - qy) * (py - qy);
    if (d2 < best) {
      best = d2;
      const double th = t <= 1.0 ? theta[i] + t * (theta[i + 1] - theta[i]) : theta[i + 1];
      const double sgn = (dx * (py - qy) - dy * (px - qx)) >= 0 ? 1.0 : -1.0;
      out = {sgn * std::sqrt(d2), th,
             t <= 1.0 ? kappa[i] + t * (kappa[i + 1] - kappa[i]) : kappa[i + 1],
             s[i] + t * (s[i + 1] - s[i])};
    }
  }
  return out;
}

Vec2 TrackedPath::point_at(double sq) const {
  const std::size_t n = s.size();
  if (sq >= s.back()) {
    const double d = sq - s.back();
    return {x.back() + d * std::cos(theta.back()), y.back() + d * std::sin(theta.back())};
  }
  const auto it = std::upper_bound(s.begin(), s.end(), sq);
  const std::size_t i =
      std::min<std::size_t>(n - 2, static_cast<std::size_t>(std::max<long>(0, it - s.begin() - 1)));
  const double t = (sq - s[i]) / std::max(s[i + 1] - s[i], 1e-12);
  return {x[i] + t * (x[i + 1] - x[i]), y[i] + t * (y[i + 1] - y[i])};
}

double TrackedPath::kappa_at(double sq) const {
  if (sq >= s.back()) return kappa.back();
  if (sq <= s.front()) return kappa.front();
  const auto it = std::upper_bound(s.begin(), s.end(), sq);
  const std::size_t i = static_cast<std::size_t>(it - s.begin()) - 1;
  const double t = (sq - s[i]) / std::max(s[i + 1] - s[i], 1e-12);
  return kappa[i] + t * (kappa[i + 1] - kappa[i]);
}

double ii_steering(const ControllerParams& c, const VehicleParams& v, const VehicleState& s,
                   const TrackedPath::Projection& proj, double rho) {
  const double vx = std::max(s.vx, 0.5);  // the law divides by Vx; below 0.5 m/s hold it there
  const double dpsi = s.psi - proj.heading;
  const double e = proj.e;
  const double e_dot = s.vx * std::sin(dpsi) + s.vy * std::cos(dpsi);
  const double m = v.mass, cf = v.cornering_front, cr = v.cornering_rear;
  return -m * (c.K + c.lambda) / cf * e_dot - m * c.K * c.lambda / cf * e +
         (cf + cr) / cf * s.beta() + (v.lf * cf - v.lr * cr) / (cf * vx) * s.yaw_rate +
         m * vx * vx / cf * rho;
}

double pure_pursuit_steering(const ControllerParams& c, const VehicleParams& v,
                             const VehicleState& s, const TrackedPath& path,
                             const TrackedPath::Projection& proj) {
  const double ld = std::max(c.lookahead_min, c.lookahead_time * s.vx);
  const Vec2 target = path.point_at(proj.s + ld);
  const Pose2 pose{s.x, s.y, s.psi};
  const Vec2 local = pose.to_local(target);
  const double alpha = std::atan2(local.y(), local.x());
  return std::atan2(2.0 * v.wheelbase() * std::sin(alpha), local.norm());
}

double steering_command(const ControllerParams& c, const VehicleParams& v, const VehicleState& s,
                        const TrackedPath& path) {
  return steering_command(c, v, s, path, path.project(s.x, s.y));
}

double steering_command(const ControllerParams& c, const VehicleParams& v, const VehicleState& s,
                        const TrackedPath& path, const TrackedPath::Projection& proj) {
  if (c.law != "ii") return pure_pursuit_steering(c, v, s, path, proj);
  const double rho = c.preview_time > 0.0
                         ? path.kappa_at(proj.s + c.preview_time * std::max(s.vx, 0.0))
                         : proj.kappa;
  return ii_steering(c, v, s, proj, rho);
}

}  // namespace tentacles
