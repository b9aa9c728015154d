// The `tentacles` Python module: fans, grids, planning cycles and closed-loop runs over the same
// core library the command line uses (no logic of its own beyond converting arguments), and
// compare() / tune() through the command line's own subcommands, which write the same files.
// Bad input raises ValueError with the command line's message.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <algorithm>
#include <chrono>
#include <map>
#include <memory>
#include <mutex>
#include <nlohmann/json.hpp>
#include <optional>
#include <variant>

#include "command_line.hpp"
#include "observation_dict.hpp"
#include "python_agent.hpp"
#include "run_output.hpp"
#include "tentacles/agent/agent.hpp"
#include "tentacles/base/error.hpp"
#include "tentacles/base/provenance.hpp"
#include "tentacles/base/stage_timer.hpp"
#include "tentacles/formats/commonroad.hpp"
#include "tentacles/formats/commonroad_check.hpp"
#include "tentacles/formats/config_json.hpp"
#include "tentacles/formats/json_io.hpp"
#include "tentacles/formats/run.hpp"
#include "tentacles/formats/scenario_reader.hpp"
#include "tentacles/perception/ground.hpp"
#include "tentacles/perception/point_cloud.hpp"
#include "tentacles/perception/ros_map.hpp"
#include "tentacles/planner/fan_tables.hpp"
#include "tentacles/planner/planner.hpp"
#include "tentacles/sim/lidar.hpp"
#include "tentacles/sim/simulation.hpp"

namespace py = pybind11;
using namespace tentacles;
using namespace tentacles::pyapi;

