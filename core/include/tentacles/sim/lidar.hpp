// The simulated 2D LIDAR: rays cast into the world, and the ego grid of one scan. Real 3D point
// clouds are point_cloud.hpp.
#pragma once

#include <cstdint>
#include <filesystem>
#include <numbers>
#include <string>
#include <vector>

#include "tentacles/base/field_table.hpp"
#include "tentacles/sim/world.hpp"

namespace tentacles {

struct LidarParams {
  double fov{2.0 * std::numbers::pi};                        // [rad] field of view, centred ahead
  double angular_resolution{0.25 * std::numbers::pi / 180};  // [rad] between beams
  double range{100.0};                                       // [m]
  double mount_x{1.04};   // [m] ahead of the centre of gravity: the paper's front axle (Lf)
  double mount_y{0.0};    // [m]
  double noise_std{0.0};  // [m] Gaussian range noise, 0 for none
};

const FieldTable<LidarParams>& lidar_fields();  // field_table.hpp
void validate(const LidarParams& p);

// One scan (no accumulation between scans). Each cell takes the beam nearest its bearing, so
// that every beam covers its angular width and no false gaps open between beams: cells before
// the beam's hit are free, the cell of the hit occupied, cells behind it or out of range
// unknown. `seed` drives the range noise. Only the cells inside `region` are filled (every other
// cell is unknown); the beams, and so those cells, are the same as in a full scan.
OccupancyGrid simulate_lidar(const World& world, const Pose2& vehicle, const GridSpec& spec,
                             const LidarParams& p, std::uint64_t seed, const CellBox& region);
OccupancyGrid simulate_lidar(const World& world, const Pose2& vehicle, const GridSpec& spec,
                             const LidarParams& p, std::uint64_t seed);

// The beam each cell's centre falls on and its range from the sensor, for the cells of a box.
// Both are fixed in the car's frame, so a loop computes them once and scans with them cycle
// after cycle (the same cells as computing them in each scan).
class LidarCells {
 public:
  LidarCells(const GridSpec& spec, const LidarParams& p, const CellBox& box);
  const CellBox& box() const { return box_; }
  // The beam index of cell (ix, iy) of the box, or −1 where no beam covers it (beyond the range
  // or outside the field of view); its range [m].
  int beam(int ix, int iy) const {
    const int k = beam_[index(ix, iy)];
    return k == beams_ ? -1 : k;
  }
  double range(int ix, int iy) const { return range_[index(ix, iy)]; }
  // From cell (ix, iy) on along its row: the beams (the beam count where none) and the ranges.
  const int* beam_row(int ix, int iy) const { return &beam_[index(ix, iy)]; }
  const double* range_row(int ix, int iy) const { return &range_[index(ix, iy)]; }

 private:
  std::size_t index(int ix, int iy) const {
    return static_cast<std::size_t>(iy - box_.iy0) * (box_.ix1 - box_.ix0 + 1) + (ix - box_.ix0);
  }
  CellBox box_;
  int beams_{0};
  std::vector<int> beam_;
  std::vector<double> range_;
};
// The scan of `region` with cells computed beforehand for a box that holds it.
OccupancyGrid simulate_lidar(const World& world, const Pose2& vehicle, const LidarCells& cells,
                             const GridSpec& spec, const LidarParams& p, std::uint64_t seed,
                             const CellBox& region);

// The range of every beam (index 0 at −fov/2), before noise; INFINITY where nothing is hit.
// `seen`, when given, is set per obstacle: 1 where some beam hits it first, within range.
std::vector<double> cast_beams(const World& world, const Pose2& vehicle, const LidarParams& p,
                               std::vector<char>* seen = nullptr);
// The same with the range noise `seed` drives: one scan.
std::vector<double> scan_ranges(const World& world, const Pose2& vehicle, const LidarParams& p,
                                std::uint64_t seed, std::vector<char>* seen = nullptr);
// The grid of one scan's ranges, inside `region` (simulate_lidar: a scan, then this).
OccupancyGrid lidar_grid(const std::vector<double>& ranges, const LidarCells& cells,
                         const GridSpec& spec, const LidarParams& p, const CellBox& region);

}  // namespace tentacles
