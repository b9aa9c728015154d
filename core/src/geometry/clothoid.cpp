#include "tentacles/geometry/clothoid.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <utility>

#include "tentacles/base/tolerances.hpp"

namespace tentacles {
namespace {

// 10-point Gauss-Legendre nodes and weights on [-1, 1].
constexpr std::array<double, 5> kNodes = {0.14887433898163122, 0.43339539412924721,
                                          0.67940956829902444, 0.86506336668898454,
                                          0.97390652851717174};
constexpr std::array<double, 5> kWeights = {0.29552422471475298, 0.26926671930999652,
                                            0.21908636251598201, 0.14945134915058036,
                                            0.066671344308688069};

// 5-point Gauss-Legendre, for short panels that turn by at most kShortPanelTurn.
constexpr std::array<double, 3> kNodes5 = {0.0, 0.53846931010568311, 0.90617984593866396};
constexpr std::array<double, 3> kWeights5 = {128.0 / 225.0, 0.47862867049936619,
                                             0.23692688505618942};
// A panel turning by at most this is integrated by 5 nodes and short series: with turn ≤ 1/16 rad
// over the panel, the quadrature error (∝ turn^10/10!) and the series' first omitted terms
// (1/16)^10/10! and (1/16)^11/11! stay below 1e-18 relative. The sampling step (0.25 m at
// κ ≤ 0.21 1/m) is always such a panel.
constexpr double kShortPanelTurn = 1.0 / 16.0;

inline void short_sincos(double phi, double& c, double& s) {
  const double p2 = phi * phi;
  c = 1.0 + p2 * (-1.0 / 2 + p2 * (1.0 / 24 + p2 * (-1.0 / 720 + p2 * (1.0 / 40320))));
  s = phi * (1.0 + p2 * (-1.0 / 6 + p2 * (1.0 / 120 + p2 * (-1.0 / 5040 + p2 * (1.0 / 362880)))));
}

// cos φ and sin φ by their Taylor series, for |φ| <= kPanelMaxTurn = 0.5: the first omitted
// terms, 0.5^18/18! and 0.5^19/19!, are below 1e-21, so the series is exact to double precision
// and a panel needs one sincos (of its start heading) instead of one per node.
inline void small_sincos(double phi, double& c, double& s) {
  const double p2 = phi * phi;
  c = 1.0 +
      p2 * (-1.0 / 2 +
            p2 * (1.0 / 24 +
                  p2 * (-1.0 / 720 +
                        p2 * (1.0 / 40320 + p2 * (-1.0 / 3628800 +
                                                  p2 * (1.0 / 479001600 +
                                                        p2 * (-1.0 / 87178291200.0 +
                                                              p2 * (1.0 / 20922789888000.0))))))));
  s = phi * (1.0 + p2 * (-1.0 / 6 +
                         p2 * (1.0 / 120 +
                               p2 * (-1.0 / 5040 +
                                     p2 * (1.0 / 362880 +
                                           p2 * (-1.0 / 39916800 +
                                                 p2 * (1.0 / 6227020800.0 +
                                                       p2 * (-1.0 / 1307674368000.0 +
                                                             p2 * (1.0 / 355687428096000.0)))))))));
}

// ∫_0^h (cos, sin)(θ0 + κ0 t + σ t²/2) dt, in panels that each turn by at most kPanelMaxTurn.
// Each panel rotates by its start heading: cos(θp + φ) = cos θp cos φ − sin θp sin φ, with φ the
// (small) turn inside the panel.
void integrate(double theta0, double kappa0, double sigma, double h, double& dx, double& dy) {
  dx = 0.0;
  dy = 0.0;
  if (h == 0.0) return;
  const double turn_bound = std::abs(kappa0) * std::abs(h) + 0.5 * std::abs(sigma) * h * h;
  if (turn_bound <= kShortPanelTurn) {
    const double half = 0.5 * h;
    double cp, sp;
    ::sincos(theta0, &sp, &cp);
    double c, s;
    short_sincos(kappa0 * half + 0.5 * sigma * half * half, c, s);
    double cx = kWeights5[0] * c, cy = kWeights5[0] * s;
    for (std::size_t k = 1; k < kNodes5.size(); ++k) {
      const double t1 = half - half * kNodes5[k], t2 = half + half * kNodes5[k];
      short_sincos(kappa0 * t1 + 0.5 * sigma * t1 * t1, c, s);
      cx += kWeights5[k] * c;
      cy += kWeights5[k] * s;
      short_sincos(kappa0 * t2 + 0.5 * sigma * t2 * t2, c, s);
      cx += kWeights5[k] * c;
      cy += kWeights5[k] * s;
    }
    dx = (cp * cx - sp * cy) * half;
    dy = (sp * cx + cp * cy) * half;
    return;
  }
  const int panels = std::max(1, static_cast<int>(std::ceil(turn_bound / kPanelMaxTurn)));
  const double width = h / panels;
  for (int p = 0; p < panels; ++p) {
    const double start = p * width;
    const double half = 0.5 * width;
    // Heading and curvature at the panel start; the turn inside is κp τ + σ τ²/2, τ in [0, width].
    const double thp = theta0 + kappa0 * start + 0.5 * sigma * start * start;
    const double kp = kappa0 + sigma * start;
    double cp, sp;
    ::sincos(thp, &sp, &cp);
    double cx = 0.0, cy = 0.0;
    for (std::size_t k = 0; k < kNodes.size(); ++k) {
      for (const double tau : {half - half * kNodes[k], half + half * kNodes[k]}) {
        double c, s;
        small_sincos(kp * tau + 0.5 * sigma * tau * tau, c, s);
        cx += kWeights[k] * c;
        cy += kWeights[k] * s;
      }
    }
    dx += (cp * cx - sp * cy) * half;
    dy += (sp * cx + cp * cy) * half;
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

namespace {

// The segment that holds arc length s of a non-empty path (s clamped to it), and s within it.
std::pair<const Clothoid*, double> locate(const ClothoidPath& path, double s) {
  s = std::clamp(s, 0.0, path.length());
  for (std::size_t i = 0; i + 1 < path.segments.size(); ++i) {
    if (s <= path.segments[i].length) return {&path.segments[i], s};
    s -= path.segments[i].length;
  }
  return {&path.segments.back(), std::min(s, path.segments.back().length)};
}

}  // namespace

Pose ClothoidPath::eval(double s) const {
  if (segments.empty()) return {};
  const auto [seg, local] = locate(*this, s);
  return seg->eval(local);
}

double ClothoidPath::kappa(double s) const {
  if (segments.empty()) return 0.0;
  const auto [seg, local] = locate(*this, s);
  return seg->kappa(local);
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
    cur = {p.x, p.y, p.theta, p.kappa, cur.sigma, cur.length - (s - cur_start)};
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
