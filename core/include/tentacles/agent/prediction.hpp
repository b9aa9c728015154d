// The agent's prediction (stage 1b of the loop, simulation.hpp): the moving objects it observes,
// drawn into the ego grid where they will be over the horizon, and the speed of a faster car
// closing in from behind. From the observation only (observation.hpp): the present objects, and
// for the "recorded" model the oracle the simulator hands over under that name.
#pragma once

#include <string>
#include <vector>

#include "tentacles/agent/lane_prediction.hpp"
#include "tentacles/agent/observation.hpp"
#include "tentacles/base/field_table.hpp"
#include "tentacles/perception/grid.hpp"

namespace tentacles {

// How moving objects are predicted (PredictionParams::model).
enum class PredictionModel { constant_velocity, lane_following, recorded };
template <>
struct EnumNames<PredictionModel> {
  static constexpr std::array<const char*, 3> names{"constant_velocity", "lane_following",
                                                    "recorded"};
};

// Which predicted shapes are drawn (PredictionParams::gate).
enum class PredictionGate { none, reach };
template <>
struct EnumNames<PredictionGate> {
  static constexpr std::array<const char*, 2> names{"none", "reach"};
};

struct PredictionParams {
  bool enabled{false};  // project moving obstacles' predicted positions into the grid
  double horizon{3.0};  // [s]
  double step{0.5};     // [s]
  // "constant_velocity": from each object as observed (its position, and its velocity estimated
  // from its past); "recorded": where the recording puts it at t + τ, an oracle kept for
  // comparison (Observation::oracle_future); "lane_following": constant speed along the
  // object's lane where it is on a lanelet heading its way, else straight on
  // (lane_prediction.hpp).
  PredictionModel model{PredictionModel::recorded};
  // "reach" (constant_velocity, lane_following): a moving object is drawn at t + τ, τ = 0, step,
  // …, only if the car could be there by then: its nearest point within v·τ + ½·a·τ² + reach_margin
  // of the car (v the car's speed, a its accel_max). Its present shape is drawn the same way (the
  // map sensor leaves moving objects to this stage). A lead car pulling away then does not block
  // the collision distance Lc, which at speed is far longer than a following gap; one the car
  // would catch shows where it would be caught. "none": every predicted shape, and the present.
  PredictionGate gate{PredictionGate::none};
  double reach_margin{3.0};  // [m]
};

const FieldTable<PredictionParams>& prediction_fields();
void validate(const PredictionParams& p);

// `reach` is how far the car could be τ s from now, for the "reach" gate.
struct EgoReach {
  double speed{0.0};   // [m/s]
  double accel{0.0};   // [m/s²]
  double margin{0.0};  // [m]
  double at(double tau) const { return speed * tau + 0.5 * accel * tau * tau + margin; }
};

// Marks, inside `region`, every moving object where the model predicts it at t + τ for τ = step,
// 2·step, … up to the horizon (the "recorded" model: the oracle's shapes). `lanes` holds the
// lanelets the "lane_following" model follows (empty: every object straight on).
void add_predicted_obstacles(OccupancyGrid& grid, const Observation& obs, const Pose2& pose,
                             const CellBox& region, const PredictionParams& p,
                             const EgoReach& reach, const LanePredictor& lanes);

// The speed [m/s] along the car's heading of the fastest vehicle closing in from behind in its
// lane: a moving object whose centre lies at most `range` [m] behind the car and within
// kLaneHalfWidth of its axis, going the car's way faster than v [m/s]; 0 when there is none.
double closing_from_behind(const std::vector<ObservedObject>& objects, const Pose2& pose, double v,
                           double range);
inline constexpr double kLaneHalfWidth = 2.0;  // [m]

}  // namespace tentacles
