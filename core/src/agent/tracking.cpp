#include "tentacles/agent/tracking.hpp"

#include <algorithm>
#include <cmath>

#include "tentacles/base/error.hpp"

namespace tentacles {

const FieldTable<ControllerParams>& controller_fields() {
  using P = ControllerParams;
  using R = Rule;
  static const FieldTable<P> t{
      "controller",
      {field("law", &P::law, "", "the steering law"),
       field("K", &P::K, "1/s", "I&I: convergence rate of z", R::positive()),
       field("lambda", &P::lambda, "1/s", "I&I: convergence rate of e", R::positive()),
       field("preview_time", &P::preview_time, "s", "I&I: curvature read this far ahead",
             R::non_negative()),
       field("path_frame", &P::path_frame, "", "the tracked tentacle's start"),
       field("lookahead_time", &P::lookahead_time, "s", "pure pursuit", R::positive()),
       field("lookahead_min", &P::lookahead_min, "m", "pure pursuit", R::positive()),
       field("period", &P::period, "s", "control period, <= 0.1 s", R::positive())}};
  return t;
}

void validate(const ControllerParams& p) {
  check_fields(controller_fields(), p);
  if (p.period > 0.1) fail_value("controller period", p.period, "must be <= 0.1 s");
}

TrackedPath TrackedPath::from_tentacle(const ClothoidPath& tentacle, const Pose2& at, double step) {
  return from_samples(sample(tentacle, step), at);
}

TrackedPath TrackedPath::from_samples(const SampledPath& sp, const Pose2& at) {
  TrackedPath p;
  const PoseFrame frame(at);
  for (std::size_t k = 0; k < sp.size(); ++k) {
    p.points.push_back(frame.to_world({sp.x[k], sp.y[k]}));
    p.s.push_back(sp.s[k]);
    p.theta.push_back(sp.theta[k] + at.psi);
    p.kappa.push_back(sp.kappa[k]);
  }
  return p;
}

TrackedPath::Projection TrackedPath::project(const Vec2& p) const {
  const SegmentHit h = nearest_on_segments(points, p, {0, points.size() - 1, false, true});
  if (!std::isfinite(h.distance2)) return {0, theta.front(), kappa.front(), 0};
  const std::size_t i = h.segment;
  const double t = h.t;
  const Vec2 ab = points[i + 1] - points[i], d = p - h.point;
  const double e = std::sqrt(h.distance2);
  return {ab.x() * d.y() - ab.y() * d.x() >= 0 ? e : -e,
          t <= 1.0 ? theta[i] + t * (theta[i + 1] - theta[i]) : theta[i + 1],
          t <= 1.0 ? kappa[i] + t * (kappa[i + 1] - kappa[i]) : kappa[i + 1],
          s[i] + t * (s[i + 1] - s[i])};
}

Vec2 TrackedPath::point_at(double sq) const {
  const std::size_t n = s.size();
  if (sq >= s.back()) {
    const double d = sq - s.back();
    return points.back() + d * Vec2(std::cos(theta.back()), std::sin(theta.back()));
  }
  const auto it = std::upper_bound(s.begin(), s.end(), sq);
  const std::size_t i =
      std::min<std::size_t>(n - 2, static_cast<std::size_t>(std::max<long>(0, it - s.begin() - 1)));
  const double t = (sq - s[i]) / std::max(s[i + 1] - s[i], 1e-12);
  return points[i] + t * (points[i + 1] - points[i]);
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
  return steering_command(c, v, s, path, path.project({s.x, s.y}));
}

double steering_command(const ControllerParams& c, const VehicleParams& v, const VehicleState& s,
                        const TrackedPath& path, const TrackedPath::Projection& proj) {
  if (c.law != SteeringLaw::ii) return pure_pursuit_steering(c, v, s, path, proj);
  const double rho = c.preview_time > 0.0
                         ? path.kappa_at(proj.s + c.preview_time * std::max(s.vx, 0.0))
                         : proj.kappa;
  return ii_steering(c, v, s, proj, rho);
}

}  // namespace tentacles
