// A lane of a road map (CommonRoad's lanelet): its bounds, centre line and neighbours. What the
// car knows of the road, read by the route search, the lane prediction and the costs.
#pragma once

#include <string>
#include <vector>

#include "tentacles/geometry/geometry.hpp"

namespace tentacles {

struct Lanelet {
  long id{0};
  std::vector<Vec2> left, right;  // bounds, resampled to the same point count
  std::vector<Vec2> center;       // mid-points of the bounds
  std::vector<long> successors, predecessors;
  long adjacent_left{0}, adjacent_right{0};  // 0: none
  bool left_same_direction{false}, right_same_direction{false};
  std::vector<std::string> types;  // laneletType entries
  double length() const;           // of the centre line [m]
  std::vector<Vec2> polygon() const;
};

// Heading of segment i of a polyline (the last segment for i beyond it) [rad].
double heading_at(const std::vector<Vec2>& p, std::size_t i);

// The polyline projection of p onto a lanelet's centre line: unsigned distance [m] and the
// heading of the segment there [rad]; INFINITY and 0 for a centre line without length.
struct CentreDistance {
  double distance;
  double heading;
};
CentreDistance to_center(const Lanelet& l, const Vec2& p);

}  // namespace tentacles
