// Stage 1 of the loop (simulation.hpp): the ego grid at plan time, rasterised from the world
// ("map") or scanned by the simulated LIDAR ("lidar"), filled only inside the cells the planner
// will read, with moving obstacles' predicted positions added where asked.
#pragma once

#include <cstdint>
#include <memory>
#include <string>

#include "tentacles/grid.hpp"
#include "tentacles/lidar.hpp"
#include "tentacles/rasterize.hpp"
#include "tentacles/world.hpp"

namespace tentacles {

class LanePredictor;  // lane_prediction.hpp

struct SensorParams {
  std::string mode{"map"};  // "map": rasterised from the world; "lidar": the simulated scanner
  LidarParams lidar;
  int grid_size{800};       // cells per side of the ego grid
  double resolution{0.25};  // [m]
};

const FieldTable<SensorParams>& sensor_fields();  // field_table.hpp; with the LIDAR's fields
void validate(const SensorParams& p);
// The ego grid the sensor fills: grid_size² cells of `resolution`, centred on the vehicle.
GridSpec ego_grid(const SensorParams& p);

struct PredictionParams {
  bool enabled{false};  // project moving obstacles' predicted positions into the grid
  double horizon{3.0};  // [s]
  double step{0.5};     // [s]
  // "constant_velocity": from each obstacle's state at t only (its position, and its velocity
  // over the last kVelocityWindow); "recorded": where the recording puts it at t + τ, an oracle
  // kept for comparison; "lane_following": constant speed along the obstacle's lane where it is
  // on a lanelet heading its way, else straight on (lane_prediction.hpp).
  std::string model{"recorded"};
  // "reach" (constant_velocity, lane_following): a moving obstacle is drawn at t + τ, τ = 0, step,
  // …, only if the car could be there by then: its nearest point within v·τ + ½·a·τ² + reach_margin
  // of the car (v the car's speed, a its accel_max). Its present shape is drawn the same way (the
  // map sensor leaves moving obstacles to this stage). A lead car pulling away then does not block
  // the collision distance Lc, which at speed is far longer than a following gap; one the car
  // would catch shows where it would be caught. "none": every predicted shape, and the present.
  std::string gate{"none"};
  double reach_margin{3.0};  // [m]
};
inline constexpr double kVelocityWindow = 0.1;  // [s] a velocity is estimated over the past

const FieldTable<PredictionParams>& prediction_fields();
void validate(const PredictionParams& p);

class Sensor {
 public:
  // Keeps a copy of the static world (road, lanes, map); `source` names the scenario in errors
  // (the LIDAR sees roads given by a centerline only).
  Sensor(const World& world, const SensorParams& params, const std::string& source);

  const GridSpec& spec() const { return spec_; }
  // The grid at time t from `pose`: the cells of `region` filled, the rest unknown. `seed`
  // drives the LIDAR's range noise.
  // With `skip_moving` (the map sensor only) moving obstacles are left out: the prediction
  // stage draws them (PredictionParams::gate).
  // The grid is the sensor's own, valid until the next call: the map sensor refills the cells
  // of the last region and this one only, not the whole grid each cycle.
  OccupancyGrid& sense(const World& world, double t, const Pose2& pose, const CellBox& region,
                       std::uint64_t seed, bool skip_moving = false);
  // The cells the last call filled (inside the grid): only they, and the next call's, change.
  const CellBox& filled() const { return filled_; }

 private:
  SensorParams params_;
  GridSpec spec_;
  // The obstacles present at the last plan time, with the static world for the LIDAR (the map
  // sensor's static world is its raster).
  World now_;
  std::unique_ptr<MapRaster> raster_;  // the map sensor's
  std::unique_ptr<LidarCells> cells_;  // the LIDAR's, over the whole grid
  OccupancyGrid grid_;
  CellBox filled_;  // the cells the last call filled (the rest are unknown)
};

// Marks, inside `region`, every moving obstacle present at t where the model predicts it at
// t + τ for τ = step, 2·step, … up to the horizon.
// The obstacle's velocity at t from its past only: its constant velocity, or its displacement
// over the last kVelocityWindow of its recording (at its first state, where it has no past, the
// velocity recorded with that state; zero when none was).
Vec2 current_velocity(const Obstacle& o, double t);

// (The "recorded" model reads the recording's future: see the field's comment.)
// `reach` is how far the car could be τ s from now, for the "reach" gate.
struct EgoReach {
  double speed{0.0};   // [m/s]
  double accel{0.0};   // [m/s²]
  double margin{0.0};  // [m]
  double at(double tau) const { return speed * tau + 0.5 * accel * tau * tau + margin; }
};
// `lanes` holds the lanelets the "lane_following" model follows (none: every obstacle straight on).
void add_predicted_obstacles(OccupancyGrid& grid, const World& world, double t, const Pose2& pose,
                             const CellBox& region, const PredictionParams& p,
                             const EgoReach& reach = {}, const LanePredictor* lanes = nullptr);
// The speed [m/s] along the car's heading of the fastest vehicle closing in from behind in its
// lane: a moving obstacle whose centre lies at most `range` [m] behind the car and within
// kLaneHalfWidth of its axis, going the car's way faster than v [m/s] (velocity from its past
// only); 0 when there is none.
double closing_from_behind(const World& world, double t, const Pose2& pose, double v, double range);
inline constexpr double kLaneHalfWidth = 2.0;  // [m]

// Whether the sensor leaves the moving obstacles to the prediction stage.
bool gates_moving(const PredictionParams& p, const SensorParams& s);

}  // namespace tentacles