namespace {

// Python objects to and from JSON through the json module: doubles round-trip exactly.
nlohmann::json to_json(const py::handle& obj) {
  const std::string text = py::str(py::module_::import("json").attr("dumps")(obj));
  return nlohmann::json::parse(text);
}
py::object from_json(const nlohmann::json& j) {
  return py::module_::import("json").attr("loads")(j.dump());
}

// Override sections (fan, planner, bins, ...) on top of the defaults, checked as a params file
// is: unknown keys and bad values raise with the section and field named.
SimConfig config_from(const py::object& params, const std::string& where) {
  SimConfig c;
  if (!params.is_none()) apply_sections(to_json(params), "", where, c);
  return c;
}

// Keyword arguments set fields by name, as the command line's flags do; the values are checked
// where the command line checks them (make_fan: "fan wheelbase = -1 must be > 0").
template <class T>
void set_fields(const FieldTable<T>& table, const py::kwargs& kw, T& t) {
  for (const auto& [key, value] : kw) {
    const std::string name = py::str(key);
    const auto f = std::find_if(table.fields.begin(), table.fields.end(),
                                [&](const Field<T>& x) { return name == x.name; });
    if (f == table.fields.end())
      throw InputError(std::string(table.section) + ": unknown parameter '" + name + "'");
    try {
      std::visit(
          [&](auto member) {
            if constexpr (std::is_same_v<decltype(member), EnumRef>) {
              const std::string n = value.template cast<std::string>();
              const std::string wrong = violation(f->rule, n);
              if (!wrong.empty())
                throw InputError(std::string(table.section) + " " + name + " = '" + n + "' " +
                                 wrong);
              member.set(n);
            } else {
              *member = value.template cast<std::remove_pointer_t<decltype(member)>>();
            }
          },
          f->in(t));
    } catch (const py::cast_error&) {
      throw InputError(std::string(table.section) + " " + name + " = " +
                       std::string(py::repr(value)) + " has the wrong type");
    }
  }
}

FanParams fan_params(const py::kwargs& kw) {
  FanParams p;
  set_fields(fan_fields(), kw, p);
  return p;
}

ReferencePath reference_from(const py::object& ref) {
  if (ref.is_none()) return ReferencePath::x_axis();
  const auto a = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(ref);
  if (!a || a.ndim() != 2 || a.shape(1) != 2)
    throw InputError("reference: must be an (n, 2) array of x, y [m]");
  ReferencePath p;
  for (py::ssize_t i = 0; i < a.shape(0); ++i) p.points.push_back({a.at(i, 0), a.at(i, 1)});
  validate(p, "reference");
  return p;
}

py::array_t<double> tentacle_points(const Tentacle& t, double step) {
  require_positive("step", step);
  if (t.length / step > 1e6) fail_value("step", step, "gives more than 1e6 points a tentacle");
  const SampledPath sp = sample(t.path, step);
  py::array_t<double> out({static_cast<py::ssize_t>(sp.size()), py::ssize_t{5}});
  auto w = out.mutable_unchecked<2>();
  for (std::size_t k = 0; k < sp.size(); ++k) {
    const auto i = static_cast<py::ssize_t>(k);
    w(i, 0) = sp.s[k];
    w(i, 1) = sp.x[k];
    w(i, 2) = sp.y[k];
    w(i, 3) = sp.theta[k];
    w(i, 4) = sp.kappa[k];
  }
  return out;
}

OccupancyGrid grid_from_numpy(const py::array& array, double resolution,
                              std::pair<double, double> origin) {
  const auto a = py::array_t<std::uint8_t, py::array::c_style>::ensure(array);
  if (!a || a.ndim() != 2) throw InputError("Grid.from_numpy: needs a 2-D (ny, nx) uint8 array");
  require_positive("resolution", resolution);
  require_finite("origin x", origin.first);
  require_finite("origin y", origin.second);
  GridSpec spec;
  spec.ny = static_cast<int>(a.shape(0));
  spec.nx = static_cast<int>(a.shape(1));
  spec.resolution = resolution;
  spec.origin_x = origin.first;
  spec.origin_y = origin.second;
  validate(spec);
  OccupancyGrid g(spec, Cell::free);
  const auto r = a.unchecked<2>();
  for (int iy = 0; iy < spec.ny; ++iy)
    for (int ix = 0; ix < spec.nx; ++ix) {
      const std::uint8_t v = r(iy, ix);
      if (v > 2)
        throw InputError("Grid.from_numpy: cell [" + std::to_string(iy) + ", " +
                         std::to_string(ix) + "] = " + std::to_string(v) +
                         " is not 0 (free), 1 (occupied) or 2 (unknown)");
      g.at(ix, iy) = static_cast<Cell>(v);
    }
  return g;
}

py::array_t<std::uint8_t> grid_to_numpy(const OccupancyGrid& g) {
  py::array_t<std::uint8_t> out(
      {static_cast<py::ssize_t>(g.spec.ny), static_cast<py::ssize_t>(g.spec.nx)});
  auto w = out.mutable_unchecked<2>();
  for (int iy = 0; iy < g.spec.ny; ++iy)
    for (int ix = 0; ix < g.spec.nx; ++ix) w(iy, ix) = static_cast<std::uint8_t>(g.at(ix, iy));
  return out;
}

// What plan() returns: the decision, and the planner that made it, which holds its fan.
struct PlanResult {
  Decision decision;
  std::shared_ptr<const Planner> planner;
  const Fan& fan() const { return planner->fan(); }
};

template <class F>
py::array_t<double> per_tentacle(const Decision& d, F&& f) {
  py::array_t<double> out(static_cast<py::ssize_t>(d.records.size()));
  auto w = out.mutable_unchecked<1>();
  for (std::size_t i = 0; i < d.records.size(); ++i)
    w(static_cast<py::ssize_t>(i)) = f(d.records[i]);
  return out;
}

// A reusable planner: one zone-table set per grid geometry, shared by every call (the tables are
// thread-safe; each call plans on its own Planner over them, so calls may run in parallel).
class PyPlanner {
 public:
  PyPlanner(const std::string& family, const std::string& engine, const std::string& off_bin,
            int threads, const py::object& params)
      : config_(config_from(params, "Planner params")) {
    config_.family = parse_family(family);
    config_.engine.engine = parse_engine(engine);
    config_.engine.off_bin = parse_off_bin(off_bin);
    config_.engine.threads = threads;
    validate(config_.fan);
    validate(config_.planner);
  }

