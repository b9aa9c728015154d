// The world rasterised into the ego grid at a vehicle pose ("global map → local grid", §III-A):
// off the drivable area and in obstacles occupied, the rest free.
#pragma once

#include <vector>

#include "tentacles/perception/grid.hpp"
#include "tentacles/sim/world.hpp"

namespace tentacles {

// The static part of a world (road, lanes, map) prepared for rasterising cycle after cycle: the
// road cut into its quads, and every drivable polygon indexed by its bounding box in a uniform
// bucket grid, so that a cycle visits only the polygons that overlap the cells it fills (a race
// track has thousands of quads, a city map thousands of lanelet quads).
class MapRaster {
 public:
  explicit MapRaster(const World& world);

  // Fills the cells of `region` of `grid` (an ego grid taken at `vehicle`) with the world and
  // `obstacles`; cells outside `region` are left as they are.
  void fill(OccupancyGrid& grid, const Pose2& vehicle, const CellBox& region,
            const std::vector<Obstacle>& obstacles);

 private:
  struct Box {
    double x0, y0, x1, y1;  // [m] world frame
  };
  void index();                                  // fills buckets_
  std::vector<int> overlapping(const Box& box);  // polygon indices, ascending

  bool bounded_{false};
  std::vector<std::vector<Vec2>> polygons_;  // drivable, world frame
  std::vector<Box> boxes_;                   // their bounding boxes
  World map_;                                // the static map alone (World::map_blocked)
  Box extent_{0, 0, 0, 0};                   // of every polygon
  double bucket_{1.0};                       // [m] bucket side
  int bx_{0}, by_{0};                        // buckets per axis
  std::vector<std::vector<int>> buckets_;
  std::vector<unsigned> seen_;  // per polygon, the query that last listed it
  unsigned query_{0};
};

// The ego grid at a vehicle pose: off-road and obstacle cells occupied, the rest free.
OccupancyGrid rasterize(const World& world, const Pose2& vehicle, const GridSpec& spec);
// The same cells inside `region` (what the planner will read, Planner::reach()), every cell
// outside it unknown: most of an 800 × 800 grid lies beyond the fan's reach.
OccupancyGrid rasterize(const World& world, const Pose2& vehicle, const GridSpec& spec,
                        const CellBox& region);

}  // namespace tentacles
