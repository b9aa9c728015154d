#include "tentacles/formats/scenario_reader.hpp"

#include <set>

#include "tentacles/base/data_root.hpp"
#include "tentacles/base/error.hpp"
#include "tentacles/base/io.hpp"
#include "tentacles/base/json_reader.hpp"
#include "tentacles/formats/commonroad.hpp"
#include "tentacles/formats/commonroad_vehicle.hpp"
#include "tentacles/formats/config_json.hpp"
#include "tentacles/formats/track_csv.hpp"
#include "tentacles/perception/ros_map.hpp"

namespace tentacles {

using nlohmann::json;

namespace {

// What one scenario file's readers share: its name, folder and data root.
struct Source {
  const std::string& name;
  const std::filesystem::path& base_dir;
  const std::string& data_root_flag;
  JsonReader r{name};

  // A dataset file named in the scenario: beside the scenario, else under the data root.
  std::filesystem::path data_file(const json& v, const std::string& ptr) const {
    const std::string rel = r.string(v, ptr);
    std::filesystem::path p = rel;
    if (p.is_relative()) {
      const std::filesystem::path local = base_dir / p;
      p = std::filesystem::exists(local) ? local : data_root(data_root_flag) / rel;
    }
    if (!std::filesystem::exists(p))
      bad_json(name, ptr, v,
               "not found beside the scenario nor under the data root " +
                   data_root(data_root_flag).string());
    return p;
  }
};

// "widths": a [left, right] pair per point, or one "width_left" / "width_right" for all.
void read_widths(const Source& src, const json& rd, Road& road) {
  const JsonReader& r = src.r;
  const std::size_t n = road.centerline.size();
  if (rd.contains("widths")) {
    if (rd.contains("width_left") || rd.contains("width_right"))
      bad_json(src.name, "/road/widths", rd["widths"],
               "give either widths or width_left/width_right");
    const std::vector<Vec2> w = r.points(rd["widths"], "/road/widths", 1);
    if (w.size() != n)
      bad_json(src.name, "/road/widths", json(w.size()),
               "needs one [left, right] pair per centerline point (" + std::to_string(n) + ")");
    for (std::size_t i = 0; i < n; ++i) {
      if (!(w[i].x() > 0) || !(w[i].y() > 0))
        bad_json(src.name, "/road/widths/" + std::to_string(i), rd["widths"][i],
                 "widths must be > 0");
      road.width_left.push_back(w[i].x());
      road.width_right.push_back(w[i].y());
    }
    return;
  }
  const double wl =
      rd.contains("width_left") ? r.positive(rd["width_left"], "/road/width_left") : 3.5;
  const double wr =
      rd.contains("width_right") ? r.positive(rd["width_right"], "/road/width_right") : 3.5;
  road.width_left.assign(n, wl);
  road.width_right.assign(n, wr);
}

Road read_road(const Source& src, const json& rd) {
  const JsonReader& r = src.r;
  r.keys(rd, "/road", {"centerline", "width_left", "width_right", "widths", "closed", "track_csv"});
  Road road;
  if (rd.contains("track_csv")) {
    if (rd.contains("centerline"))
      bad_json(src.name, "/road/track_csv", rd["track_csv"], "give either centerline or track_csv");
    road = read_track_csv(src.data_file(rd["track_csv"], "/road/track_csv"));
    if (rd.contains("closed") && !r.boolean(rd["closed"], "/road/closed")) road.closed = false;
    return road;
  }
  if (!rd.contains("centerline"))
    bad_json(src.name, "/road", rd, "needs a centerline or a track_csv");
  road.centerline = r.points(rd["centerline"], "/road/centerline", 2);
  read_widths(src, rd, road);
  road.closed = rd.contains("closed") && r.boolean(rd["closed"], "/road/closed");
  for (std::size_t i = 0; i + 1 < road.centerline.size(); ++i)
    if ((road.centerline[i + 1] - road.centerline[i]).norm() < 1e-9)
      bad_json(src.name, "/road/centerline/" + std::to_string(i + 1), rd["centerline"][i + 1],
               "repeats the point before it");
  return road;
}

// A ROS map_server map as the static world: {"yaml": PATH} or {"pgm": PATH, "resolution",
// "origin": [x, y]}; paths beside the scenario or under the data root.
std::shared_ptr<const OccupancyGrid> read_map(const Source& src, const json& mp) {
  const JsonReader& r = src.r;
  r.keys(mp, "/map", {"yaml", "pgm", "resolution", "origin"});
  if (mp.contains("yaml") == mp.contains("pgm"))
    bad_json(src.name, "/map", mp, "give either yaml or pgm");
  const std::string key = mp.contains("yaml") ? "yaml" : "pgm";
  const std::filesystem::path p = src.data_file(mp[key], "/map/" + key);
  if (key == "yaml") return std::make_shared<const OccupancyGrid>(load_ros_map(p));
  if (!mp.contains("resolution") || !mp.contains("origin"))
    bad_json(src.name, "/map", mp, "a pgm map needs resolution and origin");
  const std::vector<Vec2> o = r.points(json::array({mp["origin"]}), "/map/origin", 1);
  return std::make_shared<const OccupancyGrid>(
      load_pgm_map(p, r.positive(mp["resolution"], "/map/resolution"), o[0].x(), o[0].y()));
}

// The shape of one obstacle: circle, rectangle or polygon.
Obstacle read_shape(const Source& src, const json& o, const std::string& ptr) {
  const JsonReader& r = src.r;
  if (!o.is_object() || !o.contains("shape")) bad_json(src.name, ptr, o, "needs a \"shape\"");
  const std::string shape = r.string(o["shape"], ptr + "/shape");
  Obstacle ob;
  if (shape == "circle") {
    r.keys(o, ptr, {"shape", "center", "radius", "velocity", "waypoints"});
    ob.shape = Obstacle::Shape::circle;
    if (!o.contains("center") || !o.contains("radius"))
      bad_json(src.name, ptr, o, "a circle needs center and radius");
    ob.center = r.point(o["center"], ptr + "/center");
    ob.radius = r.positive(o["radius"], ptr + "/radius");
  } else if (shape == "rectangle") {
    r.keys(o, ptr, {"shape", "center", "length", "width", "heading", "velocity", "waypoints"});
    ob.shape = Obstacle::Shape::rectangle;
    if (!o.contains("center") || !o.contains("length") || !o.contains("width"))
      bad_json(src.name, ptr, o, "a rectangle needs center, length and width");
    ob.center = r.point(o["center"], ptr + "/center");
    ob.length = r.positive(o["length"], ptr + "/length");
    ob.width = r.positive(o["width"], ptr + "/width");
    ob.heading = o.contains("heading") ? r.number(o["heading"], ptr + "/heading") : 0.0;
  } else if (shape == "polygon") {
    r.keys(o, ptr, {"shape", "points", "velocity", "waypoints"});
    ob.shape = Obstacle::Shape::polygon;
    if (!o.contains("points")) bad_json(src.name, ptr, o, "a polygon needs points");
    ob.points = r.points(o["points"], ptr + "/points", 3);
    ob.center = ob.points.front();
  } else {
    bad_json(src.name, ptr + "/shape", o["shape"], "must be circle, rectangle or polygon");
  }
  return ob;
}

// An obstacle: its shape and motion (a constant velocity, or timed waypoints [t, x, y]).
Obstacle read_obstacle(const Source& src, const json& o, const std::string& ptr) {
  const JsonReader& r = src.r;
  Obstacle ob = read_shape(src, o, ptr);
  if (o.contains("velocity")) ob.velocity = r.point(o["velocity"], ptr + "/velocity");
  if (!o.contains("waypoints")) return ob;
  const json& w = o["waypoints"];
  if (!w.is_array() || w.size() < 2)
    bad_json(src.name, ptr + "/waypoints", w, "needs at least 2 waypoints [t, x, y]");
  for (std::size_t i = 0; i < w.size(); ++i) {
    const std::string wp = ptr + "/waypoints/" + std::to_string(i);
    if (!w[i].is_array() || w[i].size() != 3) bad_json(src.name, wp, w[i], "must be [t, x, y]");
    ob.waypoints.push_back(
        {r.number(w[i][0], wp + "/0"), r.number(w[i][1], wp + "/1"), r.number(w[i][2], wp + "/2")});
    if (i > 0 && !(ob.waypoints[i][0] > ob.waypoints[i - 1][0]))
      bad_json(src.name, wp + "/0", w[i][0], "times must increase");
  }
  return ob;
}

std::vector<Obstacle> read_obstacles(const Source& src, const json& obs) {
  if (!obs.is_array()) bad_json(src.name, "/obstacles", obs, "must be a list");
  if (obs.size() > 100000)
    bad_json(src.name, "/obstacles", json(obs.size()), "more than 100,000 obstacles");
  std::vector<Obstacle> out;
  for (std::size_t k = 0; k < obs.size(); ++k)
    out.push_back(read_obstacle(src, obs[k], "/obstacles/" + std::to_string(k)));
  return out;
}

// The ego's start: given, or at the start of the reference heading along it.
VehicleState read_ego(const Source& src, const json& j, const ReferencePath& reference) {
  const JsonReader& r = src.r;
  VehicleState ego;
  if (!j.contains("ego")) {
    const Vec2 a = reference.points[0], b = reference.points[1];
    ego.x = a.x();
    ego.y = a.y();
    ego.psi = std::atan2(b.y() - a.y(), b.x() - a.x());
    return ego;
  }
  const json& e = j["ego"];
  r.keys(e, "/ego", {"x", "y", "heading", "speed", "steer"});
  if (e.contains("x")) ego.x = r.number(e["x"], "/ego/x");
  if (e.contains("y")) ego.y = r.number(e["y"], "/ego/y");
  if (e.contains("heading")) ego.psi = r.number(e["heading"], "/ego/heading");
  if (e.contains("speed")) {
    ego.vx = r.non_negative(e["speed"], "/ego/speed");
    if (ego.vx > 30) bad_json(src.name, "/ego/speed", e["speed"], "must be <= 30 m/s");
  }
  if (e.contains("steer")) ego.steer = r.number(e["steer"], "/ego/steer");
  return ego;
}

// The world: a road, a map and obstacles; the reference: given, else the road's centerline.
void read_world(const Source& src, const json& j, Scenario& s) {
  if (j.contains("road")) {
    s.world.has_road = true;
    s.world.road = read_road(src, j["road"]);
  }
  if (j.contains("map")) s.world.map = read_map(src, j["map"]);
  if (j.contains("reference")) {
    s.reference.points = src.r.points(j["reference"], "/reference", 2);
    validate(s.reference, src.name + ": /reference");
  } else if (s.world.has_road) {
    s.reference.points = s.world.road.centerline;
    s.reference_closed = s.world.road.closed;
  } else {
    bad_json(src.name, "", json("(no road)"), "a scenario needs a road or a reference");
  }
  if (j.contains("obstacles")) s.world.obstacles = read_obstacles(src, j["obstacles"]);
}

}  // namespace

Scenario parse_scenario(const std::string& text, const std::string& source, SimConfig& config,
                        const std::filesystem::path& base_dir, const std::string& data_root_flag) {
  const json j = parse_json_strict(text, source);
  const Source src{source, base_dir, data_root_flag};
  const JsonReader& r = src.r;
  std::set<std::string> keys{"name", "description",  "provenance",   "duration",
                             "road", "map",          "reference",    "obstacles",
                             "ego",  "target_speed", "goal_distance"};
  keys.insert(config_sections().begin(), config_sections().end());
  r.keys(j, "", keys);
  // "provenance" (how a generated file was made) is kept for the reader, not used.
  if (j.contains("provenance") && !j["provenance"].is_object())
    bad_json(source, "/provenance", j["provenance"], "must be an object");
  Scenario s;
  s.source = source;
  s.name = j.contains("name") ? r.string(j["name"], "/name")
                              : std::filesystem::path(source).stem().string();
  if (j.contains("duration")) {
    s.duration = r.positive(j["duration"], "/duration");
    if (s.duration > 36000) bad_json(source, "/duration", j["duration"], "must be <= 36000 s");
  }
  read_world(src, j, s);
  s.ego = read_ego(src, j, s.reference);
  s.target_speed =
      j.contains("target_speed") ? r.non_negative(j["target_speed"], "/target_speed") : s.ego.vx;
  if (s.target_speed > 30)
    bad_json(source, "/target_speed", j["target_speed"], "must be <= 30 m/s");
  if (j.contains("goal_distance"))
    s.goal_distance = r.positive(j["goal_distance"], "/goal_distance");
  apply_sections(j, "", source, config);
  try {
    validate(s.world);
    validate(config);
  } catch (const InputError& e) {
    throw InputError(source + ": " + e.what());
  }
  return s;
}

void read_params_file(const std::string& path, ScenarioLoad& load) {
  const std::string text = read_file(path, std::size_t(1) << 24);
  if (text.empty()) throw InputError(path + ": empty file");
  read_params_text(text, path, load);
}

void read_params_text(const std::string& text, const std::string& path, ScenarioLoad& load) {
  json j = parse_json_strict(text, path);
  std::set<std::string> keys = config_sections();
  keys.insert("provenance");  // how the file was made (tune's best_params.json), not applied
  JsonReader{path}.keys(j, "", keys);
  j.erase("provenance");
  SimConfig probe;  // refuses unknown fields and bad values now, before any run
  apply_sections(j, "", path, probe);
  load.params_file = path;
  load.params = std::move(j);
}

namespace {

// The fan drawn for the car that drives: the curvatures tan(δ)/ℓ from its wheelbase and steering
// limit, and the circular families' zone, 2 × vehicle width (von Hundelshausen 2008), from its
// width. A params file may still set any of them.
void fit_fan(SimConfig& config) {
  config.fan.vehicle_width = config.vehicle.width;
  config.fan.wheelbase = config.vehicle.wheelbase();
  config.fan.steer_max = config.vehicle.steer_max;
}

}  // namespace

Scenario load_scenario(const std::filesystem::path& path, SimConfig& config,
                       const ScenarioLoad& load) {
  Scenario s;
  if (path.extension() == ".xml") {
    s = load_commonroad(path);
    // Recorded traffic does not react to the ego: predict it, from its present state only.
    config.prediction.enabled = true;
    config.prediction.model = PredictionModel::lane_following;
    config.prediction.gate = PredictionGate::reach;
    // The benchmark's car, unless a params file names another type (0: the project's own car).
    const VehicleParams own = config.vehicle;
    const FanParams own_fan = config.fan;
    config.vehicle = commonroad_vehicle(kCommonRoadVehicleType, own);
    fit_fan(config);
    apply_params(load, path.string(), config);
    if (config.vehicle.commonroad_type != kCommonRoadVehicleType) {
      const int type = config.vehicle.commonroad_type;
      config.vehicle = type == 0 ? own : commonroad_vehicle(type, own);
      config.fan = own_fan;
      if (type != 0) fit_fan(config);
      apply_params(load, path.string(), config);
    }
    return s;
  }
  const std::string text = read_file(path, std::size_t(1) << 28);
  if (text.empty()) throw InputError(path.string() + ": empty file");
  s = parse_scenario(text, path.string(), config, path.parent_path(), load.data_root);
  apply_params(load, path.string(), config);
  return s;
}

void apply_params(const ScenarioLoad& load, const std::string& scenario, SimConfig& config) {
  if (load.params.is_null()) return;
  apply_sections(load.params, "", load.params_file, config);
  try {
    validate(config);
  } catch (const InputError& e) {
    throw InputError(load.params_file + " on " + scenario + ": " + e.what());
  }
}

}  // namespace tentacles