  PlanResult plan(const Grid& grid, double speed, double steer, const ReferencePath& ref) {
    auto p = planner_for(grid);
    Decision d = p->plan(grid.bits, speed, steer, ref);
    return {std::move(d), std::move(p)};
  }

  // [µs] each of `calls` C++ planning cycles on one planner, timed in C++: what a Python call
  // costs above it is the module's overhead.
  std::vector<double> bench(const Grid& grid, double speed, double steer, const ReferencePath& ref,
                            int calls) {
    if (calls < 1 || calls > 10000000) fail_value("calls", calls, "must be in [1, 1e7]");
    auto p = planner_for(grid);
    std::vector<double> us;
    us.reserve(static_cast<std::size_t>(calls));
    for (int i = 0; i < calls; ++i) {
      const auto t0 = std::chrono::steady_clock::now();
      const Decision d = p->plan(grid.bits, speed, steer, ref);
      us.push_back(microseconds_since(t0));
      if (d.selected < -1) throw std::logic_error("unreachable");  // keeps the call
    }
    return us;
  }

 private:
  // The planner's parameters are fixed: its tables differ by grid geometry only.
  std::shared_ptr<FanTables> tables_for(const GridSpec& spec) {
    if (config_.engine.engine == Engine::reference) return nullptr;
    std::lock_guard<std::mutex> lock(mutex_);
    for (const auto& [g, t] : tables_)
      if (g.nx == spec.nx && g.ny == spec.ny && g.resolution == spec.resolution &&
          g.origin_x == spec.origin_x && g.origin_y == spec.origin_y)
        return t;
    tables_.emplace_back(
        spec, std::make_shared<FanTables>(config_.family, config_.fan, config_.planner.sample_step,
                                          spec, config_.engine.bins));
    return tables_.back().second;
  }

  std::shared_ptr<Planner> planner_for(const Grid& grid) {
    return std::make_shared<Planner>(config_.family, config_.fan, config_.planner, grid.cells.spec,
                                     config_.engine, tables_for(grid.cells.spec));
  }

  SimConfig config_;
  std::mutex mutex_;
  std::vector<std::pair<GridSpec, std::shared_ptr<FanTables>>> tables_;
};

// The driving agent over a whole grid each step (Grid): the observation and command as dicts.
class PyAgent {
 public:
  PyAgent(const py::object& params, const std::string& family, const std::string& engine,
          const py::object& reference, double target_speed, double speed_limit, const Grid& grid)
      : spec_(grid.cells.spec) {
    SimConfig c = config_from(params, "Agent params");
    c.family = parse_family(family);
    c.engine.engine = parse_engine(engine);
    Mission m;
    m.reference = reference_from(reference);
    require_positive("target_speed", target_speed);
    m.target_speed = target_speed;
    m.speed_limit = speed_limit;
    agent_ = std::make_unique<Agent>(c, m, spec_);  // its planner builds the grid's tables
  }

  py::dict step(const py::dict& obs) {
    Observation o;
    o.t = number(obs, "t", "observation", 0.0);
    o.ego = ego_from(py::cast<py::dict>(obs["ego"]), "observation ego");
    // The grid is read on planning steps; a step without one keeps the last.
    if (obs.contains("grid") || !source_) {
      if (!obs.contains("grid"))
        throw InputError("observation: missing \"grid\" (the first step needs one)");
      const py::object grid = obs["grid"];
      const Grid& g = py::cast<const Grid&>(grid);
      const GridSpec& s = g.cells.spec;
      if (s.nx != spec_.nx || s.ny != spec_.ny || s.resolution != spec_.resolution ||
          s.origin_x != spec_.origin_x || s.origin_y != spec_.origin_y)
        throw InputError("observation grid: not the geometry the agent was made for");
      if (!grid.is(last_grid_)) {  // a new grid: handed over whole (the old one held)
        source_ = std::make_unique<FixedGrid>(g.cells);
        last_grid_ = grid;
      }
    }
    if (obs.contains("objects")) {
      int k = 0;
      for (const py::handle h : py::cast<py::list>(obs["objects"]))
        o.objects.push_back(
            object_from(py::cast<py::dict>(h), "observation objects[" + std::to_string(k++) + "]"));
    }
    o.grid = source_.get();
    Command cmd;
    {
      py::gil_scoped_release release;
      cmd = agent_->step(o);
    }
    return command_dict(cmd, agent_->record());
  }

