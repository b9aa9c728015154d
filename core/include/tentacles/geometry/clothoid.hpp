// The clothoid value type: heading θ(s) = θ0 + κ0 s + σ s²/2, position by accurate quadrature.
#pragma once

#include <vector>

namespace tentacles {

struct Pose {
  double x{0.0};      // [m]
  double y{0.0};      // [m]
  double theta{0.0};  // [rad], counter-clockwise from +x
  double kappa{0.0};  // [1/m]
};

// A clothoid segment (G2lib's ClothoidData). σ = 0 is a circle, κ0 = σ = 0 a straight line; both
// limits go through the same quadrature, so there is no cancellation near them.
struct Clothoid {
  double x0{0.0}, y0{0.0};
  double theta0{0.0};  // [rad]
  double kappa0{0.0};  // [1/m]
  double sigma{0.0};   // dκ/ds [1/m²]
  double length{0.0};  // [m]

  double theta(double s) const { return theta0 + kappa0 * s + 0.5 * sigma * s * s; }
  double kappa(double s) const { return kappa0 + sigma * s; }
  // Pose at arc length s (s may exceed length: the curve is extended analytically).
  Pose eval(double s) const;
  // The same curve, restarted at arc length s (its start pose is eval(s)).
  Clothoid from(double s) const;
};

// A curve made of clothoid segments joined with G2 continuity: the saturated tentacle is a
// clothoid followed by an arc.
struct ClothoidPath {
  std::vector<Clothoid> segments;

  double length() const;
  Pose eval(double s) const;     // s is clamped to [0, length()]
  double kappa(double s) const;  // eval(s).kappa, without the position's quadrature
};

// The tentacle of the paper with curvature κ(s) = clamp(κ0 + σ s, −κlim, κlim), starting at the
// origin with heading 0: a clothoid until the limit is reached, then an arc.
ClothoidPath saturated_clothoid(double kappa0, double sigma, double length, double kappa_limit);

// Samples every `step` m from s = 0, the last sample exactly at the end, in arrays
// (structure of arrays, the form the classifier and critics consume).
struct SampledPath {
  std::vector<double> s, x, y, theta, kappa;
  std::size_t size() const { return s.size(); }
};
SampledPath sample(const ClothoidPath& path, double step);

}  // namespace tentacles
