// Whether a generated road can be passed at all with the paper's smallest zone: beside every
// obstacle (those whose stretch of road overlaps taken together) some free width across the road
// of at least 2 × dc_min plus one grid cell. On an impassable road a safe stop is the right outcome
// for a planner that keeps the paper's dc, so suites count it apart from success.
#pragma once

#include "tentacles/sim/scenario.hpp"

namespace tentacles::studies {

struct Passability {
  bool known{false};  // the scenario has a road to measure across (generated roads, gates)
  bool passable{true};
  double narrowest{INFINITY};  // [m] the least, over the obstacles, of the widest free gap
  double needed{0.0};          // [m] 2 × dc_min + cell
};

// The obstacles as placed at t = 0, measured across the road's centre line. dc_min: the paper's
// smallest dc (clothoid_dc(0) = 1.4 m); cell: the grid's (0.25 m).
Passability passability(const Scenario& sc, double dc_min = 1.4, double cell = 0.25);

}  // namespace tentacles::studies
