// Traffic predicted along its lane (PredictionParams::model "lane_following"): a vehicle on a
// lanelet heading its way keeps its speed along the lanelet's centre line and on through its
// successors, every branch, at its present offset from the centre, turning with the lane. It is
// the constant-velocity model bent to the road: a car in a bend, carried straight on, would cut
// across the lanes inside the bend and block them. Off any lanelet heading its way the straight
// model stays. From the present state and the map only, never the recording's future.
#pragma once

#include <vector>

#include "tentacles/geometry/geometry.hpp"
#include "tentacles/perception/lanelet.hpp"
#include "tentacles/perception/object.hpp"

namespace tentacles {

// One vehicle's possible ways ahead: a centre line per branch, where it is along each and how
// far left of it.
struct LaneTrack {
  struct Branch {
    Polyline line;
    double s{0.0};       // [m] the vehicle's projection
    double offset{0.0};  // [m] signed, left positive
  };
  std::vector<Branch> branches;  // empty: on no lanelet heading its way
  double speed{0.0};             // [m/s]

  // The shape `now` (at the present, not moving) τ [s] on, one per branch: moved along the branch
  // by speed·τ and turned with it.
  std::vector<Obstacle> at(const Obstacle& now, double tau) const;
};

class LanePredictor {
 public:
  LanePredictor() = default;
  explicit LanePredictor(const std::vector<Lanelet>& lanelets);
  bool empty() const { return lanelets_.empty(); }

  // The ways ahead of a vehicle whose centre is at `center` and moving with `velocity` [m/s],
  // out to `reach` [m]: from every lanelet that holds the centre and heads the way it moves
  // (within kHeadingMatch, and within kBranchSlack of the best such lanelet), through the
  // successors, at most kMaxBranches. None below kMinSpeed: a standing car goes nowhere.
  LaneTrack track(const Vec2& center, const Vec2& velocity, double reach) const;

 private:
  void extend(std::vector<Vec2> points, long id, double remaining, int depth,
              std::vector<std::vector<Vec2>>& out) const;
  const Lanelet* find(long id) const;

  std::vector<Lanelet> lanelets_;
  std::vector<std::vector<Vec2>> polygons_;
};

inline constexpr double kHeadingMatch = 0.7854;  // [rad] 45°
inline constexpr double kBranchSlack = 0.15;     // [rad]
inline constexpr int kMaxBranches = 4;
inline constexpr double kMinSpeed = 0.5;  // [m/s]

}  // namespace tentacles
