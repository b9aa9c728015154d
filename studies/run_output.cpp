#include "run_output.hpp"

#include <cmath>
#include <cstdio>
#include <cstdlib>

#include "tentacles/commonroad.hpp"
#include "tentacles/error.hpp"
#include "tentacles/io.hpp"
#include "tentacles/json_io.hpp"
#include "tentacles/provenance.hpp"
#include "tentacles/scenario_io.hpp"

namespace tentacles::studies {

using nlohmann::json;

namespace {
json number_or_null(double v) {
  return std::isfinite(v) ? json(v) : json(nullptr);
}
}  // namespace

json metrics_json(const RunMetrics& m) {
  json lsd = json::array();
  double lsd_min = INFINITY;
  for (const double d : m.lateral_security_distance) {
    lsd.push_back(number_or_null(d));
    if (std::isfinite(d)) lsd_min = std::min(lsd_min, d);
  }
  json j = {{"collision", m.collision},
            {"collision_with", m.collision ? json(m.collision_with) : json(nullptr)},
            {"collision_time", m.collision ? json(m.collision_time) : json(nullptr)},
            {"collision_speed", m.collision ? json(m.collision_speed) : json(nullptr)},
            {"collision_side",
             m.collision && !m.collision_side.empty() ? json(m.collision_side) : json(nullptr)},
            {"collision_moving", m.collision ? json(m.collision_moving) : json(nullptr)},
            {"completed", m.completed},
            {"time", m.time},
            {"distance", m.distance},
            {"min_clearance", number_or_null(m.min_clearance)},
            {"lateral_security_distance", lsd},
            {"lateral_security_distance_min", number_or_null(lsd_min)},
            {"rms_lateral_error", m.rms_lateral_error},
            {"max_lateral_error", m.max_lateral_error},
            {"rms_yaw_rate", m.rms_yaw_rate},
            {"max_yaw_rate", m.max_yaw_rate},
            {"rms_yaw_accel", m.rms_yaw_accel},
            {"max_sideslip", m.max_sideslip},
            {"rms_steering_rate", m.rms_steering_rate},
            {"max_lateral_accel", m.max_lateral_accel},
            {"rms_jerk", m.rms_jerk},
            {"rms_accel", m.rms_accel},
            {"rms_steer", m.rms_steer},
            {"fallback_cycles", m.fallback_cycles},
            {"plan_cycles", m.plan_cycles},
            {"planning_latency_us",
             {{"p50", m.latency_p50_us}, {"p99", m.latency_p99_us}, {"max", m.latency_max_us}}},
            {"wall_seconds", m.wall_seconds},
            {"real_time_factor", m.wall_seconds > 0 ? m.time / m.wall_seconds : 0.0}};
  if (m.has_goal) {
    j["goal_reached"] = m.goal_reached;
    j["goal_time"] = number_or_null(m.goal_time);
  }
  if (!m.costs.empty()) {
    json c = json::object();
    for (const auto& [k, v] : m.costs) c[k] = v;
    j["commonroad_costs"] = c;
  }
  return j;
}

json run_json(const Scenario& s, const SimConfig& c, const RunResult& r) {
  json j = metrics_json(r.metrics);
  j["scenario"] = s.name;
  j["scenario_file"] = s.source;
  if (s.commonroad) {
    const CommonRoadInfo& cr = *s.commonroad;
    j["commonroad"] = {{"benchmark_id", cr.benchmark_id},
                       {"planning_problem", cr.planning_problem_id},
                       {"time_step", cr.dt},
                       {"lanelets", cr.lanelets.size()},
                       {"static_obstacles", cr.static_obstacles},
                       {"dynamic_obstacles", cr.dynamic_obstacles},
                       {"traffic_lights", cr.traffic_lights},
                       {"route", cr.route},
                       {"target_speed", s.target_speed},
                       {"notes", cr.notes}};
  }
  j["family"] = to_string(c.family);
  j["provenance"] = provenance(c.engine.threads, c.seed, sim_config_json(c));
  return j;
}

std::string solution_xml(const Scenario& s, const SimConfig& c, const RunResult& r,
                         const std::string& cost) {
  return commonroad_solution_xml(
      s, r.rows, c.vehicle, cost,
      "written by tentacles; provenance: " +
          provenance(c.engine.threads, c.seed, sim_config_json(c)).dump());
}

void run_plot_script(const std::string& script, const std::vector<std::string>& args) {
  std::string cmd =
      "/usr/bin/python3 '" + std::string(TENTACLES_SOURCE_DIR) + "/studies/plots/" + script + "'";
  for (const auto& a : args) cmd += " '" + a + "'";
  if (std::system(cmd.c_str()) != 0) throw std::runtime_error("plot script failed: " + cmd);
}

void write_run(const std::filesystem::path& dir, const Scenario& s, const SimConfig& c,
               const RunResult& r, bool plots) {
  std::filesystem::create_directories(dir);
  write_file_atomic(dir / "metrics.json", run_json(s, c, r).dump(1) + "\n");
  std::string csv = "t,x,y,psi,v,yaw_rate,beta,steer,e,selected,fallback\n";
  char line[256];
  for (const TrajectoryRow& row : r.rows) {
    std::snprintf(line, sizeof line, "%.3f,%.4f,%.4f,%.5f,%.4f,%.5f,%.5f,%.5f,%.4f,%d,%d\n", row.t,
                  row.x, row.y, row.psi, row.v, row.yaw_rate, row.beta, row.steer, row.e,
                  row.selected, row.fallback ? 1 : 0);
    csv += line;
  }
  write_file_atomic(dir / "trajectory.csv", csv);
  json snaps = json::array();
  for (const PlannedSnapshot& p : r.snapshots) {
    json t = json::array();
    for (const auto& tent : p.tentacles) {
      json pts = json::array();
      for (const Vec2& q : tent)
        pts.push_back({std::round(q.x() * 100) / 100, std::round(q.y() * 100) / 100});
      t.push_back(pts);
    }
    snaps.push_back(
        {{"t", p.t}, {"selected", p.selected}, {"fallback", p.fallback}, {"tentacles", t}});
  }
  json world = scenario_json(s);
  world["road_left"] = json::array();
  world["road_right"] = json::array();
  if (s.world.has_road) {
    for (const Vec2& p : s.world.road.left_boundary()) world["road_left"].push_back({p.x(), p.y()});
    for (const Vec2& p : s.world.road.right_boundary())
      world["road_right"].push_back({p.x(), p.y()});
    world["road"]["centerline"] = json::array();
    for (const Vec2& p : s.world.road.centerline)
      world["road"]["centerline"].push_back({p.x(), p.y()});
  }
  json ref = json::array();
  for (const Vec2& p : s.reference.points) ref.push_back({p.x(), p.y()});
  world["reference"] = ref;
  // Lanelet maps: the lanes near the run, and every obstacle where it was at the run's end.
  auto round2 = [](const Vec2& p) {
    return json{std::round(p.x() * 100) / 100, std::round(p.y() * 100) / 100};
  };
  auto near_run = [&](const std::vector<Vec2>& poly) {
    for (const Vec2& q : poly)
      for (std::size_t k = 0; k < r.rows.size(); k += 10)
        if ((q - Vec2(r.rows[k].x, r.rows[k].y)).norm() < 80.0) return true;
    return false;
  };
  world["lanes"] = json::array();
  for (const auto& lane : s.world.lanes)
    if (near_run(lane)) {
      json poly = json::array();
      for (const Vec2& q : lane) poly.push_back(round2(q));
      world["lanes"].push_back(poly);
    }
  if (s.world.map && !r.rows.empty()) {
    // The map around the run, every cell 1 where blocked, rows from the bottom.
    Vec2 lo(r.rows[0].x, r.rows[0].y), hi = lo;
    for (const TrajectoryRow& row : r.rows) {
      lo = lo.cwiseMin(Vec2(row.x, row.y));
      hi = hi.cwiseMax(Vec2(row.x, row.y));
    }
    lo -= Vec2(10, 10);
    hi += Vec2(10, 10);
    const double step = std::max(s.world.map->spec.resolution, (hi - lo).maxCoeff() / 600.0);
    json rows = json::array();
    for (double y = lo.y(); y < hi.y(); y += step) {
      std::string line;
      for (double x = lo.x(); x < hi.x(); x += step)
        line += s.world.map_blocked({x, y}) ? '1' : '0';
      rows.push_back(line);
    }
    world["map_crop"] = {{"x0", lo.x()}, {"y0", lo.y()}, {"step", step}, {"rows", rows}};
  }
  if (!s.world.lanes.empty()) {
    world["obstacles_end"] = json::array();
    const double t_end = r.rows.empty() ? 0.0 : r.rows.back().t;
    for (const Obstacle& o : s.world.obstacles)
      if (o.present_at(t_end) && o.shape != Obstacle::Shape::circle) {
        json poly = json::array();
        for (const Vec2& q : o.at(t_end).outline()) poly.push_back(round2(q));
        world["obstacles_end"].push_back(poly);
      }
  }
  write_file_atomic(dir / "snapshots.json",
                    json{{"provenance", provenance(c.engine.threads, c.seed, sim_config_json(c))},
                         {"world", world},
                         {"snapshots", snaps}}
                            .dump() +
                        "\n");
  if (plots) run_plot_script("plot_run.py", {dir.string()});
}

void write_plan_figure(const std::filesystem::path& png, const OccupancyGrid& grid, const Fan& fan,
                       const Decision& d, const std::string& source, const std::string& camera) {
  const GridSpec& g = grid.spec;
  json cells = json::array();
  for (int iy = 0; iy < g.ny; ++iy) {
    json row = json::array();
    for (int ix = 0; ix < g.nx; ++ix) row.push_back(static_cast<int>(grid.at(ix, iy)));
    cells.push_back(std::move(row));
  }
  json tentacles = json::array();
  double reach = 10.0;
  for (const Tentacle& t : fan.tentacles) {
    const SampledPath sp = sample(t.path, 0.5);
    json pts = json::array();
    for (std::size_t k = 0; k < sp.size(); ++k) {
      pts.push_back({sp.x[k], sp.y[k]});
      reach = std::max(reach, std::hypot(sp.x[k], sp.y[k]));
    }
    tentacles.push_back(pts);
  }
  const double r = std::min(reach + 5.0, 60.0);
  json grid_json = grid_spec_json(g);
  grid_json["cells"] = cells;
  json j = {{"grid", grid_json},
            {"view", {-5.0, r, -0.6 * r, 0.6 * r}},
            {"tentacles", tentacles},
            {"selected_points", tentacles[static_cast<std::size_t>(d.selected)]},
            {"selected", d.selected},
            {"fallback", d.fallback},
            {"dc", fan.dc},
            {"speed", fan.speed},
            {"source", std::filesystem::path(source).filename().string()}};
  const std::filesystem::path tmp = png.string() + ".plan.json";
  write_file_atomic(tmp, j.dump());
  std::vector<std::string> args = {tmp.string(), png.string()};
  if (!camera.empty()) args.push_back(camera);
  run_plot_script("plot_plan.py", args);
  std::filesystem::remove(tmp);
}

}  // namespace tentacles::studies
