#include "tentacles/select.hpp"

#include <algorithm>
#include <cmath>

#include "tentacles/criteria.hpp"
#include "tentacles/error.hpp"
#include "tentacles/tolerances.hpp"

namespace tentacles {

const FieldTable<PlannerParams>& planner_fields() {
  using P = PlannerParams;
  using R = Rule;
  static const FieldTable<P> t{
      "planner",
      {field("a0", &P::a0, "", "weight of the clearance criterion", R::non_negative()),
       field("a1", &P::a1, "", "weight of the curvature criterion", R::non_negative()),
       field("a2", &P::a2, "", "weight of the trajectory criterion", R::non_negative()),
       field("clearance_half_distance", &P::clearance_half_distance, "m", "L_0.5", R::positive()),
       field("heading_weight", &P::heading_weight, "m/rad", "ca", R::non_negative()),
       field("sample_step", &P::sample_step, "m", "classification sample spacing, >= 0.01",
             R::range(0.01, 1e9)),
       field("fallback_margin", &P::fallback_margin, "m", "stop this far before an obstacle",
             R::non_negative()),
       field("fallback_decel_max", &P::fallback_decel_max, "m/s^2", "fallback braking cap",
             R::positive())}};
  return t;
}

void validate(const PlannerParams& p) {
  check_fields(planner_fields(), p);
}

namespace {

// a is preferred to b: lower score, then smaller |σ|, then lower index.
bool better(double score_a, const TentacleRecord& a, double score_b, const TentacleRecord& b) {
  if (std::abs(score_a - score_b) > kScoreTieEps) return score_a < score_b;
  const double sa = std::abs(a.sharpness), sb = std::abs(b.sharpness);
  if (std::abs(sa - sb) > kSharpnessTieEps) return sa < sb;
  return a.index < b.index;
}

}  // namespace

std::vector<Pose> criterion_poses(const Fan& fan) {
  std::vector<Pose> out;
  out.reserve(fan.tentacles.size());
  for (const Tentacle& t : fan.tentacles)
    out.push_back(t.path.eval(std::min(fan.collision_distance, t.length)));
  return out;
}

std::vector<TentacleRecord> score(const Fan& fan, const std::vector<Classification>& classes,
                                  const std::vector<Pose>& poses, const ReferencePath& reference,
                                  const PlannerParams& p) {
  const std::size_t n = fan.tentacles.size();
  std::vector<TentacleRecord> records(n);
  const double lc = fan.collision_distance;
  ReferencePath::HeadingMemo memo;
  for (std::size_t i = 0; i < n; ++i) {
    const Tentacle& t = fan.tentacles[i];
    TentacleRecord& r = records[i];
    r.index = t.index;
    r.sharpness = t.sharpness;
    r.navigable = classes[i].navigable;
    r.obstacle_distance = classes[i].obstacle_distance;
    r.leaves_grid = classes[i].leaves_grid;
    r.clearance = clearance_criterion(r.obstacle_distance, p.clearance_half_distance);
    r.curvature = curvature_criterion(t.sharpness, fan.kappa_max, lc);
    r.trajectory_distance = trajectory_distance(poses[i], reference, p.heading_weight, &memo);
  }
  // Min–max normalisation over every tentacle of the fan.
  const auto [lo, hi] = std::minmax_element(
      records.begin(), records.end(),
      [](const auto& a, const auto& b) { return a.trajectory_distance < b.trajectory_distance; });
  const double vmin = lo->trajectory_distance, vmax = hi->trajectory_distance;
  for (TentacleRecord& r : records) {
    r.trajectory = vmax > vmin ? (r.trajectory_distance - vmin) / (vmax - vmin) : 0.0;
    r.weighted_clearance = p.a0 * r.clearance;
    r.weighted_curvature = p.a1 * r.curvature;
    r.weighted_trajectory = p.a2 * r.trajectory;
    r.combined = r.weighted_clearance + r.weighted_curvature + r.weighted_trajectory;
  }
  return records;
}

Decision select(std::vector<TentacleRecord> records, double speed, const PlannerParams& p) {
  Decision d;
  d.records = std::move(records);
  for (const TentacleRecord& r : d.records) {
    if (!r.navigable) continue;
    if (d.selected < 0 ||
        better(r.combined, r, d.records[d.selected].combined, d.records[d.selected]))
      d.selected = r.index;
  }
  if (d.selected >= 0) return d;

  // Fallback: the tentacle whose first obstacle is farthest (ties as above, on −distance).
  d.fallback = true;
  for (const TentacleRecord& r : d.records) {
    const double score = -r.obstacle_distance.value_or(INFINITY);
    if (d.selected < 0 ||
        better(score, r, -d.records[d.selected].obstacle_distance.value_or(INFINITY),
               d.records[d.selected]))
      d.selected = r.index;
  }
  const double stop = *d.records[d.selected].obstacle_distance - p.fallback_margin;
  const double v = speed;
  double decel = v > 0.0 ? (stop > 0.0 ? v * v / (2.0 * stop) : INFINITY) : 0.0;
  if (decel > p.fallback_decel_max) {
    decel = p.fallback_decel_max;
    d.deceleration_capped = true;
  }
  d.deceleration = decel;
  return d;
}

Decision score_and_select(const Fan& fan, const std::vector<Classification>& classes,
                          const std::vector<Pose>& poses, const ReferencePath& reference,
                          const PlannerParams& p) {
  return select(score(fan, classes, poses, reference, p), fan.speed, p);
}

}  // namespace tentacles
