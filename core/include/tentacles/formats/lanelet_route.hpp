// The route over a CommonRoad lanelet graph: from the lanelets the ego starts on, by Dijkstra over
// successor links and same-direction lane changes, to a goal lanelet, then straight on; and the
// reference path along it, centre lines blended through each lane change.
#pragma once

#include <cstddef>
#include <map>
#include <set>
#include <string>
#include <vector>

#include "tentacles/formats/commonroad.hpp"
#include "tentacles/sim/goal.hpp"

namespace tentacles {

struct LaneletNetwork {
  std::vector<Lanelet> lanelets;
  std::map<long, std::size_t> index;  // id → position in lanelets
  const Lanelet& at(long id) const { return lanelets[index.at(id)]; }
};

// `n` points at equal fractions of the polyline's length.
std::vector<Vec2> resample(const std::vector<Vec2>& p, std::size_t n);
struct Route {
  std::vector<long> lanelets;  // ids, from the start lanelet on
  std::vector<Vec2> reference;
  std::vector<std::string> notes;  // what the search had to approximate
};
// The route from the ego's pose to `goal_lanelets` (when none are named, the lanelets the goal's
// areas cover), continued straight on beyond the goal, or for a goal in time only, as far as the
// run can drive in `duration`.
Route plan_route(const LaneletNetwork& net, const Vec2& ego, double ego_heading, double ego_speed,
                 std::set<long> goal_lanelets, const GoalRegion& goal, double duration);

}  // namespace tentacles
