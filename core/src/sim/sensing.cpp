#include "tentacles/sim/sensing.hpp"

#include <algorithm>
#include <cmath>

#include "tentacles/base/error.hpp"

namespace tentacles {

const FieldTable<SensorParams>& sensor_fields() {
  using P = SensorParams;
  using R = Rule;
  static const FieldTable<P> t = [] {
    FieldTable<P> t{
        "sensor",
        {field("mode", &P::mode, "", "the ego grid's source"),
         field("grid_size", &P::grid_size, "", "cells per side of the ego grid",
               R::range(16, 4096)),
         field("resolution", &P::resolution, "m", "ego grid cell size", R::positive())}};
    for (auto& f : nested(&P::lidar, lidar_fields())) t.fields.push_back(std::move(f));
    return t;
  }();
  return t;
}

void validate(const SensorParams& p) {
  check_fields(sensor_fields(), p);
  validate(p.lidar);
}

bool gates_moving(const PredictionParams& p, const SensorParams& s) {
  return p.enabled && p.gate == PredictionGate::reach && s.mode == SensorMode::map;
}

GridSpec ego_grid(const SensorParams& p) {
  return GridSpec::ego_centred(p.grid_size, p.grid_size, p.resolution);
}

Sensor::Sensor(const World& world, const SensorParams& params, const std::string& source)
    : params_(params), spec_(ego_grid(params)), grid_(spec_, Cell::unknown) {
  if (params.mode == SensorMode::lidar && (!world.lanes.empty() || world.map))
    throw InputError(source +
                     ": sensor.mode \"lidar\" needs a road given by its centerline; lanelet and "
                     "occupancy maps run with sensor.mode \"map\"");
  if (params.mode == SensorMode::map)
    raster_ = std::make_unique<MapRaster>(world);
  else {
    now_ = world;
    cells_ = std::make_unique<LidarCells>(spec_, params.lidar, CellBox::all(spec_));
  }
}

void Sensor::begin(const World& world, double t, const Pose2& pose, std::uint64_t seed,
                   bool skip_moving) {
  now_.obstacles.clear();  // the obstacles present at t; the static world is not copied again
  seen_.assign(world.obstacles.size(), 0);
  std::vector<std::size_t> index;  // of now_'s obstacles in the world
  for (std::size_t i = 0; i < world.obstacles.size(); ++i) {
    const Obstacle& o = world.obstacles[i];
    if (!o.present_at(t)) continue;
    seen_[i] = raster_ != nullptr;  // the map sensor reports every object present
    if (skip_moving && o.moving()) continue;
    now_.obstacles.push_back(o.snapshot(t));
    index.push_back(i);
  }
  pose_ = pose;
  if (raster_) return;
  std::vector<char> hit;
  ranges_ = scan_ranges(now_, pose, params_.lidar, seed, &hit);
  for (std::size_t k = 0; k < index.size(); ++k) seen_[index[k]] = hit[k];
}

OccupancyGrid& Sensor::sense(const CellBox& region) {
  const Pose2& pose = pose_;
  const CellBox next = region.clipped(spec_);
  if (!raster_) {
    grid_ = lidar_grid(ranges_, *cells_, spec_, params_.lidar, region);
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

std::vector<ObservedObject> observe_objects(const World& world, double t,
                                            const std::vector<char>* seen) {
  std::vector<ObservedObject> out;
  for (std::size_t i = 0; i < world.obstacles.size(); ++i) {
    const Obstacle& o = world.obstacles[i];
    if (!o.present_at(t) || (seen && !(*seen)[i])) continue;
    // The present only: no recording, past or future.
    out.push_back({o.snapshot(t), current_velocity(o, t), o.moving()});
  }
  return out;
}

std::vector<Obstacle> recorded_future(const World& world, double t, const PredictionParams& p) {
  std::vector<Obstacle> out;
  for (const Obstacle& o : world.obstacles) {
    if (!o.moving()) continue;
    for (double tau = p.step; tau <= p.horizon + 1e-9; tau += p.step)
      if (o.present_at(t + tau)) out.push_back(o.at(t + tau));
  }
  return out;
}

void add_predicted_obstacles(OccupancyGrid& grid, const World& world, double t, const Pose2& pose,
                             const CellBox& region, const PredictionParams& p,
                             const EgoReach& reach, const LanePredictor* lanes) {
  if (!p.enabled) return;
  Observation obs;
  obs.t = t;
  obs.objects = observe_objects(world, t);
  if (p.model == PredictionModel::recorded) obs.oracle_future = recorded_future(world, t, p);
  static const LanePredictor none;
  add_predicted_obstacles(grid, obs, pose, region, p, reach, lanes ? *lanes : none);
}

double closing_from_behind(const World& world, double t, const Pose2& pose, double v,
                           double range) {
  return closing_from_behind(observe_objects(world, t), pose, v, range);
}

}  // namespace tentacles
