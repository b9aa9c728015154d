// Real 3D point clouds (KITTI Velodyne, nuScenes LIDAR_TOP) and the ego grid made of one: the
// reader, the parameters of the ground model and of free space, and the two grid builders.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "tentacles/base/field_table.hpp"
#include "tentacles/perception/grid.hpp"

namespace tentacles {

enum class CloudFormat { kitti, nuscenes };
template <>
struct EnumNames<CloudFormat> {
  static constexpr std::array<const char*, 2> names{"kitti", "nuscenes"};
};
inline CloudFormat parse_cloud_format(const std::string& name) {
  return parse_enum<CloudFormat>(name, "format");
}

struct PointCloud {
  std::vector<float> x, y, z;  // sensor axes turned to x forward, y left, z up [m]
};

// KITTI: float32 x, y, z, reflectance (x forward, y left); nuScenes LIDAR_TOP: float32 x, y, z,
// intensity, ring, with x to the right and y forward, turned here to x forward, y left. Refuses a
// size that is not a whole number of points, non-finite coordinates and oversized files.
PointCloud read_point_cloud(const std::filesystem::path& path, CloudFormat format);
// The cloud in the KITTI layout (x, y, z, reflectance 0), as read_point_cloud reads it back.
void write_kitti_cloud(const std::filesystem::path& path, const PointCloud& cloud);

// Region-wise ground planes in concentric zones, a ground line per azimuth sector (ground.hpp),
// or the plane under the sensor.
enum class GroundModel { zones, local, flat };
template <>
struct EnumNames<GroundModel> {
  static constexpr std::array<const char*, 3> names{"zones", "local", "flat"};
};

struct CloudParams {
  double sensor_height{1.73};  // [m] above the ground (KITTI HDL-64E; nuScenes 1.84)
  // The ground: "zones", a plane per region of concentric zones (ground.hpp); "local", a ground
  // line per azimuth sector fitted outward from the car; or "flat", the plane sensor_height below
  // the sensor.
  GroundModel ground_model{GroundModel::zones};
  int ground_sectors{360};  // azimuth sectors of the fine polar cells, over 360°
  double ground_bin{0.5};   // [m] range bins of a sector; each offers its lowest return
  // The zones model. Its zones span [zone_min_range, zone_max_range] (Patchwork's 2.7 and 80 m):
  // nearer, a KITTI scan holds only the car itself and the sensor's own echoes (SemanticKITTI
  // leaves them unlabelled), which become ego; farther returns share the last ring's planes.
  double zone_min_range{2.7};    // [m]
  double zone_max_range{80.0};   // [m]
  double zone_seed_margin{0.3};  // [m] seeds: fine-cell minima this far above the lowest
  // [m] within this of the plane: ground (Patchwork's th_dist), and never at obstacle_min_height
  double zone_plane_distance{0.125};
  double ground_max_slope{0.15};     // [-] steepest ground line (rise over run) still ground
  double ground_tolerance{0.08};     // [m] a bin's lowest return this far off the line is ground
  double ground_slope_change{0.05};  // [m/m] more tolerance per metre between ground returns
  double obstacle_min_height{0.3};   // [m] above the ground: lower returns are ground (a curb of
                                     // 15 cm counts as an obstacle below 0.15)
  double obstacle_max_height{2.5};   // [m] above the ground: higher returns (trees, signs) ignored
  double mount_x{0.0};               // [m] sensor ahead of the centre of gravity
  double mount_y{0.0};               // [m]
  // Cells within this distance of the sensor that no return marks occupied are free: the vehicle
  // stands there and the lowest beam cannot see the ground (KITTI: 1.73/tan 24.8° ≈ 3.7 m).
  double blind_radius{4.0};     // [m]
  bool unobserved_free{false};  // cells no ray reached: unknown (default) or free
  // Returns from the ego vehicle itself (roof, mirrors) are dropped: points inside this box
  // around the sensor [m] (nuScenes sweeps keep them; KITTI's start beyond 3.6 m).
  double self_half_length{2.6};
  double self_half_width{1.1};
  // Free space: a cell is free when a ray whose azimuth bin lies within the cell's square passes
  // the cell's centre. Finer bins follow the rays more closely (0.05°: 0.09 m at 100 m).
  int free_space_bins{7200};  // over 360°
};

// [m] the local ground model's reach: its range bins end here, farther returns share the last.
inline constexpr double kGroundReach = 250.0;

CloudParams default_cloud_params(CloudFormat format);
const FieldTable<CloudParams>& cloud_fields();  // field_table.hpp
void validate(const CloudParams& p);

// Obstacle returns (ground.hpp) occupy their cell. Every other cell is free where a return of its
// azimuth bin lies beyond the cell's centre, or within the blind radius; the rest is unknown
// (unless unobserved_free). One pass over the points, then one over the cells.
OccupancyGrid cloud_to_grid(const PointCloud& cloud, const GridSpec& spec, const CloudParams& p);
// The reference: obstacle returns occupy their cell, and every ray, to the ground or to an
// obstacle, frees the cells it crosses before its end, marched in half-cell steps. The fast
// builder differs only where a cell's centre and a ray fall in different bins, or a ray ends
// within the cell (tests/test_ground.cpp counts them).
OccupancyGrid cloud_to_grid_reference(const PointCloud& cloud, const GridSpec& spec,
                                      const CloudParams& p);

}  // namespace tentacles
