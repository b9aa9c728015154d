// The zones ground model (ground.hpp), apart from the passes every model shares.
#pragma once

#include "tentacles/perception/ground.hpp"

namespace tentacles {

// A return's class from its height above the ground: ground below ground_below (where it may be
// ground at all), low up to obstacle_min_height, obstacles up to obstacle_max_height, overhangs
// higher; the ego car's returns stay ego. Selects in sequence on integers, not nested ones on
// the enum, so that the loops over it vectorise.
inline PointClass class_of(float height, float ground_below, float min_height, float max_height,
                           bool ego, bool may_be_ground) {
  int c = height <= max_height ? int(PointClass::obstacle) : int(PointClass::overhang);
  c = height < min_height ? int(PointClass::low) : c;
  c = ((height < ground_below) & may_be_ground) ? int(PointClass::ground) : c;
  c = ego ? int(PointClass::ego) : c;
  return static_cast<PointClass>(c);
}

// Every point's height above its region's ground plane, taken at its fine cell's centre, and its
// class. Near-field returns become
// ego; returns of a region without a plane are measured from the flat ground and are never
// ground. g.range, g.bearing and the ego labels are set.
void zone_segment(const PointCloud& cloud, const CloudParams& p, GroundSegmentation& g);

}  // namespace tentacles
