#include "run_viewer.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

#include "run_output.hpp"
#include "tentacles/base/io.hpp"
#include "tentacles/base/json_reader.hpp"
#include "tentacles/base/provenance.hpp"
#include "tentacles/formats/config_json.hpp"
#include "tentacles/formats/json_io.hpp"
#include "tentacles/sim/collision.hpp"
#include "viewer_pages.hpp"  // generated from studies/viewer/ (studies/CMakeLists.txt)

namespace tentacles::studies {
namespace {

using json = nlohmann::json;

double r4(double v) {
  return std::round(v * 1e4) / 1e4;
}

json point(const Vec2& p) {
  return {r4(p.x()), r4(p.y())};
}

json obstacle_json(const Obstacle& o) {
  json j = {{"moving", o.moving()}};
  if (o.shape == Obstacle::Shape::circle) {
    j["circle"] = {r4(o.center.x()), r4(o.center.y()), r4(o.radius)};
  } else {
    json poly = json::array();
    for (const Vec2& q : o.outline()) poly.push_back(point(q));
    j["polygon"] = poly;
  }
  return j;
}

// The fan's tentacles and their records as columns, one entry a tentacle.
json tentacles_json(const Fan& fan, const Decision& d) {
  json t = {{"kappa0", json::array()},
            {"sigma", json::array()},
            {"length", json::array()},
            {"navigable", json::array()},
            {"obstacle_distance", json::array()},
            {"clearance", json::array()},
            {"curvature", json::array()},
            {"trajectory", json::array()},
            {"combined", json::array()}};
  for (std::size_t i = 0; i < fan.tentacles.size(); ++i) {
    const Tentacle& tt = fan.tentacles[i];
    const TentacleRecord& r = d.records[i];
    t["kappa0"].push_back(tt.kappa0);
    t["sigma"].push_back(tt.sharpness);
    t["length"].push_back(tt.length);
    t["navigable"].push_back(r.navigable ? 1 : 0);
    t["obstacle_distance"].push_back(r.obstacle_distance ? json(r4(*r.obstacle_distance)) : json());
    t["clearance"].push_back(r4(r.clearance));
    t["curvature"].push_back(r4(r.curvature));
    t["trajectory"].push_back(r4(r.trajectory));
    t["combined"].push_back(r4(r.combined));
  }
  return t;
}

json cycle_json(const CycleRecord& c) {
  json obstacles = json::array();
  for (const Obstacle& o : c.obstacles) obstacles.push_back(obstacle_json(o));
  return {{"t", r4(c.t)},
          {"x", r4(c.pose.x)},
          {"y", r4(c.pose.y)},
          {"psi", r4(c.pose.psi)},
          {"v", r4(c.v)},
          {"steer", r4(c.steer)},
          {"steer_cmd", r4(c.steer_cmd)},
          {"yaw_rate", r4(c.yaw_rate)},
          {"lateral_error", r4(c.lateral_error)},
          {"tracking_error", r4(c.tracking_error)},
          {"v_cmd", r4(c.v_cmd)},
          {"reason", to_string(c.reason)},
          {"selected", c.decision.selected},
          {"fallback", c.decision.fallback},
          {"fan",
           {{"speed", c.fan.speed},
            {"steer", c.fan.steer},
            {"dc", c.fan.dc},
            {"collision_distance", c.fan.collision_distance},
            {"kappa_limit", c.fan.kappa_limit}}},
          {"tentacles", tentacles_json(c.fan, c.decision)},
          {"grid",
           {{"ix0", c.box.ix0},
            {"iy0", c.box.iy0},
            {"ix1", c.box.ix1},
            {"iy1", c.box.iy1},
            {"blocked_runs", c.blocked_runs}}},
          {"obstacles", obstacles}};
}

// The template with `marker` replaced by `data`; "</" escaped so that no text ends the script.
std::string with_data(std::string page, const std::string& marker, const json& data) {
  const std::size_t at = page.find(marker);
  if (at == std::string::npos) throw std::logic_error("page template without " + marker);
  std::string text = data.dump();
  for (std::size_t k = 0; (k = text.find("</", k)) != std::string::npos; k += 3)
    text.replace(k, 2, "<\\/");
  page.replace(at, marker.size(), text);
  return page;
}

}  // namespace

json cycles_json(const Scenario& s, const SimConfig& c, const RunResult& r) {
  json footprint_body = json::array();
  for (const Vec2& q : footprint(c.vehicle, Pose2{})) footprint_body.push_back(point(q));
  json traj = {{"t", json::array()}, {"x", json::array()}, {"y", json::array()}};
  for (const TrajectoryRow& row : r.rows) {
    traj["t"].push_back(r4(row.t));
    traj["x"].push_back(r4(row.x));
    traj["y"].push_back(r4(row.y));
  }
  json cycles = json::array();
  for (const CycleRecord& cr : r.cycles) cycles.push_back(cycle_json(cr));
  const GridSpec spec = ego_grid(c.sensor);
  return {{"provenance", provenance(c.engine.threads, c.seed, sim_config_json(c))},
          {"scenario", s.name},
          {"family", to_string(c.family)},
          {"metrics", metrics_json(r.metrics)},
          {"world", world_json(s, r)},
          {"vehicle", {{"footprint", footprint_body}}},
          {"grid", grid_spec_json(spec)},
          {"trajectory", traj},
          {"cycles", cycles}};
}

void write_viewer(const std::filesystem::path& dir, const json& cycles) {
  std::filesystem::create_directories(dir);
  write_file_atomic(dir / "cycles.json", cycles.dump() + "\n");
  write_file_atomic(dir / "viewer.html", with_data(kViewerPage, "/*TENTACLES_RUN_DATA*/", cycles));
}

std::string run_folder(const std::string& scenario, const std::string& family) {
  std::string name = scenario + "_" + family;
  for (char& ch : name)
    if (ch == '/') ch = '-';
  return name;
}

void write_index(const std::filesystem::path& dir, const std::string& runs_dir) {
  const std::filesystem::path file = dir / "compare.json";
  json compare = parse_json_strict(read_file(file), file.string());
  if (!runs_dir.empty())
    for (json& run : compare["runs"])
      run["viewer"] =
          runs_dir + "/" +
          run_folder(run["scenario"].get<std::string>(), run["family"].get<std::string>()) +
          "/viewer.html";
  json data = {{"compare", compare}, {"runs_dir", runs_dir}};
  write_file_atomic(dir / "index.html", with_data(kIndexPage, "/*TENTACLES_COMPARE_DATA*/", data));
}

}  // namespace tentacles::studies
