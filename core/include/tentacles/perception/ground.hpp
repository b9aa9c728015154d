// Ground segmentation of a 3D point cloud: which returns are ground and which rise from it.
//
// The local model follows Himmelsbach, Hundelshausen and Wuensche (2010), "Fast segmentation of
// 3D point clouds for ground vehicles": the plane around the sensor is cut into azimuth sectors
// and each sector into range bins. The lowest return of a bin is its ground candidate. Walking a
// sector outward from the car (whose wheels stand sensor_height below the sensor), a candidate is
// ground when it continues the sector's ground line: within ground_tolerance (plus
// ground_slope_change per metre since the last ground return) of the line's prediction, with a
// slope no steeper than ground_max_slope. So a road that rises or falls, a crowned road or a
// pitched sensor keep their ground, while a curb, a car or a wall breaks the line. Every return
// is then measured from its sector's ground at its range.
//
// The zones model (ground_zones.cpp) follows Patchwork and Patchwork++ (Lim et al., RA-L 2021;
// Lee et al., RA-L 2022): concentric zones of regions, a ground plane fitted in each, and tests of
// uprightness, elevation and flatness; each return is measured from its region's plane at the
// centre of its fine cell (about 1° × 0.5 m). The flat model measures every return from the
// plane sensor_height below the sensor.
#pragma once

#include <cstdint>
#include <vector>

#include "tentacles/base/enum_table.hpp"
#include "tentacles/perception/point_cloud.hpp"

namespace tentacles {

enum class PointClass : std::uint8_t {
  ground,    // below obstacle_min_height above the local ground (zones: zone_plane_distance)
  obstacle,  // from obstacle_min_height up to obstacle_max_height above it
  overhang,  // higher: trees, signs, bridges; not an obstacle to the car
  ego,       // inside the ego box around the sensor (zones: or nearer than zone_min_range)
  low,       // zones only: above the ground band or in a region without a ground plane, but
             // below obstacle_min_height: not ground, and no obstacle to the car either
};
template <>
struct EnumNames<PointClass> {
  static constexpr std::array<const char*, 5> names{"ground", "obstacle", "overhang", "ego", "low"};
};

struct GroundSegmentation {
  std::vector<PointClass> label;  // per point
  std::vector<float> height;      // per point [m] above the local ground
  std::vector<float> range;       // per point [m] from the sensor, in the plane
  std::vector<float> bearing;     // per point [rad] in [0, 2π), azimuth.hpp
};

GroundSegmentation segment_ground(const PointCloud& cloud, const CloudParams& p);
// The same into g, whose storage is reused: the grid builder segments every frame.
void segment_ground(const PointCloud& cloud, const CloudParams& p, GroundSegmentation& g);

}  // namespace tentacles