 private:
  GridSpec spec_;
  std::unique_ptr<Agent> agent_;
  std::unique_ptr<FixedGrid> source_;
  py::object last_grid_;
};

py::object trajectory_array(const RunResult& r) {
  const char* names[] = {"t", "x", "y", "psi", "v", "yaw_rate", "beta", "steer", "e"};
  py::list columns;
  for (int k = 0; k < 9; ++k) {
    py::array_t<double> col(static_cast<py::ssize_t>(r.rows.size()));
    auto w = col.mutable_unchecked<1>();
    for (std::size_t i = 0; i < r.rows.size(); ++i) {
      const TrajectoryRow& row = r.rows[i];
      const double v[] = {row.t,        row.x,    row.y,     row.psi, row.v,
                          row.yaw_rate, row.beta, row.steer, row.e};
      w(static_cast<py::ssize_t>(i)) = v[k];
    }
    columns.append(col);
  }
  py::array_t<int> selected(static_cast<py::ssize_t>(r.rows.size()));
  py::array_t<bool> fallback(static_cast<py::ssize_t>(r.rows.size()));
  py::array_t<double> v_cmd(static_cast<py::ssize_t>(r.rows.size()));
  py::list reason;
  for (std::size_t i = 0; i < r.rows.size(); ++i) {
    const auto k = static_cast<py::ssize_t>(i);
    selected.mutable_at(k) = r.rows[i].selected;
    fallback.mutable_at(k) = r.rows[i].fallback;
    v_cmd.mutable_at(k) = r.rows[i].v_cmd;
    reason.append(to_string(r.rows[i].reason));
  }
  columns.append(selected);
  columns.append(fallback);
  columns.append(v_cmd);
  // Wide enough for the longest reason name.
  columns.append(py::module_::import("numpy").attr("array")(reason, "U16"));
  py::list all_names;
  for (const char* n : names) all_names.append(n);
  for (const char* n : {"selected", "fallback", "v_cmd", "speed_reason"}) all_names.append(n);
  return py::module_::import("numpy").attr("rec").attr("fromarrays")(columns,
                                                                     py::arg("names") = all_names);
}

py::tuple simulate_run(const py::object& scenario, const std::string& family,
                       const py::object& params, const std::string& engine,
                       const std::string& off_bin, const std::string& data_root,
                       const py::object& agent) {
  SimConfig cfg;
  std::optional<AddedAgents> added;
  if (agent.is_none()) {
    set_agent(cfg, family);
  } else if (py::isinstance<py::str>(agent)) {
    set_agent(cfg, agent.cast<std::string>());
  } else {
    added.emplace(py::str(agent.get_type().attr("__name__")).cast<std::string>(), agent);
    set_agent(cfg, added->names().front());
  }
  cfg.engine.engine = parse_engine(engine);
  cfg.engine.off_bin = parse_off_bin(off_bin);
  ScenarioLoad load(data_root);
  if (!params.is_none()) read_params_text(to_json(params).dump(), "params", load);
  Scenario sc;
  if (py::isinstance<py::dict>(scenario)) {
    sc = parse_scenario(to_json(scenario).dump(), "scenario", cfg, std::filesystem::current_path(),
                        data_root);
    apply_params(load, "scenario", cfg);
  } else {
    sc = load_scenario(py::str(scenario).cast<std::string>(), cfg, load);
  }
  RunResult r;
  {
    py::gil_scoped_release release;
    r = run_scenario(sc, cfg);
  }
  return py::make_tuple(from_json(studies::run_json(sc, cfg, r)), trajectory_array(r));
}

// compare() and tune(): keyword arguments become the subcommand's options (a_b=... → --a-b ...;
// True → the flag; lists joined by commas). compare's agents={"name": obj} run as families of
// those names, after the families named (by default the three tentacle families).
int run_subcommand(const std::string& name, const py::kwargs& kw) {
  std::vector<std::string> args{name};
  std::optional<AddedAgents> added;
  py::dict options;
  for (const auto& [k, v] : kw) options[k] = v;
  if (name == "compare" && options.contains("agents")) {
    added.emplace(py::cast<py::dict>(options["agents"]));
    py::list families;
    if (options.contains("families"))
      for (const auto& f : options["families"]) families.append(f);
    else
      for (const char* f : {"clothoid", "circular", "vh2008"}) families.append(f);
    for (const std::string& n : added->names()) families.append(n);
    options["families"] = families;
    PyDict_DelItemString(options.ptr(), "agents");
  }
  for (const auto& [k, v] : options) {
    std::string flag = "--" + py::str(k).cast<std::string>();
    std::replace(flag.begin(), flag.end(), '_', '-');
    if (py::isinstance<py::bool_>(v)) {
      if (v.cast<bool>()) args.push_back(flag);
      continue;
    }
    args.push_back(flag);
    if (py::isinstance<py::list>(v) || py::isinstance<py::tuple>(v)) {
      std::string joined;
      for (const auto& e : v)
        joined += (joined.empty() ? "" : ",") + py::str(e).cast<std::string>();
      args.push_back(joined);
    } else {
      args.push_back(py::str(v).cast<std::string>());
    }
  }
  py::gil_scoped_release release;
  return cli::run_command(args);
}

// Tentacle, Fan and fan(): the fan as the planner draws it.
void bind_fan(py::module_& m) {
  py::class_<Tentacle>(m, "Tentacle")
      .def_readonly("index", &Tentacle::index)
      .def_readonly("kappa0", &Tentacle::kappa0)
      .def_readonly("sharpness", &Tentacle::sharpness)
      .def_readonly("length", &Tentacle::length)
      .def("points", &tentacle_points, py::arg("step") = 0.25,
           "(n, 5) array of s, x, y, theta, kappa every `step` m, the last point at the end");

  py::class_<Fan>(m, "Fan")
      .def_property_readonly("family", [](const Fan& f) { return to_string(f.family); })
      .def_readonly("speed", &Fan::speed)
      .def_readonly("steer", &Fan::steer)
      .def_readonly("length", &Fan::length)
      .def_readonly("collision_distance", &Fan::collision_distance)
      .def_readonly("kappa0", &Fan::kappa0)
      .def_readonly("kappa_max", &Fan::kappa_max)
      .def_readonly("kappa_limit", &Fan::kappa_limit)
      .def_readonly("dc", &Fan::dc)
      .def_readonly("tentacles", &Fan::tentacles);

  m.def(
      "fan",
      [](double speed, double steer, const std::string& family, const py::kwargs& kw) {
        return make_fan(parse_family(family), fan_params(kw), speed, steer);
      },
      py::arg("speed"), py::arg("steer") = 0.0, py::arg("family") = "clothoid",
      "The fan at speed [m/s] and steering angle [rad]; keyword arguments are FanParams fields");
}

// Grid: from numpy, a ROS map or a point cloud, and back.
void bind_grid(py::module_& m) {
  py::class_<Grid>(m, "Grid")
      .def_static(
          "from_numpy",
          [](const py::array& a, double resolution, std::pair<double, double> origin) {
            return Grid(grid_from_numpy(a, resolution, origin));
          },
          py::arg("array"), py::arg("resolution"), py::arg("origin"),
          "(ny, nx) uint8: 0 free, 1 occupied, 2 unknown; origin: the lower-left corner [m]")
      .def_static(
          "from_ros_map", [](const std::string& yaml) { return Grid(load_ros_map(yaml)); },
          py::arg("yaml"))
      .def_static(
          "from_point_cloud",
          [](const std::string& path, const std::string& format, int grid_size, double resolution,
             const py::kwargs& cloud) {
            const CloudFormat f = parse_cloud_format(format);
            if (grid_size < 1 || grid_size > 8192)
              fail_value("grid_size", grid_size, "must be in [1, 8192]");
            require_positive("resolution", resolution);
            CloudParams p = default_cloud_params(f);  // then the keywords: ground_model="flat", ...
            set_fields(cloud_fields(), cloud, p);
            return Grid(cloud_to_grid(read_point_cloud(path, f),
                                      GridSpec::ego_centred(grid_size, grid_size, resolution), p));
          },
          py::arg("path"), py::arg("format") = "kitti", py::arg("grid_size") = 800,
          py::arg("resolution") = 0.25,
          "the cloud's ego grid; keywords set CloudParams fields (ground_model, "
          "obstacle_min_height, ...), as plan's flags do")
      .def("to_numpy", [](const Grid& g) { return grid_to_numpy(g.cells); })
      .def("save_ros_map",
           [](const Grid& g, const std::string& yaml) { write_ros_map(g.cells, yaml); })
      .def_property_readonly("resolution", [](const Grid& g) { return g.cells.spec.resolution; })
      .def_property_readonly("origin", [](const Grid& g) {
        return std::make_pair(g.cells.spec.origin_x, g.cells.spec.origin_y);
      });
}

// The ground model's per-point verdict: a cloud as an (n, 3+) array of x, y, z [m] in the sensor
// frame (x forward, y left, z up), or a scan's path in `format`.
PointCloud cloud_from(const py::object& points, const std::string& format) {
  if (py::isinstance<py::str>(points))
    return read_point_cloud(points.cast<std::string>(), parse_cloud_format(format));
  const auto a = py::array_t<float, py::array::c_style | py::array::forcecast>::ensure(points);
  if (!a || a.ndim() != 2 || a.shape(1) < 3)
    throw InputError("segment_ground: points must be an (n, 3) or wider array of x, y, z [m]");
  const auto r = a.unchecked<2>();
  PointCloud c;
  for (py::ssize_t i = 0; i < a.shape(0); ++i) {
    for (int k = 0; k < 3; ++k)
      if (!std::isfinite(r(i, k)))
        throw InputError("segment_ground: point " + std::to_string(i) + " coordinate " + "xyz"[k] +
                         " = " + show(r(i, k)) + " is not finite");
    c.x.push_back(r(i, 0));
    c.y.push_back(r(i, 1));
    c.z.push_back(r(i, 2));
  }
  return c;
}

void bind_ground(py::module_& m) {
  m.def(
      "segment_ground",
      [](const py::object& points, const std::string& format, const py::kwargs& kw) {
        const PointCloud c = cloud_from(points, format);
        CloudParams p = default_cloud_params(parse_cloud_format(format));
        set_fields(cloud_fields(), kw, p);
        const GroundSegmentation g = segment_ground(c, p);
        const auto n = static_cast<py::ssize_t>(g.label.size());
        py::array_t<std::uint8_t> label(n);
        py::array_t<float> height(n);
        for (py::ssize_t i = 0; i < n; ++i) {
          label.mutable_at(i) = static_cast<std::uint8_t>(g.label[i]);
          height.mutable_at(i) = g.height[i];
        }
        py::dict out;
        out["label"] = label;
        out["height"] = height;
        py::list classes;
        for (const char* name : EnumNames<PointClass>::names) classes.append(name);
        out["classes"] = py::tuple(classes);
        out["ground_model"] = to_string(p.ground_model);
        return out;
      },
      py::arg("points"), py::arg("format") = "kitti",
      "Per-point ground segmentation: {label: uint8 (n,) indexing classes (ground, obstacle, "
      "overhang, ego, low), height: float32 (n,) [m] above the local ground}; points: (n, 3+) "
      "x, y, z in the sensor frame, or a scan's path; keywords set CloudParams fields "
      "(ground_model, ...)");
}

// Agent: the closed loop's driving stack, one observation at a time.
void bind_agent(py::module_& m) {
  py::class_<PyAgent>(m, "Agent")
      .def(py::init<const py::object&, const std::string&, const std::string&, const py::object&,
                    double, double, const Grid&>(),
           py::arg("params") = py::none(), py::arg("family") = "clothoid",
           py::arg("engine") = "fast", py::arg("reference") = py::none(),
           py::arg("target_speed") = 6.0, py::arg("speed_limit") = INFINITY, py::arg("grid"),
           "The driving agent (the closed loop's): params as a params file's sections; the "
           "reference (n, 2) in the world frame (default: the x axis); grid: a grid of the "
           "geometry every observation's will have")
      .def("step", &PyAgent::step, py::arg("observation"),
           "One control step: {t, ego: {x, y, psi, v, steer, yaw_rate, vy, accel, lateral_accel}, "
           "grid: Grid, objects: "
           "[{shape, center, radius | length, width, heading | points, velocity, moving}]} -> "
           "{steer, steer_reason, speed, speed_target, speed_reason, brake, reverse, planned, "
           "selected, "
           "fallback, searched}; it plans every plan period (the params' simulation.plan_period "
           "over controller.period steps), the first step included");
}

// Decision: one planning cycle's outcome, per tentacle as numpy arrays.
void bind_decision(py::module_& m) {
  py::class_<PlanResult>(m, "Decision")
      .def_property_readonly("selected", [](const PlanResult& r) { return r.decision.selected; })
      .def_property_readonly("fallback", [](const PlanResult& r) { return r.decision.fallback; })
      .def_property_readonly("deceleration",
                             [](const PlanResult& r) { return r.decision.deceleration; })
      .def_property_readonly("fan", &PlanResult::fan, py::return_value_policy::reference_internal)
      .def_property_readonly(
          "navigable",
          [](const PlanResult& r) {
            py::array_t<bool> out(static_cast<py::ssize_t>(r.decision.records.size()));
            for (std::size_t i = 0; i < r.decision.records.size(); ++i)
              out.mutable_at(static_cast<py::ssize_t>(i)) = r.decision.records[i].navigable;
            return out;
          })
      .def_property_readonly(
          "obstacle_distance",
          [](const PlanResult& r) {
            return per_tentacle(r.decision, [](const TentacleRecord& t) {
              return t.obstacle_distance.value_or(NAN);
            });
          },
          "[m] per tentacle, NaN where no obstacle lies on it")
      .def_property_readonly("clearance",
                             [](const PlanResult& r) {
                               return per_tentacle(
                                   r.decision, [](const TentacleRecord& t) { return t.clearance; });
                             })
      .def_property_readonly("curvature",
                             [](const PlanResult& r) {
                               return per_tentacle(
                                   r.decision, [](const TentacleRecord& t) { return t.curvature; });
                             })
      .def_property_readonly(
          "trajectory",
          [](const PlanResult& r) {
            return per_tentacle(r.decision, [](const TentacleRecord& t) { return t.trajectory; });
          })
      .def_property_readonly("combined",
                             [](const PlanResult& r) {
                               return per_tentacle(
                                   r.decision, [](const TentacleRecord& t) { return t.combined; });
                             })
      .def(
          "to_dict",
          [](const PlanResult& r, const std::string& engine) {
            return from_json(decision_json(r.fan(), r.decision, engine));
          },
          py::arg("engine") = "",
          "the decision as `tentacles plan --json` prints it (without provenance)");
}

// Planner and plan(): the planner alone, without the agent around it.
void bind_planner(py::module_& m) {
  py::class_<PyPlanner>(m, "Planner")
      .def(py::init<const std::string&, const std::string&, const std::string&, int,
                    const py::object&>(),
           py::arg("family") = "clothoid", py::arg("engine") = "fast", py::arg("off_bin") = "exact",
           py::arg("threads") = 1, py::arg("params") = py::none())
      .def(
          "plan",
          [](PyPlanner& p, const Grid& grid, double speed, double steer,
             const py::object& reference) {
            const ReferencePath ref = reference_from(reference);
            py::gil_scoped_release release;
            return p.plan(grid, speed, steer, ref);
          },
          py::arg("grid"), py::arg("speed"), py::arg("steer") = 0.0,
          py::arg("reference") = py::none())
      .def(
          "bench",
          [](PyPlanner& p, const Grid& grid, double speed, double steer,
             const py::object& reference, int calls) {
            const ReferencePath ref = reference_from(reference);
            std::vector<double> us;
            {
              py::gil_scoped_release release;
              us = p.bench(grid, speed, steer, ref, calls);
            }
            return py::array_t<double>(static_cast<py::ssize_t>(us.size()), us.data());
          },
          py::arg("grid"), py::arg("speed"), py::arg("steer") = 0.0,
          py::arg("reference") = py::none(), py::arg("calls") = 1000,
          "[µs] per C++ planning cycle on this planner, timed in C++");

  m.def(
      "plan",
      [](const Grid& grid, double speed, double steer, const py::object& reference,
         const std::string& engine, const std::string& family, const py::object& params,
         const std::string& off_bin) {
        PyPlanner p(family, engine, off_bin, 1, params);
        const ReferencePath ref = reference_from(reference);
        py::gil_scoped_release release;
        return p.plan(grid, speed, steer, ref);
      },
      py::arg("grid"), py::arg("speed"), py::arg("steer") = 0.0, py::arg("reference") = py::none(),
      py::arg("engine") = "fast", py::arg("family") = "clothoid", py::arg("params") = py::none(),
      py::arg("off_bin") = "exact");
}

// simulate, provenance, compare and tune: the harness's commands.
void bind_harness(py::module_& m) {
  m.def("simulate", &simulate_run, py::arg("scenario"), py::arg("family") = "clothoid",
        py::arg("params") = py::none(), py::arg("engine") = "fast", py::arg("off_bin") = "nearest",
        py::arg("data_root") = "", py::arg("agent") = py::none(),
        "Runs a scenario (a path, or a dict in the scenario format): (metrics dict, trajectory "
        "array). agent: an agent's name (as family), or any object with step(observation) -> "
        "{steer, speed}, run every control step (observation: {t, ego, planned, mission, and "
        "on planning steps grid and objects}, as Agent.step reads it)");
  m.def(
      "provenance",
      [](int threads, std::uint64_t seed, const py::object& config) {
        return from_json(provenance(threads, seed, to_json(config)));
      },
      py::arg("threads"), py::arg("seed"), py::arg("config"),
      "the provenance object every result records: git SHA, build, compiler, CPU, threads, seed, "
      "config");
  m.def(
      "check_solution",
      [](const std::string& scenario, const std::string& solution) {
        const Scenario sc = load_commonroad(scenario);
        const CommonRoadSolution s = load_commonroad_solution(solution);
        SolutionVerdict v;
        {
          py::gil_scoped_release release;
          v = check_solution(sc, s);
        }
        return from_json(verdict_json(v));
      },
      py::arg("scenario"), py::arg("solution"),
      "CommonRoad's checks on a solution file: the verdict `check-solution --json` prints "
      "(valid, and per check passed, first_failing_step, detail)");
  m.def(
      "compare", [](const py::kwargs& kw) { return run_subcommand("compare", kw); },
      "`tentacles compare` with its options as keyword arguments (out=..., families=[...], ...); "
      "agents={name: obj} adds Python agents (objects with step(observation)) as families");
  m.def(
      "tune", [](const py::kwargs& kw) { return run_subcommand("tune", kw); },
      "`tentacles tune` with its options as keyword arguments");
}

}  // namespace

PYBIND11_MODULE(tentacles, m) {
  m.doc() = "The clothoid-tentacle local planner (Chebly et al., IEEE IV 2015) and its harness";
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const InputError& e) {
      PyErr_SetString(PyExc_ValueError, e.what());
    }
  });
  bind_fan(m);
  bind_grid(m);
  bind_ground(m);
  bind_agent(m);
  bind_decision(m);
  bind_planner(m);
  bind_harness(m);
}
