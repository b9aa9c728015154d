// What the agent is given each control step: what a car has. Its own state, the ego grid as
// sensed, and the objects as its sensing reports them, at the present only. The simulator builds
// it (simulation.cpp); nothing here can reach the world. Any prediction is the agent's own
// (prediction.hpp), but for the "recorded" oracle, handed over under that name.
#pragma once

#include <vector>

#include "tentacles/agent/vehicle.hpp"
#include "tentacles/perception/grid.hpp"
#include "tentacles/perception/object.hpp"

namespace tentacles {

// An object the sensing reports: its shape where it is now, with no recording, and its velocity
// as estimated from its past.
struct ObservedObject {
  Obstacle shape;
  Vec2 velocity{0.0, 0.0};  // [m/s]
  bool moving{false};       // tracked as a moving object (a vehicle, not a wall)
};

// The ego grid at the observation's time. The agent asks for the cells it will read: a grid
// source may fill only those (a simulated sensor does; a recorded grid has them all).
class GridSource {
 public:
  virtual ~GridSource() = default;
  virtual const GridSpec& spec() const = 0;
  // The grid, filled at least inside `region`, every other cell unknown or as sensed. The agent
  // may draw on it (its predictions) until the next call, which restores what it filled.
  virtual OccupancyGrid& sense(const CellBox& region) = 0;
  // The cells the last call filled (clipped to the grid): only they, and the next call's, change.
  virtual const CellBox& filled() const = 0;
};

// A grid given whole (a ROS map, a point cloud's grid, a Python array): the first call hands over
// every cell, each later one restores the cells the last one handed out.
class FixedGrid : public GridSource {
 public:
  explicit FixedGrid(OccupancyGrid grid);
  const GridSpec& spec() const override { return sensed_.spec; }
  OccupancyGrid& sense(const CellBox& region) override;
  const CellBox& filled() const override { return filled_; }
  const OccupancyGrid& sensed() const { return sensed_; }

 private:
  OccupancyGrid sensed_, grid_;
  CellBox filled_;
  bool handed_{false};
};

struct Observation {
  double t{0.0};  // [s]
  VehicleState ego;
  GridSource* grid{nullptr};
  // The objects present now; a planning step reads them (Agent::plans_next), the others not.
  std::vector<ObservedObject> objects;
  // The "recorded" prediction's oracle (prediction.model = "recorded"): the shapes the recording
  // gives every moving object at t + τ over the horizon. No car observes this; the simulator hands
  // it over only when the configuration names it, to compare against.
  std::vector<Obstacle> oracle_future;
};

}  // namespace tentacles
