// What the peers share: the route ahead of the car as a path to track, and the nearest object on
// it. Both read only the mission and the observation.
#pragma once

#include <vector>

#include "tentacles/agent/mission.hpp"
#include "tentacles/agent/observation.hpp"
#include "tentacles/agent/reference_tracker.hpp"
#include "tentacles/agent/tracking.hpp"

namespace tentacles {

// A path through `points` (at least 2, none repeated): arc length, unwrapped segment headings,
// and the curvature from their change (0 at the ends).
TrackedPath path_through(std::vector<Vec2> points);

// The mission's reference around the car, world frame, `behind` metres back to `ahead` metres
// on, sampled as the reference is (unwrapped headings, curvature from their change).
TrackedPath route_window(ReferenceTracker& reference, const Pose2& pose, double behind,
                         double ahead);

// A natural cubic spline through a line's points (by chord length, points closer than 0.1 m
// merged), sampled evenly within each chord, at most `spacing` metres apart: the smooth reference
// line of Werling's method, as Frenetix and the public implementations build it, whose heading and
// curvature are continuous where a polyline's (a track's 5 m points, a lanelet's vertices) turn at
// once. A closed line is splined across its seam too, and stays closed (its first point not
// repeated).
std::vector<Vec2> spline_through(const std::vector<Vec2>& points, bool closed, double spacing);

// The nearest observed object ahead of the car's front on a path, within `half_width` of it:
// its gap [m] from the front along the path, and its speed along the path [m/s]. INFINITY gap:
// none within the path's length.
struct Lead {
  double gap{INFINITY};
  double speed{0.0};
};
Lead lead_on_path(const TrackedPath& path, const std::vector<ObservedObject>& objects,
                  double front_s, double half_width);

}  // namespace tentacles
