#include "tentacles/agent/prediction.hpp"

#include <cmath>

#include "tentacles/base/error.hpp"

namespace tentacles {

const FieldTable<PredictionParams>& prediction_fields() {
  using P = PredictionParams;
  using R = Rule;
  static const FieldTable<P> t{
      "prediction",
      {field("enabled", &P::enabled, "", "project moving obstacles' predicted positions"),
       field("horizon", &P::horizon, "s", "", R::positive()),
       field("step", &P::step, "s", "", R::positive()),
       field("model", &P::model, "", "the prediction model"),
       field("gate", &P::gate, "", "reach: draw a shape only where the car could be"),
       field("reach_margin", &P::reach_margin, "m", "added to the car's reach",
             R::non_negative())}};
  return t;
}

void validate(const PredictionParams& p) {
  check_fields(prediction_fields(), p);
  if (p.gate == PredictionGate::reach && p.model == PredictionModel::recorded)
    throw InputError(
        "prediction.gate = \"reach\" needs prediction.model = \"constant_velocity\" or "
        "\"lane_following\"");
}

double closing_from_behind(const std::vector<ObservedObject>& objects, const Pose2& pose, double v,
                           double range) {
  const Vec2 heading(std::cos(pose.psi), std::sin(pose.psi));
  double fastest = 0.0;
  for (const ObservedObject& o : objects) {
    if (!o.moving) continue;
    const Vec2 q = pose.to_local(o.shape.center);
    if (q.x() > 0.0 || q.x() < -range || std::abs(q.y()) > kLaneHalfWidth) continue;
    const double along = o.velocity.dot(heading);
    if (along > v) fastest = std::max(fastest, along);
  }
  return fastest;
}

namespace {

// The object as it is now, moved along its velocity. Traffic behind the car is not projected:
// its motion is the follower's to mind, and projected forward it would cover the car. With the
// "reach" gate the present shape (τ = 0) is drawn here too, and every shape only if the car could
// reach it by then.
void add_constant_velocity(OccupancyGrid& grid, const ObservedObject& o, const Pose2& pose,
                           const CellBox& region, const PredictionParams& p, const EgoReach& reach,
                           const LanePredictor& lanes) {
  const Obstacle& now = o.shape;
  const bool gated = p.gate == PredictionGate::reach;
  const Vec2 car(pose.x, pose.y);
  if (pose.to_local(now.center).x() < 0.0) {
    if (gated && now.distance(car) <= reach.at(0.0)) add_obstacle(grid, now, pose, region);
    return;
  }
  const Vec2 v = o.velocity;
  LaneTrack lane;
  if (p.model == PredictionModel::lane_following)
    lane = lanes.track(now.center, v, v.norm() * p.horizon);
  for (double tau = gated ? 0.0 : p.step; tau <= p.horizon + 1e-9; tau += p.step) {
    std::vector<Obstacle> ahead = lane.at(now, tau);
    if (lane.branches.empty()) {  // straight on
      ahead.assign(1, now);
      ahead[0].center += v * tau;
      for (Vec2& q : ahead[0].points) q += v * tau;
    }
    for (const Obstacle& a : ahead)
      if (!gated || a.distance(car) <= reach.at(tau)) add_obstacle(grid, a, pose, region);
  }
}

}  // namespace

void add_predicted_obstacles(OccupancyGrid& grid, const Observation& obs, const Pose2& pose,
                             const CellBox& region, const PredictionParams& p,
                             const EgoReach& reach, const LanePredictor& lanes) {
  if (!p.enabled) return;
  if (p.model == PredictionModel::recorded) {
    for (const Obstacle& o : obs.oracle_future) add_obstacle(grid, o, pose, region);
    return;
  }
  for (const ObservedObject& o : obs.objects)
    if (o.moving) add_constant_velocity(grid, o, pose, region, p, reach, lanes);
}

}  // namespace tentacles
