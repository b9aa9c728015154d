#include "tentacles/scenario_io.hpp"

#include <cmath>
#include <functional>
#include <set>

#include "tentacles/commonroad.hpp"
#include "tentacles/csv.hpp"
#include "tentacles/data_root.hpp"
#include "tentacles/error.hpp"
#include "tentacles/io.hpp"
#include "tentacles/json_io.hpp"
#include "tentacles/ros_map.hpp"

namespace tentacles {

using nlohmann::json;

namespace {

// Errors: "FILE: /json/pointer = value: what is wrong".
[[noreturn]] void bad(const std::string& source, const std::string& ptr, const json& value,
                      const std::string& what) {
  std::string v = value.dump();
  if (v.size() > 80) v = v.substr(0, 77) + "...";
  throw InputError(source + ": " + (ptr.empty() ? "/" : ptr) + " = " + v + ": " + what);
}

struct Reader {
  const std::string& source;

  void keys(const json& j, const std::string& ptr, const std::set<std::string>& allowed) const {
    if (!j.is_object()) bad(source, ptr, j, "must be an object");
    for (const auto& [k, v] : j.items())
      if (!allowed.count(k)) bad(source, ptr + "/" + k, v, "unknown key");
  }
  double number(const json& j, const std::string& ptr) const {
    if (!j.is_number()) bad(source, ptr, j, "must be a number");
    const double v = j.get<double>();
    if (!std::isfinite(v)) bad(source, ptr, j, "must be finite");
    return v;
  }
  double positive(const json& j, const std::string& ptr) const {
    const double v = number(j, ptr);
    if (!(v > 0)) bad(source, ptr, j, "must be > 0");
    return v;
  }
  double non_negative(const json& j, const std::string& ptr) const {
    const double v = number(j, ptr);
    if (!(v >= 0)) bad(source, ptr, j, "must be >= 0");
    return v;
  }
  Vec2 point(const json& j, const std::string& ptr) const {
    if (!j.is_array() || j.size() != 2) bad(source, ptr, j, "must be a point [x, y]");
    return {number(j[0], ptr + "/0"), number(j[1], ptr + "/1")};
  }
  std::vector<Vec2> points(const json& j, const std::string& ptr, std::size_t min_count) const {
    if (!j.is_array()) bad(source, ptr, j, "must be a list of points");
    if (j.size() < min_count)
      bad(source, ptr, j, "needs at least " + std::to_string(min_count) + " points");
    if (j.size() > kMaxPolylinePoints)
      bad(source, ptr, json(j.size()),
          "more than " + std::to_string(kMaxPolylinePoints) + " points");
    std::vector<Vec2> out;
    out.reserve(j.size());
    for (std::size_t i = 0; i < j.size(); ++i)
      out.push_back(point(j[i], ptr + "/" + std::to_string(i)));
    return out;
  }
  bool boolean(const json& j, const std::string& ptr) const {
    if (!j.is_boolean()) bad(source, ptr, j, "must be true or false");
    return j.get<bool>();
  }
  std::string string(const json& j, const std::string& ptr) const {
    if (!j.is_string()) bad(source, ptr, j, "must be a string");
    return j.get<std::string>();
  }
  int integer(const json& j, const std::string& ptr) const {
    if (!j.is_number_integer()) bad(source, ptr, j, "must be an integer");
    const auto v = j.get<long long>();
    if (v < -1'000'000'000LL || v > 1'000'000'000LL) bad(source, ptr, j, "out of range");
    return static_cast<int>(v);
  }
};

// The override tables: name → member. Every tunable number of a struct is reachable by name.
template <typename T>
struct Field {
  const char* name;
  std::function<void(const Reader&, const json&, const std::string&, T&)> set;
};

template <typename T>
Field<T> num(const char* name, double T::*member) {
  return {name, [member](const Reader& r, const json& j, const std::string& ptr, T& t) {
            t.*member = r.number(j, ptr);
          }};
}

template <typename T>
void apply(const std::vector<Field<T>>& fields, const json& j, const std::string& ptr,
           const std::string& source, T& t) {
  const Reader r{source};
  if (!j.is_object()) bad(source, ptr, j, "must be an object");
  for (const auto& item : j.items()) {
    const std::string& k = item.key();
    const json& v = item.value();
    const auto it =
        std::find_if(fields.begin(), fields.end(), [&](const Field<T>& f) { return k == f.name; });
    if (it == fields.end()) bad(source, ptr + "/" + k, v, "unknown key");
    it->set(r, v, ptr + "/" + k, t);
  }
}

}  // namespace

json parse_json_strict(const std::string& text, const std::string& source) {
  std::vector<std::set<std::string>> stack;
  std::string duplicate;
  int depth_of_duplicate = -1;
  const json::parser_callback_t cb = [&](int depth, json::parse_event_t event, json& parsed) {
    if (event == json::parse_event_t::object_start)
      stack.emplace_back();
    else if (event == json::parse_event_t::object_end) {
      if (!stack.empty()) stack.pop_back();
    } else if (event == json::parse_event_t::key && !stack.empty() && duplicate.empty()) {
      const std::string k = parsed.get<std::string>();
      if (!stack.back().insert(k).second) {
        duplicate = k;
        depth_of_duplicate = depth;
      }
    }
    return true;
  };
  // Nesting deeper than any scenario needs is refused before parsing (the parser recurses).
  constexpr int kMaxDepth = 64;
  int depth = 0;
  bool in_string = false, escaped = false;
  for (std::size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (in_string) {
      escaped = !escaped && c == '\\';
      if (c == '"' && !escaped) in_string = false;
      if (c != '\\') escaped = false;
      continue;
    }
    if (c == '"') in_string = true;
    if (c == '[' || c == '{') {
      if (++depth > kMaxDepth)
        throw InputError(source + ": malformed JSON: nesting deeper than " +
                         std::to_string(kMaxDepth) + " levels at byte " + std::to_string(i + 1));
    } else if (c == ']' || c == '}') {
      --depth;
    }
  }
  json j;
  try {
    j = json::parse(text, cb);
  } catch (const json::exception& e) {  // syntax, number overflow (1e999), invalid UTF-8, ...
    throw InputError(source + ": malformed JSON: " + printable(e.what()));
  }
  if (!duplicate.empty())
    throw InputError(source + ": duplicate key '" + duplicate + "' (object at depth " +
                     std::to_string(depth_of_duplicate) + ")");
  return j;
}

void apply_overrides(const json& j, const std::string& ptr, const std::string& source,
                     FanParams& p) {
  static const std::vector<Field<FanParams>> f = {
      {"count", [](const Reader& r, const json& v, const std::string& q,
                   FanParams& t) { t.count = r.integer(v, q); }},
      num("t0", &FanParams::t0),
      num("L0", &FanParams::L0),
      num("low_speed_length", &FanParams::low_speed_length),
      num("wheelbase", &FanParams::wheelbase),
      num("vehicle_width", &FanParams::vehicle_width),
      num("steer_max", &FanParams::steer_max),
      num("lateral_accel_max", &FanParams::lateral_accel_max),
      num("comfort_decel_max", &FanParams::comfort_decel_max),
      num("collision_distance_min", &FanParams::collision_distance_min),
      num("circular_dc_factor", &FanParams::circular_dc_factor),
      num("speed_max", &FanParams::speed_max),
      num("dc_scale", &FanParams::dc_scale),
      num("lc_scale", &FanParams::lc_scale)};
  apply(f, j, ptr, source, p);
}

void apply_overrides(const json& j, const std::string& ptr, const std::string& source,
                     PlannerParams& p) {
  static const std::vector<Field<PlannerParams>> f = {
      num("a0", &PlannerParams::a0),
      num("a1", &PlannerParams::a1),
      num("a2", &PlannerParams::a2),
      num("clearance_half_distance", &PlannerParams::clearance_half_distance),
      num("heading_weight", &PlannerParams::heading_weight),
      num("sample_step", &PlannerParams::sample_step),
      num("fallback_margin", &PlannerParams::fallback_margin),
      num("fallback_decel_max", &PlannerParams::fallback_decel_max)};
  apply(f, j, ptr, source, p);
}

void apply_overrides(const json& j, const std::string& ptr, const std::string& source,
                     VehicleParams& p) {
  static const std::vector<Field<VehicleParams>> f = {
      num("mass", &VehicleParams::mass),
      num("yaw_inertia", &VehicleParams::yaw_inertia),
      num("cornering_front", &VehicleParams::cornering_front),
      num("cornering_rear", &VehicleParams::cornering_rear),
      num("lf", &VehicleParams::lf),
      num("lr", &VehicleParams::lr),
      num("width", &VehicleParams::width),
      num("length", &VehicleParams::length),
      num("steer_max", &VehicleParams::steer_max),
      num("steer_rate_max", &VehicleParams::steer_rate_max),
      num("steer_time_constant", &VehicleParams::steer_time_constant),
      num("accel_max", &VehicleParams::accel_max),
      num("decel_max", &VehicleParams::decel_max),
      num("speed_gain", &VehicleParams::speed_gain),
      num("kinematic_below", &VehicleParams::kinematic_below),
      num("step", &VehicleParams::step),
      {"kinematic_only", [](const Reader& r, const json& v, const std::string& q,
                            VehicleParams& t) { t.kinematic_only = r.boolean(v, q); }}};
  apply(f, j, ptr, source, p);
}

void apply_overrides(const json& j, const std::string& ptr, const std::string& source,
                     ControllerParams& p) {
  static const std::vector<Field<ControllerParams>> f = {
      {"law",
       [](const Reader& r, const json& v, const std::string& q, ControllerParams& t) {
         t.law = r.string(v, q);
         if (t.law != "ii" && t.law != "pure_pursuit")
           bad(r.source, q, v, "must be \"ii\" or \"pure_pursuit\"");
       }},
      num("K", &ControllerParams::K),
      num("lambda", &ControllerParams::lambda),
      num("preview_time", &ControllerParams::preview_time),
      num("lookahead_time", &ControllerParams::lookahead_time),
      num("lookahead_min", &ControllerParams::lookahead_min),
      num("period", &ControllerParams::period)};
  apply(f, j, ptr, source, p);
}

void apply_overrides(const json& j, const std::string& ptr, const std::string& source,
                     SensorParams& p) {
  static const std::vector<Field<SensorParams>> f = {
      {"mode",
       [](const Reader& r, const json& v, const std::string& q, SensorParams& t) {
         t.mode = r.string(v, q);
         if (t.mode != "map" && t.mode != "lidar")
           bad(r.source, q, v, "must be \"map\" or \"lidar\"");
       }},
      {"grid_size", [](const Reader& r, const json& v, const std::string& q,
                       SensorParams& t) { t.grid_size = r.integer(v, q); }},
      num("resolution", &SensorParams::resolution),
      {"fov", [](const Reader& r, const json& v, const std::string& q,
                 SensorParams& t) { t.lidar.fov = r.number(v, q); }},
      {"angular_resolution", [](const Reader& r, const json& v, const std::string& q,
                                SensorParams& t) { t.lidar.angular_resolution = r.number(v, q); }},
      {"range", [](const Reader& r, const json& v, const std::string& q,
                   SensorParams& t) { t.lidar.range = r.number(v, q); }},
      {"mount_x", [](const Reader& r, const json& v, const std::string& q,
                     SensorParams& t) { t.lidar.mount_x = r.number(v, q); }},
      {"mount_y", [](const Reader& r, const json& v, const std::string& q,
                     SensorParams& t) { t.lidar.mount_y = r.number(v, q); }},
      {"noise_std", [](const Reader& r, const json& v, const std::string& q, SensorParams& t) {
         t.lidar.noise_std = r.number(v, q);
       }}};
  apply(f, j, ptr, source, p);
}

Road read_track_csv(const std::filesystem::path& path) {
  Road road;
  road.closed = true;
  const std::vector<CsvRow> rows = read_numeric_csv(path, 4, 4);
  if (rows.size() > kMaxPolylinePoints)
    throw InputError(path.string() + ": " + std::to_string(rows.size()) + " points; at most " +
                     std::to_string(kMaxPolylinePoints) + " are read");
  for (const CsvRow& row : rows) {
    const Vec2 p(row.values[0], row.values[1]);
    if (!road.centerline.empty() && (p - road.centerline.back()).norm() < 1e-6)
      throw InputError(path.string() + ":" + std::to_string(row.line) +
                       ": point repeats the previous one");
    if (!(row.values[2] > 0) || !(row.values[3] > 0))
      throw InputError(path.string() + ":" + std::to_string(row.line) + ": track widths " +
                       show(row.values[2]) + ", " + show(row.values[3]) + " must be > 0");
    road.centerline.push_back(p);
    road.width_right.push_back(row.values[2]);
    road.width_left.push_back(row.values[3]);
  }
  if (road.centerline.size() < 3)
    throw InputError(path.string() + ": a track needs at least 3 points");
  // A closing point equal to the first is dropped: the loop closes by itself.
  if ((road.centerline.back() - road.centerline.front()).norm() < 1e-6) {
    road.centerline.pop_back();
    road.width_left.pop_back();
    road.width_right.pop_back();
  }
  return road;
}

Scenario parse_scenario(const std::string& text, const std::string& source, SimConfig& config,
                        const std::filesystem::path& base_dir, const std::string& data_root_flag) {
  const json j = parse_json_strict(text, source);
  const Reader r{source};
  r.keys(j, "",
         {"name", "description", "provenance", "duration", "road", "map", "reference", "obstacles",
          "ego", "target_speed", "goal_distance", "sensor", "planner", "vehicle", "controller",
          "fan"});
  // "provenance" (how a generated file was made) is kept for the reader, not used.
  if (j.contains("provenance") && !j["provenance"].is_object())
    bad(source, "/provenance", j["provenance"], "must be an object");
  // A dataset file named in the scenario: beside the scenario, else under the data root.
  auto data_file = [&](const json& v, const std::string& ptr) {
    const std::string rel = r.string(v, ptr);
    std::filesystem::path p = rel;
    if (p.is_relative()) {
      const std::filesystem::path local = base_dir / p;
      p = std::filesystem::exists(local) ? local : data_root(data_root_flag) / rel;
    }
    if (!std::filesystem::exists(p))
      bad(source, ptr, v,
          "not found beside the scenario nor under the data root " +
              data_root(data_root_flag).string());
    return p;
  };
  Scenario s;
  s.source = source;
  s.name = j.contains("name") ? r.string(j["name"], "/name")
                              : std::filesystem::path(source).stem().string();
  if (j.contains("duration")) {
    s.duration = r.positive(j["duration"], "/duration");
    if (s.duration > 36000) bad(source, "/duration", j["duration"], "must be <= 36000 s");
  }
  if (j.contains("road")) {
    const json& rd = j["road"];
    r.keys(rd, "/road",
           {"centerline", "width_left", "width_right", "widths", "closed", "track_csv"});
    s.world.has_road = true;
    if (rd.contains("track_csv")) {
      if (rd.contains("centerline"))
        bad(source, "/road/track_csv", rd["track_csv"], "give either centerline or track_csv");
      s.world.road = read_track_csv(data_file(rd["track_csv"], "/road/track_csv"));
      if (rd.contains("closed") && !r.boolean(rd["closed"], "/road/closed"))
        s.world.road.closed = false;
    } else {
      if (!rd.contains("centerline")) bad(source, "/road", rd, "needs a centerline or a track_csv");
      s.world.road.centerline = r.points(rd["centerline"], "/road/centerline", 2);
      const std::size_t n = s.world.road.centerline.size();
      if (rd.contains("widths")) {
        if (rd.contains("width_left") || rd.contains("width_right"))
          bad(source, "/road/widths", rd["widths"], "give either widths or width_left/width_right");
        const std::vector<Vec2> w = r.points(rd["widths"], "/road/widths", 1);
        if (w.size() != n)
          bad(source, "/road/widths", json(w.size()),
              "needs one [left, right] pair per centerline point (" + std::to_string(n) + ")");
        for (std::size_t i = 0; i < n; ++i) {
          if (!(w[i].x() > 0) || !(w[i].y() > 0))
            bad(source, "/road/widths/" + std::to_string(i), rd["widths"][i], "widths must be > 0");
          s.world.road.width_left.push_back(w[i].x());
          s.world.road.width_right.push_back(w[i].y());
        }
      } else {
        const double wl =
            rd.contains("width_left") ? r.positive(rd["width_left"], "/road/width_left") : 3.5;
        const double wr =
            rd.contains("width_right") ? r.positive(rd["width_right"], "/road/width_right") : 3.5;
        s.world.road.width_left.assign(n, wl);
        s.world.road.width_right.assign(n, wr);
      }
      s.world.road.closed = rd.contains("closed") && r.boolean(rd["closed"], "/road/closed");
      for (std::size_t i = 0; i + 1 < n; ++i)
        if ((s.world.road.centerline[i + 1] - s.world.road.centerline[i]).norm() < 1e-9)
          bad(source, "/road/centerline/" + std::to_string(i + 1), rd["centerline"][i + 1],
              "repeats the point before it");
    }
  }
  if (j.contains("map")) {
    // A ROS map_server map as the static world: {"yaml": PATH} or {"pgm": PATH, "resolution",
    // "origin": [x, y]}; paths beside the scenario or under the data root.
    const json& mp = j["map"];
    r.keys(mp, "/map", {"yaml", "pgm", "resolution", "origin"});
    if (mp.contains("yaml") == mp.contains("pgm"))
      bad(source, "/map", mp, "give either yaml or pgm");
    const std::string key = mp.contains("yaml") ? "yaml" : "pgm";
    const std::filesystem::path p = data_file(mp[key], "/map/" + key);
    if (key == "yaml") {
      s.world.map = std::make_shared<const OccupancyGrid>(load_ros_map(p));
    } else {
      if (!mp.contains("resolution") || !mp.contains("origin"))
        bad(source, "/map", mp, "a pgm map needs resolution and origin");
      const std::vector<Vec2> o = r.points(json::array({mp["origin"]}), "/map/origin", 1);
      s.world.map = std::make_shared<const OccupancyGrid>(
          load_pgm_map(p, r.positive(mp["resolution"], "/map/resolution"), o[0].x(), o[0].y()));
    }
  }
  if (j.contains("reference")) {
    s.reference.points = r.points(j["reference"], "/reference", 2);
    validate(s.reference, source + ": /reference");
  } else if (s.world.has_road) {
    s.reference.points = s.world.road.centerline;
    s.reference_closed = s.world.road.closed;
  } else {
    bad(source, "", json("(no road)"), "a scenario needs a road or a reference");
  }
  if (j.contains("obstacles")) {
    const json& obs = j["obstacles"];
    if (!obs.is_array()) bad(source, "/obstacles", obs, "must be a list");
    if (obs.size() > 100000)
      bad(source, "/obstacles", json(obs.size()), "more than 100,000 obstacles");
    for (std::size_t k = 0; k < obs.size(); ++k) {
      const std::string ptr = "/obstacles/" + std::to_string(k);
      const json& o = obs[k];
      if (!o.is_object() || !o.contains("shape")) bad(source, ptr, o, "needs a \"shape\"");
      const std::string shape = r.string(o["shape"], ptr + "/shape");
      Obstacle ob;
      if (shape == "circle") {
        r.keys(o, ptr, {"shape", "center", "radius", "velocity", "waypoints"});
        ob.shape = Obstacle::Shape::circle;
        if (!o.contains("center") || !o.contains("radius"))
          bad(source, ptr, o, "a circle needs center and radius");
        ob.center = r.point(o["center"], ptr + "/center");
        ob.radius = r.positive(o["radius"], ptr + "/radius");
      } else if (shape == "rectangle") {
        r.keys(o, ptr, {"shape", "center", "length", "width", "heading", "velocity", "waypoints"});
        ob.shape = Obstacle::Shape::rectangle;
        if (!o.contains("center") || !o.contains("length") || !o.contains("width"))
          bad(source, ptr, o, "a rectangle needs center, length and width");
        ob.center = r.point(o["center"], ptr + "/center");
        ob.length = r.positive(o["length"], ptr + "/length");
        ob.width = r.positive(o["width"], ptr + "/width");
        ob.heading = o.contains("heading") ? r.number(o["heading"], ptr + "/heading") : 0.0;
      } else if (shape == "polygon") {
        r.keys(o, ptr, {"shape", "points", "velocity", "waypoints"});
        ob.shape = Obstacle::Shape::polygon;
        if (!o.contains("points")) bad(source, ptr, o, "a polygon needs points");
        ob.points = r.points(o["points"], ptr + "/points", 3);
        ob.center = ob.points.front();
      } else {
        bad(source, ptr + "/shape", o["shape"], "must be circle, rectangle or polygon");
      }
      if (o.contains("velocity")) ob.velocity = r.point(o["velocity"], ptr + "/velocity");
      if (o.contains("waypoints")) {
        const json& w = o["waypoints"];
        if (!w.is_array() || w.size() < 2)
          bad(source, ptr + "/waypoints", w, "needs at least 2 waypoints [t, x, y]");
        for (std::size_t i = 0; i < w.size(); ++i) {
          const std::string wp = ptr + "/waypoints/" + std::to_string(i);
          if (!w[i].is_array() || w[i].size() != 3) bad(source, wp, w[i], "must be [t, x, y]");
          ob.waypoints.push_back({r.number(w[i][0], wp + "/0"), r.number(w[i][1], wp + "/1"),
                                  r.number(w[i][2], wp + "/2")});
          if (i > 0 && !(ob.waypoints[i][0] > ob.waypoints[i - 1][0]))
            bad(source, wp + "/0", w[i][0], "times must increase");
        }
      }
      s.world.obstacles.push_back(std::move(ob));
    }
  }
  if (j.contains("ego")) {
    const json& e = j["ego"];
    r.keys(e, "/ego", {"x", "y", "heading", "speed", "steer"});
    if (e.contains("x")) s.ego.x = r.number(e["x"], "/ego/x");
    if (e.contains("y")) s.ego.y = r.number(e["y"], "/ego/y");
    if (e.contains("heading")) s.ego.psi = r.number(e["heading"], "/ego/heading");
    if (e.contains("speed")) {
      s.ego.vx = r.non_negative(e["speed"], "/ego/speed");
      if (s.ego.vx > 30) bad(source, "/ego/speed", e["speed"], "must be <= 30 m/s");
    }
    if (e.contains("steer")) s.ego.steer = r.number(e["steer"], "/ego/steer");
  } else {
    // At the start of the reference, heading along it.
    const Vec2 a = s.reference.points[0], b = s.reference.points[1];
    s.ego.x = a.x();
    s.ego.y = a.y();
    s.ego.psi = std::atan2(b.y() - a.y(), b.x() - a.x());
  }
  s.target_speed =
      j.contains("target_speed") ? r.non_negative(j["target_speed"], "/target_speed") : s.ego.vx;
  if (s.target_speed > 30) bad(source, "/target_speed", j["target_speed"], "must be <= 30 m/s");
  if (j.contains("goal_distance"))
    s.goal_distance = r.positive(j["goal_distance"], "/goal_distance");
  if (j.contains("fan")) apply_overrides(j["fan"], "/fan", source, config.fan);
  if (j.contains("planner")) apply_overrides(j["planner"], "/planner", source, config.planner);
  if (j.contains("vehicle")) apply_overrides(j["vehicle"], "/vehicle", source, config.vehicle);
  if (j.contains("controller"))
    apply_overrides(j["controller"], "/controller", source, config.controller);
  if (j.contains("sensor")) apply_overrides(j["sensor"], "/sensor", source, config.sensor);
  try {
    validate(s.world);
    validate(config);
  } catch (const InputError& e) {
    throw InputError(source + ": " + e.what());
  }
  return s;
}

Scenario load_scenario(const std::filesystem::path& path, SimConfig& config,
                       const std::string& data_root_flag) {
  if (path.extension() == ".xml") return load_commonroad(path);
  const std::string text = read_file(path, std::size_t(1) << 28);
  if (text.empty()) throw InputError(path.string() + ": empty file");
  return parse_scenario(text, path.string(), config, path.parent_path(), data_root_flag);
}

json scenario_json(const Scenario& s, const std::string& track_csv) {
  json j;
  j["name"] = s.name;
  j["duration"] = s.duration;
  auto pts = [](const std::vector<Vec2>& v) {
    json a = json::array();
    for (const Vec2& p : v) a.push_back({p.x(), p.y()});
    return a;
  };
  if (s.world.has_road) {
    if (!track_csv.empty())
      j["road"] = {{"track_csv", track_csv}};
    else {
      json widths = json::array();
      for (std::size_t i = 0; i < s.world.road.centerline.size(); ++i)
        widths.push_back({s.world.road.width_left[i], s.world.road.width_right[i]});
      j["road"] = {{"centerline", pts(s.world.road.centerline)},
                   {"widths", widths},
                   {"closed", s.world.road.closed}};
    }
  }
  json obs = json::array();
  for (const Obstacle& o : s.world.obstacles) {
    json x;
    switch (o.shape) {
      case Obstacle::Shape::circle:
        x = {{"shape", "circle"}, {"center", {o.center.x(), o.center.y()}}, {"radius", o.radius}};
        break;
      case Obstacle::Shape::rectangle:
        x = {{"shape", "rectangle"},
             {"center", {o.center.x(), o.center.y()}},
             {"length", o.length},
             {"width", o.width},
             {"heading", o.heading}};
        break;
      case Obstacle::Shape::polygon:
        x = {{"shape", "polygon"}, {"points", pts(o.points)}};
        break;
    }
    if (o.velocity.squaredNorm() > 0) x["velocity"] = {o.velocity.x(), o.velocity.y()};
    if (!o.waypoints.empty()) x["waypoints"] = o.waypoints;
    obs.push_back(x);
  }
  j["obstacles"] = obs;
  j["ego"] = {{"x", s.ego.x}, {"y", s.ego.y}, {"heading", s.ego.psi}, {"speed", s.ego.vx}};
  j["target_speed"] = s.target_speed;
  if (s.goal_distance > 0) j["goal_distance"] = s.goal_distance;
  return j;
}

std::string tables_key(const SimConfig& c) {
  const BinSpec& b = c.engine.bins;
  return json{{"family", to_string(c.family)},
              {"engine", to_string(c.engine.engine)},
              {"fan", fan_params_full_json(c.fan)},
              {"sample_step", c.planner.sample_step},
              {"grid", {c.sensor.grid_size, c.sensor.resolution}},
              {"bins", {b.speed_step, b.speed_max, b.steer_step}}}
      .dump();
}

std::shared_ptr<FanTables> make_tables(const SimConfig& c) {
  if (c.engine.engine == Engine::reference) return nullptr;
  return std::make_shared<FanTables>(
      c.family, c.fan, c.planner.sample_step,
      GridSpec::ego_centred(c.sensor.grid_size, c.sensor.grid_size, c.sensor.resolution),
      c.engine.bins);
}

json sim_config_json(const SimConfig& c) {
  const VehicleParams& v = c.vehicle;
  return {{"family", to_string(c.family)},
          {"engine", to_string(c.engine.engine)},
          {"threads", c.engine.threads},
          {"off_bin", to_string(c.engine.off_bin)},
          {"fan", fan_params_full_json(c.fan)},
          {"planner", planner_params_json(c.planner)},
          {"vehicle",
           {{"mass", v.mass},
            {"yaw_inertia", v.yaw_inertia},
            {"cornering_front", v.cornering_front},
            {"cornering_rear", v.cornering_rear},
            {"lf", v.lf},
            {"lr", v.lr},
            {"width", v.width},
            {"length", v.length},
            {"steer_max", v.steer_max},
            {"steer_rate_max", v.steer_rate_max},
            {"steer_time_constant", v.steer_time_constant},
            {"accel_max", v.accel_max},
            {"decel_max", v.decel_max},
            {"speed_gain", v.speed_gain},
            {"kinematic_below", v.kinematic_below},
            {"kinematic_only", v.kinematic_only},
            {"step", v.step}}},
          {"controller",
           {{"law", c.controller.law},
            {"K", c.controller.K},
            {"lambda", c.controller.lambda},
            {"preview_time", c.controller.preview_time},
            {"lookahead_time", c.controller.lookahead_time},
            {"lookahead_min", c.controller.lookahead_min},
            {"period", c.controller.period}}},
          {"sensor",
           {{"mode", c.sensor.mode},
            {"grid_size", c.sensor.grid_size},
            {"resolution", c.sensor.resolution},
            {"fov", c.sensor.lidar.fov},
            {"angular_resolution", c.sensor.lidar.angular_resolution},
            {"range", c.sensor.lidar.range},
            {"mount_x", c.sensor.lidar.mount_x},
            {"noise_std", c.sensor.lidar.noise_std}}},
          {"plan_period", c.plan_period},
          {"predict_moving", c.predict_moving},
          {"predict_horizon", c.predict_horizon},
          {"rasterize_full", c.rasterize_full},
          {"seed", c.seed}};
}

}  // namespace tentacles
