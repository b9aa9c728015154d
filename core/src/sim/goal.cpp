#include "tentacles/sim/goal.hpp"

#include <algorithm>
#include <numbers>

namespace tentacles {

bool GoalState::reached(double t, const VehicleState& s) const {
  if (t < t_start - 1e-9 || t > t_end + 1e-9) return false;
  if (has_speed && (s.vx < speed_lo || s.vx > speed_hi)) return false;
  if (has_heading) {
    // Heading within [lo, hi] modulo 2π.
    const double two_pi = 2.0 * std::numbers::pi;
    const double off = std::fmod(std::fmod(s.psi - heading_lo, two_pi) + two_pi, two_pi);
    if (off > heading_hi - heading_lo + 1e-9) return false;
  }
  if (areas.empty()) return true;
  for (const auto& a : areas)
    if (point_in_polygon(a, {s.x, s.y})) return true;
  return false;
}

bool GoalRegion::reached(double t, const VehicleState& s) const {
  for (const GoalState& g : any_of)
    if (g.reached(t, s)) return true;
  return false;
}

double GoalRegion::t_end() const {
  double e = -INFINITY;
  for (const GoalState& g : any_of) e = std::max(e, g.t_end);
  return e;
}

}  // namespace tentacles
