// The critics of §II-D: raw, unweighted scores, lower is better. The selector applies the weights.
#pragma once

#include <optional>

#include "tentacles/clothoid.hpp"
#include "tentacles/reference_path.hpp"

namespace tentacles {

// 0 for a tentacle with no obstacle, else 2 − 2/(1 + e^(−c·d)), c = ln(3)/L_0.5, so that
// V(0) = 1, V(L_0.5) = 0.5, V(∞) → 0. (The paper prints c = ln(1/3)/L_0.5: a misprint, NOTES.md.)
double clearance_criterion(const std::optional<double>& obstacle_distance, double half_distance);

// |σ| / (2κmax/Lc): 1 for the outermost clothoids, 0 for the one that keeps κ0. Arcs have σ = 0.
double curvature_criterion(double sharpness, double kappa_max, double collision_distance);

// V_dist = b + ca·α at the pose: b the distance to the nearest reference point, α the heading
// difference to that reference segment wrapped to [0, π]. Normalised over the fan by the selector.
double trajectory_distance(const Pose& pose, const ReferencePath& ref, double heading_weight,
                           ReferencePath::HeadingMemo* memo = nullptr);

}  // namespace tentacles
