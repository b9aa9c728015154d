// The simulated world of the paper's §III-A: a road given by its centerline and widths (everything
// off the road is occupied) and obstacles (circles, oriented rectangles, polygons), some moving.
// Rasterising it at a vehicle pose gives the ego grid (rasterize.hpp).
#pragma once

#include <array>
#include <memory>
#include <string>
#include <vector>

#include "tentacles/geometry/geometry.hpp"
#include "tentacles/perception/grid.hpp"
#include "tentacles/perception/object.hpp"

namespace tentacles {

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

}  // namespace tentacles
