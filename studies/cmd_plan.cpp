// tentacles plan: one planning cycle on a ROS map or a real point cloud.
#include <cstdio>
#include <iostream>
#include <memory>

#include "commands.hpp"
#include "field_flags.hpp"
#include "run_output.hpp"
#include "tentacles/agent/agent.hpp"
#include "tentacles/base/error.hpp"
#include "tentacles/base/io.hpp"
#include "tentacles/base/provenance.hpp"
#include "tentacles/formats/config_json.hpp"
#include "tentacles/formats/json_io.hpp"
#include "tentacles/formats/scenario_reader.hpp"
#include "tentacles/geometry/reference_path.hpp"
#include "tentacles/perception/ground.hpp"
#include "tentacles/perception/point_cloud.hpp"
#include "tentacles/perception/ros_map.hpp"
#include "tentacles/planner/planner.hpp"

namespace tentacles::cli {

namespace {

struct PlanOptions {
  std::string grid, pointcloud, save_grid, save_labels, figure, camera, format{"kitti"}, reference,
      family{"clothoid"}, engine{"reference"}, off_bin{"exact"}, speed_mode{"constant"};
  int threads{1};
  double speed{0.0}, steer{0.0};
  int grid_size{800};
  double resolution{0.25};
  bool json{false};
  FanParams fan;
  PlannerParams planner;
  CloudParams cloud;
  std::vector<double> region;           // --region x0 x1 y0 y1: cells counted there
  std::string params_file;              // --params: its fan and planner sections
  CLI::Option* sensor_height{nullptr};  // unset: the format's height
  std::map<std::string, CLI::Option*> fan_flags, planner_flags;
};

void add_plan_options(CLI::App& cmd, PlanOptions& o) {
  auto* grid_opt =
      cmd.add_option("--grid", o.grid, "ROS map_server YAML; the map frame is the vehicle frame");
  auto* cloud_opt =
      cmd.add_option("--pointcloud", o.pointcloud, "KITTI .bin or nuScenes .pcd.bin point cloud");
  grid_opt->excludes(cloud_opt);
  cmd.add_option("--format", o.format, "point cloud format: " + enum_help<CloudFormat>())
      ->capture_default_str();
  cmd.add_option("--grid-size", o.grid_size, "ego grid cells per side, point clouds")
      ->capture_default_str();
  cmd.add_option("--resolution", o.resolution, "ego grid cell size [m], point clouds")
      ->capture_default_str();
  cmd.add_option("--speed", o.speed, "vehicle speed v [m/s]")->required();
  cmd.add_option("--steer", o.steer, "current steering angle [rad]")->capture_default_str();
  cmd.add_option("--family", o.family, enum_help<Family>())->capture_default_str();
  cmd.add_option("--reference", o.reference,
                 "reference trajectory CSV (x,y per line); default y = 0");
  cmd.add_option("--engine", o.engine, enum_help<Engine>())->capture_default_str();
  cmd.add_option("--threads", o.threads, "OpenMP threads of the fast engine")
      ->capture_default_str();
  cmd.add_option("--off-bin", o.off_bin,
                 "table engines between bin centres: " + enum_help<OffBin>())
      ->capture_default_str();
  cmd.add_option(
         "--speed-mode", o.speed_mode,
         "the agent's speed policy, " + enum_help<SpeedMode>() +
             ": the paper's (this cycle at --speed), or the closed loop's (which plans lower "
             "speeds where nothing is navigable)")
      ->check(CLI::IsMember(enum_choices<SpeedMode>()))
      ->capture_default_str();
  cmd.add_flag("--json", o.json, "print one JSON object");
  cmd.add_option("--save-grid", o.save_grid, "also write the ego grid as a map_server YAML + PGM");
  cmd.add_option("--save-labels", o.save_labels,
                 "with --pointcloud: also write each return's class and height above the ground "
                 "model's ground, one CSV row per point in the cloud's order");
  cmd.add_option("--figure", o.figure,
                 "also draw the grid, the fan and the chosen tentacle's zone (PNG), like Fig. 10");
  cmd.add_option("--camera", o.camera, "with --figure: a camera image to show beside the grid");
  cmd.add_option("--region", o.region,
                 "X0 X1 Y0 Y1 [m]: count the grid's occupied, free and unknown cells whose centres "
                 "lie in this box of the vehicle frame (--json)")
      ->expected(4);
  o.fan_flags = add_field_flags(cmd, fan_fields(), o.fan);
  o.planner_flags = add_field_flags(cmd, planner_fields(), o.planner);
  cmd.add_option("--params", o.params_file,
                 "params file: its fan and planner sections (flags given here still win)");
  // Point clouds: the ground and obstacle model (the sensor height defaults by format).
  o.sensor_height = add_field_flags(cmd, cloud_fields(), o.cloud).at("sensor_height");
}

// The ego grid: the map, or the point cloud (kept in `cloud`) through the cloud parameters `cp`
// (as used).
OccupancyGrid input_grid(const PlanOptions& o, CloudParams& cp, PointCloud& cloud) {
  if (!o.grid.empty()) return load_ros_map(o.grid);
  const CloudFormat format = parse_cloud_format(o.format);
  if (o.sensor_height->count() == 0) cp.sensor_height = default_cloud_params(format).sensor_height;
  if (o.grid_size < 1 || o.grid_size > 8192)
    fail_value("grid-size", o.grid_size, "must be in [1, 8192]");
  require_positive("resolution", o.resolution);
  cloud = read_point_cloud(o.pointcloud, format);
  return cloud_to_grid(cloud, GridSpec::ego_centred(o.grid_size, o.grid_size, o.resolution), cp);
}

// Each return's class (ground, low, obstacle, overhang, ego) and height [m] above the ground
// model's ground, one row per point in the cloud's order.
void write_labels(const std::filesystem::path& path, const PointCloud& cloud,
                  const CloudParams& cp) {
  const GroundSegmentation seg = segment_ground(cloud, cp);
  std::string out = "class,height\n";
  out.reserve(out.size() + 24 * seg.label.size());
  char row[64];
  for (std::size_t i = 0; i < seg.label.size(); ++i) {
    std::snprintf(row, sizeof row, "%s,%.4f\n", to_string(seg.label[i]).c_str(), seg.height[i]);
    out += row;
  }
  write_file_atomic(path, out);
}

// The cells of each state whose centres lie in the box [x0, x1] × [y0, y1].
nlohmann::json region_counts(const OccupancyGrid& g, const std::vector<double>& box) {
  if (!(box[0] < box[1] && box[2] < box[3]))
    throw InputError("region = " + show(box[0]) + " " + show(box[1]) + " " + show(box[2]) + " " +
                     show(box[3]) + " must be X0 < X1 and Y0 < Y1");
  std::size_t n[3] = {0, 0, 0};
  for (int iy = 0; iy < g.spec.ny; ++iy)
    for (int ix = 0; ix < g.spec.nx; ++ix) {
      const double x = g.spec.centre_x(ix), y = g.spec.centre_y(iy);
      if (x >= box[0] && x <= box[1] && y >= box[2] && y <= box[3])
        ++n[static_cast<int>(g.at(ix, iy))];
    }
  return {{"box", box}, {"free", n[0]}, {"occupied", n[1]}, {"unknown", n[2]}};
}

// The returns in the figure's reach, in the vehicle frame, with their class.
nlohmann::json labelled_returns(const PointCloud& cloud, const CloudParams& cp) {
  const GroundSegmentation seg = segment_ground(cloud, cp);
  nlohmann::json points = nlohmann::json::array();
  for (std::size_t i = 0; i < cloud.x.size(); ++i)
    if (seg.range[i] <= 80.0f)
      points.push_back(
          {cloud.x[i] + cp.mount_x, cloud.y[i] + cp.mount_y, static_cast<int>(seg.label[i])});
  return {{"ground_model", to_string(cp.ground_model)}, {"points", std::move(points)}};
}

// The agent's command: steering and speed, and what bound each.
nlohmann::json command_json(const Command& c, const AgentRecord& r) {
  return {{"steer", c.steer},
          {"steer_reason", to_string(c.steer_reason)},
          {"speed", c.v_cmd},
          {"speed_reason", to_string(c.speed_reason)},
          {"speed_target", r.speed.speed},
          {"brake", c.brake},
          {"searched", r.searched}};
}

// The decision as one JSON object, with the inputs and the resolved configuration.
void print_json(const PlanOptions& o, const Agent& agent, const Command& cmd,
                const EngineConfig& ec, const OccupancyGrid& grid, const CloudParams& cp) {
  const GridSpec& spec = grid.spec;
  const Planner& planner = agent.planner();
  nlohmann::json j = decision_json(planner.fan(), agent.record().decision, to_string(ec.engine));
  j["command"] = command_json(cmd, agent.record());
  j["grid_cells"] = {{"free", grid.count(Cell::free)},
                     {"occupied", grid.count(Cell::occupied)},
                     {"unknown", grid.count(Cell::unknown)}};
  if (!o.region.empty()) j["region"] = region_counts(grid, o.region);
  const bool cloud = o.grid.empty();
  nlohmann::json config = {{"input", cloud ? o.pointcloud : o.grid},
                           {"family", to_string(planner.fan().family)},
                           {"engine", to_string(ec.engine)},
                           {"off_bin", to_string(ec.off_bin)},
                           {"speed", o.speed},
                           {"speed_mode", o.speed_mode},
                           {"steer", o.steer},
                           {"reference", o.reference.empty() ? "y = 0" : o.reference},
                           {"grid", grid_spec_json(spec)},
                           {"fan", fan_params_json(o.fan)},
                           {"planner", planner_params_json(o.planner)}};
  if (cloud) {
    config["cloud"] = cloud_params_json(cp);
    config["cloud"]["format"] = o.format;
  }
  j["provenance"] = provenance(o.threads, 0, config);
  std::cout << j.dump() << "\n";
}

// The decision as a table, one row per tentacle, and the command.
void print_table(const Fan& fan, const Decision& d, const Command& cmd) {
  std::printf("%s fan at v = %.3f m/s, steer = %.4f rad: Lc = %.2f m, dc = %.3f m\n",
              to_string(fan.family).c_str(), fan.speed, fan.steer, fan.collision_distance, fan.dc);
  std::printf("selected tentacle %d%s", d.selected,
              d.fallback ? " (FALLBACK: nothing navigable)" : "");
  if (d.fallback)
    std::printf(", brake at %.2f m/s^2%s", d.deceleration,
                d.deceleration_capped ? " (capped)" : "");
  std::printf("\n%5s %4s %10s %9s %9s %9s %9s\n", "index", "nav", "obst [m]", "clear", "curv",
              "traj", "combined");
  for (const TentacleRecord& r : d.records) {
    char dist[32] = "-";
    if (r.obstacle_distance) std::snprintf(dist, sizeof dist, "%.2f", *r.obstacle_distance);
    std::printf("%5d %4s %10s %9.4f %9.4f %9.4f %9.4f%s\n", r.index, r.navigable ? "yes" : "no",
                dist, r.clearance, r.curvature, r.trajectory, r.combined,
                r.index == d.selected ? "  <" : "");
  }
  std::printf("command: steer %.4f rad, speed %.3f m/s (%s), brake %.2f m/s^2\n", cmd.steer,
              cmd.v_cmd, to_string(cmd.speed_reason).c_str(), cmd.brake);
}

// The params file's fan and planner sections, under the flags given on the command line.
void apply_params_file(PlanOptions& o) {
  if (o.params_file.empty()) return;
  ScenarioLoad load;
  read_params_file(o.params_file, load);
  SimConfig file;
  file.fan = o.fan;
  file.planner = o.planner;
  apply_sections(load.params, "", o.params_file, file);
  take_unflagged(fan_fields(), o.fan_flags, file.fan, o.fan);
  take_unflagged(planner_fields(), o.planner_flags, file.planner, o.planner);
}

int run_plan(PlanOptions& o) {
  if (o.grid.empty() && o.pointcloud.empty())
    throw InputError("plan needs --grid MAP.yaml or --pointcloud FILE");
  if (!o.save_labels.empty() && o.pointcloud.empty())
    throw InputError("save-labels needs --pointcloud FILE: a map has no returns to label");
  apply_params_file(o);
  const Family family = parse_family(o.family);
  EngineConfig ec;
  ec.engine = parse_engine(o.engine);
  ec.threads = o.threads;
  ec.off_bin = parse_off_bin(o.off_bin);
  validate(o.planner);
  const ReferencePath ref =
      o.reference.empty() ? ReferencePath::x_axis() : read_reference_csv(o.reference);
  CloudParams cp = o.cloud;
  PointCloud cloud;
  const OccupancyGrid grid = input_grid(o, cp, cloud);
  if (!o.region.empty()) (void)region_counts(grid, o.region);  // refused before any output
  if (!o.save_grid.empty()) write_ros_map(grid, o.save_grid);
  if (!o.save_labels.empty()) write_labels(o.save_labels, cloud, cp);
  // One agent step on the grid: the car at the origin, at the speed and steering given, the
  // reference in its frame, no objects but the grid's cells.
  validate_state(o.fan, o.speed, o.steer);  // the agent clamps to the fan's limits: refuse first
  AgentParams ap;
  ap.family = family;
  ap.engine = ec;
  ap.fan = o.fan;
  ap.planner = o.planner;
  ap.speed.mode = parse_enum<SpeedMode>(o.speed_mode, "speed-mode");
  Mission mission;
  mission.reference = ref;
  mission.target_speed = o.speed;
  Agent agent(ap, mission, grid.spec);
  FixedGrid source(grid);
  Observation obs;
  obs.ego.vx = o.speed;
  obs.ego.steer = o.steer;
  obs.grid = &source;
  const Command cmd = agent.step(obs);
  const Planner& planner = agent.planner();
  const Decision& d = agent.record().decision;
  if (!o.figure.empty()) {
    if (!o.camera.empty() && !std::filesystem::exists(o.camera))
      throw InputError(o.camera + ": file not found");
    studies::write_plan_figure(o.figure, grid, planner.fan(), d,
                               o.grid.empty() ? o.pointcloud : o.grid, o.camera,
                               o.grid.empty() ? labelled_returns(cloud, cp) : nlohmann::json());
  }
  if (o.json)
    print_json(o, agent, cmd, ec, grid, cp);
  else
    print_table(planner.fan(), d, cmd);
  return 0;
}

}  // namespace

Subcommand add_plan(CLI::App& app) {
  auto o = std::make_shared<PlanOptions>();
  CLI::App* cmd = app.add_subcommand("plan", "Plan one cycle on a ROS map or a point cloud");
  add_plan_options(*cmd, *o);
  return {cmd, [o] { return run_plan(*o); }};
}

}  // namespace tentacles::cli
