// Stage 1 of the loop (simulation.hpp): the ego grid at plan time, rasterised from the world
// ("map") or scanned by the simulated LIDAR ("lidar"), filled only inside the cells the planner
// will read, with moving obstacles' predicted positions added where asked.
#pragma once

#include <cstdint>
#include <memory>
#include <string>

#include "tentacles/agent/observation.hpp"
#include "tentacles/agent/prediction.hpp"
#include "tentacles/perception/grid.hpp"
#include "tentacles/sim/lidar.hpp"
#include "tentacles/sim/rasterize.hpp"
#include "tentacles/sim/world.hpp"

namespace tentacles {

// The ego grid rasterised from the world, or scanned by the simulated LIDAR.
enum class SensorMode { map, lidar };
template <>
struct EnumNames<SensorMode> {
  static constexpr std::array<const char*, 2> names{"map", "lidar"};
};

struct SensorParams {
  SensorMode mode{SensorMode::map};
  LidarParams lidar;
  int grid_size{800};       // cells per side of the ego grid
  double resolution{0.25};  // [m]
};

const FieldTable<SensorParams>& sensor_fields();  // field_table.hpp; with the LIDAR's fields
void validate(const SensorParams& p);
// The ego grid the sensor fills: grid_size² cells of `resolution`, centred on the vehicle.
GridSpec ego_grid(const SensorParams& p);

inline constexpr double kVelocityWindow = 0.1;  // [s] a velocity is estimated over the past

class Sensor {
 public:
  // Keeps a copy of the static world (road, lanes, map); `source` names the scenario in errors
  // (the LIDAR sees roads given by a centerline only).
  Sensor(const World& world, const SensorParams& params, const std::string& source);

  const GridSpec& spec() const { return spec_; }
  // Starts the sensing at time t from `pose`: the obstacles present, and for the LIDAR one scan
  // (`seed` drives its range noise). With `skip_moving` (the map sensor only) moving obstacles
  // are left out: the agent's prediction draws them (PredictionParams::gate).
  void begin(const World& world, double t, const Pose2& pose, std::uint64_t seed,
             bool skip_moving = false);
  // The grid of the sensing begun: the cells of `region` filled, the rest unknown; the same scan
  // whatever the region. The grid is the sensor's own, valid until the next call: the map
  // sensor refills the cells of the last region and this one only, not the whole grid.
  OccupancyGrid& sense(const CellBox& region);
  OccupancyGrid& sense(const World& world, double t, const Pose2& pose, const CellBox& region,
                       std::uint64_t seed, bool skip_moving = false) {
    begin(world, t, pose, seed, skip_moving);
    return sense(region);
  }
  // Per obstacle of the world: whether the sensing begun sees it (the LIDAR: a beam hits it
  // first; the map sensor: every one present).
  const std::vector<char>& seen() const { return seen_; }
  // The cells the last call filled (inside the grid): only they, and the next call's, change.
  const CellBox& filled() const { return filled_; }

 private:
  SensorParams params_;
  GridSpec spec_;
  // The obstacles present at the last plan time, with the static world for the LIDAR (the map
  // sensor's static world is its raster).
  World now_;
  Pose2 pose_;
  std::vector<double> ranges_;  // the LIDAR's scan
  std::vector<char> seen_;
  std::unique_ptr<MapRaster> raster_;  // the map sensor's
  std::unique_ptr<LidarCells> cells_;  // the LIDAR's, over the whole grid
  OccupancyGrid grid_;
  CellBox filled_;  // the cells the last call filled (the rest are unknown)
};

// The obstacle's velocity at t from its past only, as a tracker would estimate it: its constant
// velocity, or its displacement over the last kVelocityWindow of its recording (at its first
// state, where it has no past, the velocity recorded with that state; zero when none was).
Vec2 current_velocity(const Obstacle& o, double t);

// What the car observes of the world's objects at t: those present (with the LIDAR, only those
// a beam hits first, `seen`), each where it is, its velocity from its past, no recording.
std::vector<ObservedObject> observe_objects(const World& world, double t,
                                            const std::vector<char>* seen = nullptr);
// The "recorded" oracle (PredictionParams::model): every moving obstacle's recorded shapes at
// t + τ, τ = step, 2·step, … up to the horizon, where it is present then.
std::vector<Obstacle> recorded_future(const World& world, double t, const PredictionParams& p);

// The agent's prediction (prediction.hpp) of everything present in the world at t, as the map
// sensor observes it, the "recorded" oracle included: the loop's stages 1 and 1b at once.
void add_predicted_obstacles(OccupancyGrid& grid, const World& world, double t, const Pose2& pose,
                             const CellBox& region, const PredictionParams& p,
                             const EgoReach& reach = {}, const LanePredictor* lanes = nullptr);
// closing_from_behind (prediction.hpp) of everything present in the world at t.
double closing_from_behind(const World& world, double t, const Pose2& pose, double v, double range);

// Whether the sensor leaves the moving obstacles to the prediction stage.
bool gates_moving(const PredictionParams& p, const SensorParams& s);

}  // namespace tentacles
