#include "tentacles/sensing.hpp"

#include <algorithm>
#include <cmath>

#include "tentacles/error.hpp"
#include "tentacles/lane_prediction.hpp"

namespace tentacles {

const FieldTable<SensorParams>& sensor_fields() {
  using P = SensorParams;
  using R = Rule;
  static const FieldTable<P> t = [] {
    FieldTable<P> t{
        "sensor",
        {field("mode", &P::mode, "", "map | lidar", R::one_of({"map", "lidar"})),
         field("grid_size", &P::grid_size, "", "cells per side of the ego grid",
               R::range(16, 4096)),
         field("resolution", &P::resolution, "m", "ego grid cell size", R::positive())}};
    for (auto& f : nested(&P::lidar, lidar_fields())) t.fields.push_back(std::move(f));
    return t;
  }();
  return t;
}

const FieldTable<PredictionParams>& prediction_fields() {
  using P = PredictionParams;
  using R = Rule;
  static const FieldTable<P> t{
      "prediction",
      {field("enabled", &P::enabled, "", "project moving obstacles' predicted positions"),
       field("horizon", &P::horizon, "s", "", R::positive()),
       field("step", &P::step, "s", "", R::positive()),
       field("model", &P::model, "", "constant_velocity | lane_following | recorded",
             R::one_of({"constant_velocity", "lane_following", "recorded"})),
       field("gate", &P::gate, "", "none | reach: draw a shape only where the car could be",
             R::one_of({"none", "reach"})),
       field("reach_margin", &P::reach_margin, "m", "added to the car's reach",
             R::non_negative())}};
  return t;
}

void validate(const SensorParams& p) {
  check_fields(sensor_fields(), p);
  validate(p.lidar);
}

void validate(const PredictionParams& p) {
  check_fields(prediction_fields(), p);
  if (p.gate == "reach" && p.model == "recorded")
    throw InputError(
        "prediction.gate = \"reach\" needs prediction.model = \"constant_velocity\" or "
        "\"lane_following\"");
}

bool gates_moving(const PredictionParams& p, const SensorParams& s) {
  return p.enabled && p.gate == "reach" && s.mode == "map";
}

GridSpec ego_grid(const SensorParams& p) {
  return GridSpec::ego_centred(p.grid_size, p.grid_size, p.resolution);
}

Sensor::Sensor(const World& world, const SensorParams& params, const std::string& source)
    : params_(params), spec_(ego_grid(params)), grid_(spec_, Cell::unknown) {
  if (params.mode == "lidar" && (!world.lanes.empty() || world.map))
    throw InputError(source +
                     ": sensor.mode \"lidar\" needs a road given by its centerline; lanelet and "
                     "occupancy maps run with sensor.mode \"map\"");
  if (params.mode == "map")
    raster_ = std::make_unique<MapRaster>(world);
  else {
    now_ = world;
    cells_ = std::make_unique<LidarCells>(spec_, params.lidar, CellBox::all(spec_));
  }
}

OccupancyGrid& Sensor::sense(const World& world, double t, const Pose2& pose, const CellBox& region,
                             std::uint64_t seed, bool skip_moving) {
  now_.obstacles.clear();  // the obstacles present at t; the static world is not copied again
  for (const Obstacle& o : world.obstacles)
    if (o.present_at(t) && !(skip_moving && o.moving())) now_.obstacles.push_back(o.at(t));
  const CellBox next = region.clipped(spec_);
  if (!raster_) {
    grid_ = simulate_lidar(now_, pose, *cells_, spec_, params_.lidar, seed, region);
  } else {
    // The last call's cells go back to unknown, but for those this call fills anyway.
    for (int iy = filled_.iy0; iy <= filled_.iy1; ++iy) {
      auto clear = [&](int ix0, int ix1) {
        if (ix0 <= ix1) std::fill_n(&grid_.at(ix0, iy), ix1 - ix0 + 1, Cell::unknown);
      };
      if (next.empty() || iy < next.iy0 || iy > next.iy1) {
        clear(filled_.ix0, filled_.ix1);
        continue;
      }
      clear(filled_.ix0, std::min(filled_.ix1, next.ix0 - 1));
      clear(std::max(filled_.ix0, next.ix1 + 1), filled_.ix1);
    }
    raster_->fill(grid_, pose, region, now_.obstacles);
  }
  filled_ = next;
  return grid_;
}

Vec2 current_velocity(const Obstacle& o, double t) {
  if (o.waypoints.empty()) return o.velocity;
  const double h = std::min(kVelocityWindow, t - o.waypoints.front()[0]);
  if (h <= 0.0) return o.velocity;  // no past yet: the first state's velocity, if recorded
  return (o.at(t).center - o.at(t - h).center) / h;
}

double closing_from_behind(const World& world, double t, const Pose2& pose, double v,
                           double range) {
  const Vec2 heading(std::cos(pose.psi), std::sin(pose.psi));
  double fastest = 0.0;
  for (const Obstacle& o : world.obstacles) {
    if (!o.moving() || !o.present_at(t)) continue;
    const Vec2 q = pose.to_local(o.at(t).center);
    if (q.x() > 0.0 || q.x() < -range || std::abs(q.y()) > kLaneHalfWidth) continue;
    const double along = current_velocity(o, t).dot(heading);
    if (along > v) fastest = std::max(fastest, along);
  }
  return fastest;
}

namespace {

// Where the recording puts the obstacle at t + τ (an oracle).
void add_recorded(OccupancyGrid& grid, const Obstacle& o, double t, const Pose2& pose,
                  const CellBox& region, const PredictionParams& p) {
  for (double tau = p.step; tau <= p.horizon + 1e-9; tau += p.step)
    if (o.present_at(t + tau)) add_obstacle(grid, o.at(t + tau), pose, region);
}

// The obstacle as it is at t, moved along its current velocity. Traffic behind the car is not
// projected: its motion is the follower's to mind, and projected forward it would cover the car.
// With the "reach" gate the present shape (τ = 0) is drawn here too, and every shape only if
// the car could reach it by then.
void add_constant_velocity(OccupancyGrid& grid, const Obstacle& o, double t, const Pose2& pose,
                           const CellBox& region, const PredictionParams& p, const EgoReach& reach,
                           const LanePredictor* lanes) {
  if (!o.present_at(t)) return;
  Obstacle now = o.at(t);
  const bool gated = p.gate == "reach";
  const Vec2 car(pose.x, pose.y);
  if (pose.to_local(now.center).x() < 0.0) {
    if (gated && now.distance(car) <= reach.at(0.0)) add_obstacle(grid, now, pose, region);
    return;
  }
  const Vec2 v = current_velocity(o, t);
  now.waypoints.clear();
  now.velocity = {0, 0};
  LaneTrack lane;
  if (p.model == "lane_following" && lanes)
    lane = lanes->track(now.center, v, v.norm() * p.horizon);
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

void add_predicted_obstacles(OccupancyGrid& grid, const World& world, double t, const Pose2& pose,
                             const CellBox& region, const PredictionParams& p,
                             const EgoReach& reach, const LanePredictor* lanes) {
  if (!p.enabled) return;
  for (const Obstacle& o : world.obstacles) {
    if (!o.moving()) continue;
    if (p.model == "recorded")
      add_recorded(grid, o, t, pose, region, p);
    else
      add_constant_velocity(grid, o, t, pose, region, p, reach, lanes);
  }
}

}  // namespace tentacles
