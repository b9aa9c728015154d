// Real point clouds: the readers of the two formats and the parameters of their ground model.
#include "tentacles/perception/point_cloud.hpp"

#include <cmath>
#include <cstring>

#include "tentacles/base/error.hpp"
#include "tentacles/base/io.hpp"

namespace tentacles {

PointCloud read_point_cloud(const std::filesystem::path& path, CloudFormat format) {
  const std::size_t stride = format == CloudFormat::kitti ? 4 : 5;
  const std::size_t point_bytes = stride * sizeof(float);
  const std::string data = read_file(path, std::size_t(1) << 30);
  if (data.empty()) throw InputError(path.string() + ": empty point cloud");
  if (data.size() % point_bytes != 0)
    throw InputError(path.string() + ": size " + std::to_string(data.size()) +
                     " bytes is not a whole number of " + std::to_string(point_bytes) +
                     "-byte points (" + (format == CloudFormat::kitti ? "kitti" : "nuscenes") +
                     "); truncated or wrong --format?");
  const std::size_t n = data.size() / point_bytes;
  PointCloud cloud;
  cloud.x.resize(n);
  cloud.y.resize(n);
  cloud.z.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    float v[3];
    std::memcpy(v, data.data() + i * point_bytes, sizeof v);
    for (int c = 0; c < 3; ++c)
      if (!std::isfinite(v[c]))
        throw InputError(path.string() + ": point " + std::to_string(i) + " coordinate " +
                         "xyz"[c] + " = " + show(v[c]) + " is not finite");
    if (format == CloudFormat::nuscenes) {  // sensor x right, y forward → x forward, y left
      cloud.x[i] = v[1];
      cloud.y[i] = -v[0];
    } else {
      cloud.x[i] = v[0];
      cloud.y[i] = v[1];
    }
    cloud.z[i] = v[2];
  }
  return cloud;
}

void write_kitti_cloud(const std::filesystem::path& path, const PointCloud& cloud) {
  std::string data(cloud.x.size() * 4 * sizeof(float), '\0');
  for (std::size_t i = 0; i < cloud.x.size(); ++i) {
    const float v[4] = {cloud.x[i], cloud.y[i], cloud.z[i], 0.0f};
    std::memcpy(data.data() + i * sizeof v, v, sizeof v);
  }
  write_file_atomic(path, data);
}

CloudParams default_cloud_params(CloudFormat format) {
  CloudParams p;
  if (format == CloudFormat::nuscenes) p.sensor_height = 1.84;
  return p;
}

const FieldTable<CloudParams>& cloud_fields() {
  using P = CloudParams;
  using R = Rule;
  static const FieldTable<P> t{
      "cloud",
      {field("sensor_height", &P::sensor_height, "m", "above the ground", R::positive()),
       field("ground_model", &P::ground_model, "",
             "zones: a plane per region of concentric zones; local: a ground line per azimuth "
             "sector; flat: a plane under the sensor"),
       field("ground_sectors", &P::ground_sectors, "", "azimuth sectors of the fine polar cells",
             R::range(1, 36000)),
       field("ground_bin", &P::ground_bin, "m", "range bins of a sector", R::range(0.05, 100)),
       field("ground_max_slope", &P::ground_max_slope, "", "steepest ground line, rise over run",
             R::range(0, 10)),
       field("ground_tolerance", &P::ground_tolerance, "m",
             "a bin's lowest return this far off the ground line is ground", R::range(0, 10)),
       field("ground_slope_change", &P::ground_slope_change, "m/m",
             "more tolerance per metre between ground returns", R::range(0, 10)),
       field("zone_min_range", &P::zone_min_range, "m",
             "zones: nearer returns are the car and its echoes", R::range(0, 100)),
       field("zone_max_range", &P::zone_max_range, "m", "zones: the outer edge of the last zone",
             R::range(1, kGroundReach)),
       field("zone_seed_margin", &P::zone_seed_margin, "m",
             "zones: seeds lie this far above a region's lowest candidates", R::range(0, 10)),
       field("zone_plane_distance", &P::zone_plane_distance, "m",
             "zones: returns within this of their region's plane are ground", R::range(0.001, 10)),
       field("obstacle_min_height", &P::obstacle_min_height, "m",
             "above the local ground: lower returns are ground", R::non_negative()),
       field("obstacle_max_height", &P::obstacle_max_height, "m",
             "above ground: higher returns are ignored"),
       field("mount_x", &P::mount_x, "m", "sensor ahead of the centre of gravity"),
       field("mount_y", &P::mount_y, "m", "sensor left of the centre of gravity"),
       field("blind_radius", &P::blind_radius, "m", "free radius around the sensor",
             R::non_negative()),
       field("unobserved_free", &P::unobserved_free, "",
             "cells no ray reached are free, not unknown"),
       field("self_half_length", &P::self_half_length, "m", "ego returns dropped within",
             R::non_negative()),
       field("self_half_width", &P::self_half_width, "m", "ego returns dropped within",
             R::non_negative()),
       field("free_space_bins", &P::free_space_bins, "", "azimuth bins of free space, over 360 deg",
             R::range(1, 30000))}};
  return t;
}

void validate(const CloudParams& p) {
  check_fields(cloud_fields(), p);
  if (!(p.obstacle_max_height > p.obstacle_min_height))
    fail_value("cloud obstacle_max_height", p.obstacle_max_height,
               "must be > obstacle_min_height = " + show(p.obstacle_min_height));
  if (!(p.zone_max_range > p.zone_min_range))
    fail_value("cloud zone_max_range", p.zone_max_range,
               "must be > zone_min_range = " + show(p.zone_min_range));
  // The local model's polar grid: sectors × range bins over its reach.
  const double polar = p.ground_sectors * std::ceil(kGroundReach / p.ground_bin);
  if (polar > 2e7)
    fail_value("cloud ground_sectors", p.ground_sectors,
               "with ground_bin = " + show(p.ground_bin) + " gives " + show(polar) +
                   " polar cells over " + show(kGroundReach) + " m, more than 2e7");
}

}  // namespace tentacles
