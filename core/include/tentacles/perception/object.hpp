// An object in the plane: a circle, an oriented rectangle or a polygon, standing, moving at a
// constant velocity or along recorded waypoints; and how it is drawn into an ego grid. The world
// holds them (world.hpp); the agent sees them only as its sensing reports them (observation.hpp).
#pragma once

#include <array>
#include <string>
#include <vector>

#include "tentacles/geometry/geometry.hpp"
#include "tentacles/perception/grid.hpp"

namespace tentacles {

struct Obstacle {
  enum class Shape { circle, rectangle, polygon };
  Shape shape{Shape::circle};
  Vec2 center{0.0, 0.0};     // circle, rectangle [m]
  double radius{0.0};        // circle [m]
  double length{0.0};        // rectangle, along its heading [m]
  double width{0.0};         // rectangle [m]
  double heading{0.0};       // rectangle [rad]
  std::vector<Vec2> points;  // polygon, in order
  // [m/s] the constant velocity; with waypoints, the velocity of the first (a recorded initial
  // state's, else zero), which the prediction uses until the recording has a past.
  Vec2 velocity{0.0, 0.0};
  // Timed waypoints (t [s], x, y [m]) of the centre (a polygon: of its first point); when given
  // they replace the velocity. Before the first time the obstacle holds its first position, after
  // the last its last.
  std::vector<std::array<double, 3>> waypoints;
  // Optional heading [rad] per waypoint (a rectangle turns with its recorded orientation).
  std::vector<double> waypoint_headings;
  // Time windows [t0, t1] [s] in which the obstacle exists (a recorded vehicle between its first
  // and last state, a traffic light while red); empty: always.
  std::vector<std::array<double, 2>> present;
  std::string label;  // how results name it (e.g. "dynamic obstacle 42"); empty: by index

  bool present_at(double t) const;
  bool moving() const { return !waypoints.empty() || velocity.squaredNorm() > 0.0; }
  // The obstacle at time t [s]: moved by velocity·t, or along its waypoints.
  Obstacle at(double t) const;
  // Its shape where it is at time t, without its motion, recording or presence windows: what a
  // sensor reports of it.
  Obstacle snapshot(double t) const;
  // The outline as a polygon (rectangle, polygon); empty for a circle.
  std::vector<Vec2> outline() const;
  bool contains(const Vec2& p) const;
  double distance(const Vec2& p) const;  // 0 inside

 private:
  // Moves `o`, a copy of this obstacle's shape, to where this obstacle is at time t.
  void move_to(double t, Obstacle& o) const;
};

// Sets the cells of `roi` whose centres lie inside `poly` (ego frame) to `value`, as
// point_in_polygon() decides.
void fill_polygon(OccupancyGrid& grid, const std::vector<Vec2>& poly, Cell value,
                  const CellBox& roi);

// Marks one obstacle occupied in an ego grid taken at `vehicle` (only inside `region`).
void add_obstacle(OccupancyGrid& grid, const Obstacle& o, const Pose2& vehicle);
void add_obstacle(OccupancyGrid& grid, const Obstacle& o, const Pose2& vehicle,
                  const CellBox& region);

}  // namespace tentacles
