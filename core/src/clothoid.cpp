#include "tentacles/clothoid.hpp"

#include <algorithm>
#include <array>
#include <cmath>

#include "tentacles/tolerances.hpp"

namespace tentacles {
namespace {

// 10-point Gauss-Legendre nodes and weights on [-1, 1].
constexpr std::array<double, 5> kNodes = {0.14887433898163122, 0.43339539412924721,
                                          0.67940956829902444, 0.86506336668898454,
                                          0.97390652851717174};
constexpr std::array<double, 5> kWeights = {0.29552422471475298, 0.26926671930999652,
                                            0.21908636251598201, 0.14945134915058036,
                                            0.066671344308688069};

// ∫_0^h (cos, sin)(θ0 + κ0 t + σ t²/2) dt, in panels that each turn by at most kPanelMaxTurn.
void integrate(double theta0, double kappa0, double sigma, double h, double& dx, double& dy) {
  dx = 0.0;
  dy = 0.0;
  if (h == 0.0) return;
  const double turn_bound = std::abs(kappa0) * std::abs(h) + 0.5 * std::abs(sigma) * h * h;
  const int panels = std::max(1, static_cast<int>(std::ceil(turn_bound / kPanelMaxTurn)));
  const double width = h / panels;
  for (int p = 0; p < panels; ++p) {
    const double mid = (p + 0.5) * width;
    const double half = 0.5 * width;
    double px = 0.0, py = 0.0;
    for (std::size_t k = 0; k < kNodes.size(); ++k) {
      for (const double t : {mid - half * kNodes[k], mid + half * kNodes[k]}) {
        const double th = theta0 + kappa0 * t + 0.5 * sigma * t * t;
        px += kWeights[k] * std::cos(th);
        py += kWeights[k] * std::sin(th);
      }
    }
    dx += px * half;
    dy += py * half;
  }
}

}  // namespace

Pose Clothoid::eval(double s) const {
  double dx = 0.0, dy = 0.0;
  integrate(theta0, kappa0, sigma, s, dx, dy);
  return {x0 + dx, y0 + dy, theta(s), kappa(s)};
}

Clothoid Clothoid::from(double s) const {
  const Pose p = eval(s);
  return {p.x, p.y, p.theta, p.kappa, sigma, length - s};
}

double ClothoidPath::length() const {
  double total = 0.0;
  for (const auto& seg : segments) total += seg.length;
  return total;
}

Pose ClothoidPath::eval(double s) const {
  if (segments.empty()) return {};
  s = std::clamp(s, 0.0, length());
  for (std::size_t i = 0; i + 1 < segments.size(); ++i) {
    if (s <= segments[i].length) return segments[i].eval(s);
    s -= segments[i].length;
  }
  return segments.back().eval(std::min(s, segments.back().length));
}

ClothoidPath saturated_clothoid(double kappa0, double sigma, double length, double kappa_limit) {
  ClothoidPath path;
  const Clothoid first{0.0, 0.0, 0.0, kappa0, sigma, length};
  // Arc length at which κ0 + σ s reaches the limit on the side σ drives it to.
  double s_sat = length;
  if (sigma != 0.0) {
    const double target = sigma > 0.0 ? kappa_limit : -kappa_limit;
    s_sat = std::clamp((target - kappa0) / sigma, 0.0, length);
  }
  if (s_sat >= length) {
    path.segments.push_back(first);
    return path;
  }
  if (s_sat > 0.0) path.segments.push_back({0.0, 0.0, 0.0, kappa0, sigma, s_sat});
  const Pose p = first.eval(s_sat);
  const double kappa_arc = sigma > 0.0 ? kappa_limit : -kappa_limit;
  path.segments.push_back({p.x, p.y, p.theta, kappa_arc, 0.0, length - s_sat});
  return path;
}

SampledPath sample(const ClothoidPath& path, double step) {
  SampledPath out;
  const double total = path.length();
  const auto count = static_cast<std::size_t>(std::floor(total / step + kArcLengthEps)) + 1;
  const bool end_on_grid = std::abs(static_cast<double>(count - 1) * step - total) <= kArcLengthEps;
  const std::size_t n = end_on_grid ? count : count + 1;
  for (auto* v : {&out.s, &out.x, &out.y, &out.theta, &out.kappa}) v->reserve(n);

  // Walk the segments, restarting the current clothoid at every sample so that each quadrature
  // covers one step only.
  std::size_t seg_index = 0;
  double seg_start = 0.0;  // arc length at the start of the current segment
  Clothoid cur = path.segments.empty() ? Clothoid{} : path.segments[0];
  double cur_start = 0.0;  // arc length at cur's start
  for (std::size_t k = 0; k < n; ++k) {
    const double s = (k + 1 == n) ? total : static_cast<double>(k) * step;
    while (seg_index + 1 < path.segments.size() &&
           s > seg_start + path.segments[seg_index].length) {
      seg_start += path.segments[seg_index].length;
      ++seg_index;
      cur = path.segments[seg_index];
      cur_start = seg_start;
    }
    const Pose p = cur.eval(s - cur_start);
    cur = cur.from(s - cur_start);
    cur_start = s;
    out.s.push_back(s);
    out.x.push_back(p.x);
    out.y.push_back(p.y);
    out.theta.push_back(p.theta);
    out.kappa.push_back(p.kappa);
  }
  return out;
}

}  // namespace tentacles
