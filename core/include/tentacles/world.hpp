// The simulated world of the paper's §III-A: a road given by its centerline and widths (everything
// off the road is occupied) and obstacles (circles, oriented rectangles, polygons), some moving.
// Rasterising it at a vehicle pose gives the ego grid (rasterize.hpp).
#pragma once

#include <array>
#include <memory>
#include <string>
#include <vector>

#include "tentacles/geometry.hpp"
#include "tentacles/grid.hpp"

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
  // The outline as a polygon (rectangle, polygon); empty for a circle.
  std::vector<Vec2> outline() const;
  bool contains(const Vec2& p) const;
  double distance(const Vec2& p) const;  // 0 inside
};

struct Road {
  std::vector<Vec2> centerline;
  std::vector<double> width_left;   // per point [m]
  std::vector<double> width_right;  // per point [m]
  bool closed{false};

  std::size_t segment_count() const;
  // Boundary points, offset along the mitred vertex normals so that each side keeps its width.
  std::vector<Vec2> left_boundary() const;
  std::vector<Vec2> right_boundary() const;
  // The road as quads between consecutive boundary points (what rasterize() fills).
  std::vector<std::vector<Vec2>> quads() const;
};

struct World {
  bool has_road{false};  // without a road (or lanes), everything outside obstacles is free
  Road road;
  // Drivable polygons besides the road (CommonRoad lanelets, one quad per bound segment).
  std::vector<std::vector<Vec2>> lanes;
  // A static map in the world frame (a ROS map_server map): its occupied and unknown cells, and
  // everything outside it, are obstacles.
  std::shared_ptr<const OccupancyGrid> map;
  std::vector<Obstacle> obstacles;

  bool bounded() const { return has_road || !lanes.empty(); }  // off the free area is occupied
  bool map_blocked(const Vec2& p) const;  // p is not a free cell of the map (false without one)
  std::vector<std::vector<Vec2>> free_area() const;  // road quads and lanes
  World at(double t) const;  // obstacles moved to time t; those absent at t dropped
};

// Throws InputError on degenerate or non-finite geometry.
void validate(const World& world);

// Sets the cells of `roi` whose centres lie inside `poly` (ego frame) to `value`, as
// point_in_polygon() decides.
void fill_polygon(OccupancyGrid& grid, const std::vector<Vec2>& poly, Cell value,
                  const CellBox& roi);

// Marks one obstacle occupied in an ego grid taken at `vehicle` (only inside `region`).
void add_obstacle(OccupancyGrid& grid, const Obstacle& o, const Pose2& vehicle);
void add_obstacle(OccupancyGrid& grid, const Obstacle& o, const Pose2& vehicle,
                  const CellBox& region);

}  // namespace tentacles
