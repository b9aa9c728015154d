#include "run_output.hpp"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <type_traits>

#include "tentacles/base/data_root.hpp"
#include "tentacles/base/error.hpp"
#include "tentacles/base/io.hpp"
#include "tentacles/base/provenance.hpp"
#include "tentacles/formats/commonroad.hpp"
#include "tentacles/formats/commonroad_solution.hpp"
#include "tentacles/formats/config_json.hpp"
#include "tentacles/formats/json_io.hpp"
#include "tentacles/formats/scenario_reader.hpp"
#include "tentacles/formats/scenario_writer.hpp"

namespace tentacles::studies {

using nlohmann::json;

namespace {

json number_or_null(double v) {
  return std::isfinite(v) ? json(v) : json(nullptr);
}

// One metric's JSON value (a vector: the list, with nulls where never passed).
json metric_value(double v) {
  return number_or_null(v);
}
json metric_value(int v) {
  return v;
}
json metric_value(bool v) {
  return v;
}
json metric_value(const std::string& v) {
  return v.empty() ? json(nullptr) : json(v);
}
json metric_value(const std::vector<double>& v) {
  json a = json::array();
  for (const double d : v) a.push_back(number_or_null(d));
  return a;
}
json metric_value(const Costs& costs) {
  json c = json::object();
  for (const auto& [k, v] : costs) c[k] = v;
  return c;
}

}  // namespace

json metrics_json(const RunMetrics& m) {
  using S = MetricField::Shown;
  json j = json::object();
  for_each_metric(m, [&](const MetricField& f, const auto& v) {
    if (f.shown == S::never || (f.shown == S::if_goal && !m.has_goal) ||
        (f.shown == S::if_official && !m.official))
      return;
    json value = f.shown == S::if_collision && !m.collision ? json(nullptr) : metric_value(v);
    if constexpr (std::is_same_v<std::decay_t<decltype(v)>, Costs>) {
      if (v.empty()) return;  // a format without costs
    }
    if constexpr (std::is_same_v<std::decay_t<decltype(v)>, std::vector<double>>)
      j[std::string(f.json) + "_min"] = number_or_null(finite_min(v));
    j[json::json_pointer("/" + std::string(f.json))] = std::move(value);
  });
  j["real_time_factor"] = m.wall_seconds > 0 ? m.time / m.wall_seconds : 0.0;
  return j;
}

json run_json(const Scenario& s, const SimConfig& c, const RunResult& r) {
  json j = metrics_json(r.metrics);
  j["scenario"] = s.name;
  j["scenario_file"] = recorded_path(s.source);
  if (s.commonroad) {
    const CommonRoadInfo& cr = *s.commonroad;
    j["commonroad"] = {{"benchmark_id", cr.benchmark_id},
                       {"planning_problem", cr.planning_problem_id},
                       {"time_step", cr.dt},
                       {"lanelets", s.lanelets.size()},
                       {"static_obstacles", cr.static_obstacles},
                       {"dynamic_obstacles", cr.dynamic_obstacles},
                       {"traffic_lights", cr.traffic_lights},
                       {"set_based_obstacles", cr.set_based_obstacles},
                       {"route", cr.route},
                       {"target_speed", s.target_speed},
                       {"notes", cr.notes}};
  }
  j["family"] = to_string(c.family);
  if (!c.agent.empty()) j["agent"] = c.agent;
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

// The world of a run for its plots and its viewer: the scenario, the road's edges, the
// reference, the lanes near the run, the map around it and, on lanelet maps, every obstacle
// where it was at the run's end.
json world_json(const Scenario& s, const RunResult& r) {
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
  return world;
}

void write_run(const std::filesystem::path& dir, const Scenario& s, const SimConfig& c,
               const RunResult& r, bool plots) {
  std::filesystem::create_directories(dir);
  write_file_atomic(dir / "metrics.json", run_json(s, c, r).dump(1) + "\n");
  std::string csv = "t,x,y,psi,v,yaw_rate,beta,steer,e,selected,fallback,v_cmd,speed_reason\n";
  char line[256];
  for (const TrajectoryRow& row : r.rows) {
    std::snprintf(line, sizeof line, "%.3f,%.4f,%.4f,%.5f,%.4f,%.5f,%.5f,%.5f,%.4f,%d,%d,%.4f,%s\n",
                  row.t, row.x, row.y, row.psi, row.v, row.yaw_rate, row.beta, row.steer, row.e,
                  row.selected, row.fallback ? 1 : 0, row.v_cmd, to_string(row.reason).c_str());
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
  const json world = world_json(s, r);
  write_file_atomic(dir / "snapshots.json",
                    json{{"provenance", provenance(c.engine.threads, c.seed, sim_config_json(c))},
                         {"world", world},
                         {"snapshots", snaps}}
                            .dump() +
                        "\n");
  if (plots) run_plot_script("plot_run.py", {dir.string()});
}

void write_plan_figure(const std::filesystem::path& png, const OccupancyGrid& grid, const Fan& fan,
                       const Decision& d, const std::string& source, const std::string& camera,
                       const json& returns) {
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
  if (!returns.is_null()) j["returns"] = returns;
  const std::filesystem::path tmp = png.string() + ".plan.json";
  write_file_atomic(tmp, j.dump());
  std::vector<std::string> args = {tmp.string(), png.string()};
  if (!camera.empty()) args.push_back(camera);
  run_plot_script("plot_plan.py", args);
  std::filesystem::remove(tmp);
}

}  // namespace tentacles::studies
