// ROS map_server maps: a YAML file (image, resolution, origin [x, y, yaw] of the lower-left pixel,
// negate, occupied_thresh, free_thresh, mode: trinary) and its PGM or PNG image.
#pragma once

#include <cstdint>
#include <filesystem>
#include <vector>

#include "tentacles/perception/grid.hpp"

namespace tentacles {

// A grey image, row 0 at the top, as read: pixel i is scaled(values[i]) = values[i] · 255/maxval
// in [0, 255].
struct GreyImage {
  int width{0}, height{0};
  int maxval{255};                    // the PGM's maxval; 255 for PNG
  std::vector<std::uint16_t> values;  // row-major, row 0 at the top, each <= maxval
  double scaled(std::uint16_t value) const { return static_cast<double>(value) * (255.0 / maxval); }
};

// PGM (P2/P5, 8 or 16 bit) or PNG (any colour type, converted to grey). Throws InputError naming
// the file on anything malformed, truncated or too large.
GreyImage read_grey_image(const std::filesystem::path& path);

// The map as a grid at the map's own resolution, in the map frame, which `tentacles plan` takes
// as the vehicle frame. Trinary interpretation: p = (255 − pixel)/255 (pixel/255 when negate),
// p > occupied_thresh occupied, p < free_thresh free, else unknown.
OccupancyGrid load_ros_map(const std::filesystem::path& yaml_path);

// A PGM image alone, as for the Willow Garage map, at a given resolution with its lower-left
// corner at (origin_x, origin_y) and map_server's default thresholds.
OccupancyGrid load_pgm_map(const std::filesystem::path& image_path, double resolution,
                           double origin_x, double origin_y);

// Writes the grid as a map_server map: YAML_PATH and a binary PGM beside it (free 254,
// occupied 0, unknown 205, the values map_saver uses), atomically.
void write_ros_map(const OccupancyGrid& grid, const std::filesystem::path& yaml_path);

}  // namespace tentacles
