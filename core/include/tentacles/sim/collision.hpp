// Stage 5 of the loop (simulation.hpp): the footprint against the world at one control step. The
// gaps to nearby obstacles feed the clearance metrics; the first contact, with an obstacle, the
// road edge or a blocked map cell, is the run's one collision event.
#pragma once

#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include "tentacles/agent/vehicle.hpp"
#include "tentacles/sim/drivable_area.hpp"
#include "tentacles/sim/world.hpp"

namespace tentacles {

// The footprint rectangle at a pose (overhangs split evenly beyond the axles), corners front
// left, rear left, rear right, front right.
std::vector<Vec2> footprint(const VehicleParams& v, const Pose2& pose);
// Distance between a polygon and an obstacle; 0 when they touch or overlap.
double footprint_distance(const std::vector<Vec2>& poly, const Obstacle& o);

// One obstacle present at time t near the car (polygons at any distance, others within
// kGapRadius of the CoG).
struct ObstacleGap {
  std::size_t index;  // in World::obstacles
  Obstacle obstacle;  // where it is at t
  double distance;    // [m] footprint to obstacle, 0 on contact
  Vec2 relative;      // the obstacle's centre in the vehicle frame [m]
};
inline constexpr double kGapRadius = 60.0;  // [m]
std::vector<ObstacleGap> obstacle_gaps(const World& world, const std::vector<Vec2>& footprint,
                                       const Pose2& pose, double t);

struct CollisionEvent {
  std::string with;    // the obstacle's label ("obstacle N" without one), "road edge" or "map"
  double time{0.0};    // [s]
  double speed{0.0};   // [m/s] of the ego
  std::string side;    // obstacles: where it was, "front", "side" or "rear"
  bool moving{false};  // obstacles: it was moving
};
// The first contact at this step: obstacles in index order, then the road edge, then the map.
std::optional<CollisionEvent> first_collision(const std::vector<ObstacleGap>& gaps,
                                              const DrivableArea& area, const World& world,
                                              const std::vector<Vec2>& footprint,
                                              const VehicleState& state, double t,
                                              const VehicleParams& v);

}  // namespace tentacles
