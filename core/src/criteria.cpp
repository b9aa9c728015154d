#include "tentacles/criteria.hpp"

#include <cmath>
#include <numbers>

namespace tentacles {

double clearance_criterion(const std::optional<double>& d, double half_distance) {
  if (!d) return 0.0;
  const double c = std::log(3.0) / half_distance;
  return 2.0 - 2.0 / (1.0 + std::exp(-c * *d));
}

double curvature_criterion(double sharpness, double kappa_max, double collision_distance) {
  // A fan without curvature range (vh2008's straight set, κmax = 0) has no curvature change.
  if (!(kappa_max > 0.0)) return 0.0;
  return std::abs(sharpness) / (2.0 * kappa_max / collision_distance);
}

double trajectory_distance(const Pose& pose, const ReferencePath& ref, double heading_weight,
                           ReferencePath::HeadingMemo* memo) {
  const ReferencePath::Nearest n = ref.nearest({pose.x, pose.y}, memo);
  // The heading difference wrapped to [−π, π] by whole turns: no trigonometry per tentacle.
  double diff = pose.theta - n.heading;
  while (diff > std::numbers::pi) diff -= 2.0 * std::numbers::pi;
  while (diff < -std::numbers::pi) diff += 2.0 * std::numbers::pi;
  const double alpha = std::abs(diff);  // [0, π]
  return n.distance + heading_weight * alpha;
}

}  // namespace tentacles
