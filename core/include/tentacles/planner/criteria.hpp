// The critics of §II-D: raw, unweighted scores, lower is better. The selector applies the weights.
#pragma once

#include <cmath>
#include <optional>
#include <vector>

#include "tentacles/geometry/clothoid.hpp"
#include "tentacles/geometry/reference_path.hpp"

namespace tentacles {

// 0 for a tentacle with no obstacle, else 2 − 2/(1 + e^(−c·d)), c = ln(3)/L_0.5, so that
// V(0) = 1, V(L_0.5) = 0.5, V(∞) → 0. (The paper prints c = ln(1/3)/L_0.5: a misprint,
// docs/PAPER_NOTES.md.)
double clearance_criterion(const std::optional<double>& obstacle_distance, double half_distance);

// clearance_criterion at the arc lengths j·step, computed once: where the first obstacle lies on
// a sample (the table engines' obstacle distances are j·step but at a tentacle's end) a cycle's
// clearance is a lookup, and elsewhere the function itself. Either way the same value.
class ClearanceTable {
 public:
  ClearanceTable(double half_distance, double step, double max_length);
  // Inline: the critics call it once a tentacle, and a hit on a sample is the common case.
  double operator()(const std::optional<double>& d) const {
    if (!d) return 0.0;
    const double j = std::nearbyint(*d * inv_step_);
    if (j >= 0.0 && j < static_cast<double>(values_.size()) && j * step_ == *d)
      return values_[static_cast<std::size_t>(j)];
    return clearance_criterion(d, half_distance_);
  }

 private:
  double half_distance_, step_, inv_step_;
  std::vector<double> values_;  // [j] = clearance_criterion(j·step)
};

// |σ| / (2κmax/Lc): 1 for the outermost clothoids, 0 for the one that keeps κ0. Arcs have σ = 0.
inline double curvature_criterion(double sharpness, double kappa_max, double collision_distance) {
  // A fan without curvature range (vh2008's straight set, κmax = 0) has no curvature change.
  if (!(kappa_max > 0.0)) return 0.0;
  return std::abs(sharpness) / (2.0 * kappa_max / collision_distance);
}

// V_dist = b + ca·α at the pose: b the distance to the nearest reference point, α the heading
// difference to that reference segment wrapped to [0, π]. Normalised over the fan by the selector.
double trajectory_distance(const Pose& pose, const ReferencePath& ref, double heading_weight,
                           ReferencePath::HeadingMemo* memo = nullptr);
// The same from the nearest point's distance b [m] and its segment's heading [rad].
double trajectory_value(double distance, double pose_heading, double segment_heading,
                        double heading_weight);

}  // namespace tentacles
