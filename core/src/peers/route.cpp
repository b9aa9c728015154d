#include "tentacles/peers/route.hpp"

#include <algorithm>
#include <cmath>

namespace tentacles {

TrackedPath path_through(std::vector<Vec2> points) {
  TrackedPath p;
  p.points = std::move(points);
  const std::size_t n = p.points.size();
  p.s.assign(n, 0.0);
  p.theta.assign(n, 0.0);
  p.kappa.assign(n, 0.0);
  for (std::size_t i = 0; i < n; ++i) {
    const std::size_t a = i + 1 < n ? i : i - 1;
    const Vec2 d = p.points[a + 1] - p.points[a];
    p.theta[i] = std::atan2(d.y(), d.x());
    if (i == 0) continue;
    p.s[i] = p.s[i - 1] + (p.points[i] - p.points[i - 1]).norm();
    p.theta[i] = p.theta[i - 1] + std::remainder(p.theta[i] - p.theta[i - 1], 2.0 * M_PI);
  }
  for (std::size_t i = 1; i + 1 < n; ++i)
    p.kappa[i] = (p.theta[i] - p.theta[i - 1]) / std::max(1e-6, 0.5 * (p.s[i + 1] - p.s[i - 1]));
  return p;
}

TrackedPath route_window(ReferenceTracker& reference, const Pose2& pose, double behind,
                         double ahead) {
  const ReferencePath local = reference.local_window(pose, behind, ahead);
  std::vector<Vec2> points;
  for (const Vec2& q : local.points) {
    const Vec2 w = pose.to_world(q);
    if (points.empty() || (w - points.back()).norm() >= 1e-6) points.push_back(w);
  }
  if (points.size() < 2)
    points.push_back(points.back() + Vec2(std::cos(pose.psi), std::sin(pose.psi)));
  return path_through(std::move(points));
}

namespace {

// The natural spline's second derivatives at the points (Thomas algorithm on the tridiagonal
// system; 0 at both ends).
std::vector<Vec2> spline_moments(const std::vector<Vec2>& p, const std::vector<double>& h) {
  const std::size_t n = p.size();
  std::vector<Vec2> m(n, Vec2::Zero()), rhs(n, Vec2::Zero());
  std::vector<double> diag(n, 1.0), upper(n, 0.0);
  for (std::size_t i = 1; i + 1 < n; ++i) {
    const Vec2 r = 6.0 * ((p[i + 1] - p[i]) / h[i] - (p[i] - p[i - 1]) / h[i - 1]);
    const double lower = h[i - 1], d = 2.0 * (h[i - 1] + h[i]) - lower * upper[i - 1];
    diag[i] = d;
    upper[i] = h[i] / d;
    rhs[i] = (r - lower * rhs[i - 1]) / d;
  }
  for (std::size_t i = n - 2; i >= 1; --i) m[i] = rhs[i] - upper[i] * m[i + 1];
  return m;
}

}  // namespace

std::vector<Vec2> spline_through(const std::vector<Vec2>& points, bool closed, double spacing) {
  std::vector<Vec2> p;
  for (const Vec2& q : points)
    if (p.empty() || (q - p.back()).norm() >= 0.1) p.push_back(q);
  if (closed && p.size() > 1 && (p.front() - p.back()).norm() < 0.1) p.pop_back();
  if (p.size() < 3) return p;
  // A closed line: a few of its points wrapped on either side, so that the seam is splined as
  // any other point is, and only its own segments sampled.
  const std::size_t n = p.size(), wrap = closed ? std::min<std::size_t>(5, n - 1) : 0;
  std::vector<Vec2> ext;
  for (std::size_t i = 0; i < n + 2 * wrap; ++i) ext.push_back(p[(i + n - wrap) % n]);
  std::vector<double> h(ext.size() - 1);
  for (std::size_t i = 0; i + 1 < ext.size(); ++i) h[i] = (ext[i + 1] - ext[i]).norm();
  const std::vector<Vec2> m = spline_moments(ext, h);
  std::vector<Vec2> out;
  const std::size_t last = closed ? wrap + n : ext.size() - 1;  // one past the last segment
  for (std::size_t i = wrap; i < last; ++i) {
    const Vec2 b = (ext[i + 1] - ext[i]) / h[i] - h[i] * (2.0 * m[i] + m[i + 1]) / 6.0;
    const int steps = std::max(1, static_cast<int>(std::ceil(h[i] / spacing)));
    for (int k = 0; k < steps; ++k) {  // evenly, so that no sample falls just short of the next
      const double u = h[i] * k / steps;
      out.push_back(ext[i] + u * b + 0.5 * u * u * m[i] +
                    u * u * u / (6.0 * h[i]) * (m[i + 1] - m[i]));
    }
  }
  if (!closed) out.push_back(p.back());
  return out;
}

namespace {

// The object's outline, its edges sampled every 0.5 m so that one lying across the path is met
// where it crosses it (a circle: 16 points on it).
std::vector<Vec2> outline_points(const Obstacle& o) {
  std::vector<Vec2> out;
  if (o.shape == Obstacle::Shape::circle) {
    for (int k = 0; k < 16; ++k) {
      const double a = k * M_PI / 8.0;
      out.push_back(o.center + o.radius * Vec2(std::cos(a), std::sin(a)));
    }
    return out;
  }
  const std::vector<Vec2> poly = o.outline();
  for (std::size_t i = 0; i < poly.size(); ++i) {
    const Vec2 a = poly[i], b = poly[(i + 1) % poly.size()];
    const int steps = std::max(1, static_cast<int>(std::ceil((b - a).norm() / 0.5)));
    for (int k = 0; k < steps; ++k) out.push_back(a + (b - a) * (static_cast<double>(k) / steps));
  }
  return out;
}

}  // namespace

Lead lead_on_path(const TrackedPath& path, const std::vector<ObservedObject>& objects,
                  double front_s, double half_width) {
  Lead lead;
  const double end = path.s.back();
  for (const ObservedObject& o : objects) {
    double nearest = INFINITY, heading = 0.0;
    for (const Vec2& q : outline_points(o.shape)) {
      const TrackedPath::Projection pr = path.project(q);
      if (pr.s <= front_s || pr.s >= end || std::abs(pr.e) > half_width) continue;
      if (pr.s < nearest) nearest = pr.s, heading = pr.heading;
    }
    if (!std::isfinite(nearest) || nearest - front_s >= lead.gap) continue;
    lead.gap = nearest - front_s;
    lead.speed = o.velocity.x() * std::cos(heading) + o.velocity.y() * std::sin(heading);
  }
  return lead;
}

}  // namespace tentacles
