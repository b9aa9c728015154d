#include "tentacles/planner/criteria.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace tentacles {

double clearance_criterion(const std::optional<double>& d, double half_distance) {
  if (!d) return 0.0;
  const double c = std::log(3.0) / half_distance;
  return 2.0 - 2.0 / (1.0 + std::exp(-c * *d));
}

ClearanceTable::ClearanceTable(double half_distance, double step, double max_length)
    : half_distance_(half_distance), step_(step), inv_step_(1.0 / step) {
  // Longer tentacles than the table (at most 2^16 samples) fall back to the function.
  const double samples = std::clamp(std::ceil(max_length / step), 0.0, 65535.0);
  const auto n = static_cast<std::size_t>(samples) + 1;
  values_.resize(n);
  for (std::size_t j = 0; j < n; ++j)
    values_[j] = clearance_criterion(static_cast<double>(j) * step, half_distance);
}

double trajectory_distance(const Pose& pose, const ReferencePath& ref, double heading_weight,
                           ReferencePath::HeadingMemo* memo) {
  const ReferencePath::Nearest n = ref.nearest({pose.x, pose.y}, memo);
  return trajectory_value(n.distance, pose.theta, n.heading, heading_weight);
}

double trajectory_value(double distance, double pose_heading, double segment_heading,
                        double heading_weight) {
  // The heading difference wrapped to [−π, π] by whole turns: no trigonometry per tentacle.
  double diff = pose_heading - segment_heading;
  while (diff > std::numbers::pi) diff -= 2.0 * std::numbers::pi;
  while (diff < -std::numbers::pi) diff += 2.0 * std::numbers::pi;
  const double alpha = std::abs(diff);  // [0, π]
  return distance + heading_weight * alpha;
}

}  // namespace tentacles
