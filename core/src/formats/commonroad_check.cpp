#include "tentacles/formats/commonroad_check.hpp"

#include <algorithm>
#include <cmath>
#include <optional>
#include <pugixml.hpp>

#include "commonroad_xml.hpp"
#include "tentacles/base/io.hpp"
#include "tentacles/formats/commonroad.hpp"
#include "tentacles/formats/commonroad_costs.hpp"
#include "tentacles/formats/commonroad_vehicle.hpp"
#include "tentacles/sim/collision.hpp"

namespace tentacles {

using commonroad_xml::Reader;

namespace {

std::vector<std::string> split(const std::string& s, char sep) {
  std::vector<std::string> out(1);
  for (const char c : s) {
    if (c == sep)
      out.emplace_back();
    else
      out.back().push_back(c);
  }
  return out;
}

// The benchmark id MODEL:COST:SCENARIO:VERSION; the model KS with the vehicle type after it.
void read_benchmark_id(const Reader& r, const pugi::xml_node& root, CommonRoadSolution& s) {
  const pugi::xml_attribute a = root.attribute("benchmark_id");
  if (!a) r.fail(root, "needs an attribute benchmark_id");
  s.benchmark_id = a.value();
  const std::vector<std::string> parts = split(s.benchmark_id, ':');
  if (parts.size() != 4 || parts[0].size() < 3)
    r.fail(root, "benchmark_id \"" + printable(s.benchmark_id) +
                     "\" is not MODEL:COST:SCENARIO:VERSION (e.g. KS2:SM1:ZAM_Ramp-1_1-T-1:2020a)");
  const std::string model = parts[0].substr(0, parts[0].size() - 1);
  const char type = parts[0].back();
  static const std::vector<std::string> models{"PM", "KS", "ST", "MB", "KST"};
  if (std::find(models.begin(), models.end(), model) == models.end())
    r.fail(root, "benchmark_id names the vehicle model \"" + printable(model) +
                     "\", which CommonRoad does not define (PM, KS, ST, MB, KST)");
  if (model != "KS")
    r.fail(root, "benchmark_id names the vehicle model " + model +
                     ": only KS trajectories are checked here");
  if (type < '1' || type > '3')
    r.fail(root, "benchmark_id names the vehicle type \"" + std::string(1, type) +
                     "\"; CommonRoad's are 1, 2, 3");
  s.vehicle_type = type - '0';
  s.cost = parts[1];
  s.scenario_id = parts[2];
  s.version = parts[3];
}

KsSolutionState read_state(const Reader& r, const pugi::xml_node& st) {
  KsSolutionState s;
  s.x = r.number(st, "x");
  s.y = r.number(st, "y");
  s.steer = r.number(st, "steeringAngle");
  s.v = r.number(st, "velocity");
  s.psi = r.number(st, "orientation");
  const double t = r.number(st, "time");
  if (t != std::round(t) || std::abs(t) > 1e7)
    r.fail(st.child("time"), "= " + show(t) + " is not a time step");
  s.time_step = static_cast<int>(t);
  return s;
}

void read_states(const Reader& r, const pugi::xml_node& traj, CommonRoadSolution& s) {
  for (const pugi::xml_node& st : traj.children()) {
    if (st.type() != pugi::node_element) continue;
    if (std::string(st.name()) != "ksState") r.fail(st, "is not a <ksState>");
    const KsSolutionState k = read_state(r, st);
    if (!s.states.empty() && k.time_step <= s.states.back().time_step)
      r.fail(st, "time step " + std::to_string(k.time_step) + " is out of order (after " +
                     std::to_string(s.states.back().time_step) + ")");
    if (!s.states.empty() && k.time_step > s.states.back().time_step + 1)
      r.fail(st, "time step " + std::to_string(k.time_step) + " follows " +
                     std::to_string(s.states.back().time_step) + ": the state at time step " +
                     std::to_string(s.states.back().time_step + 1) + " is missing");
    s.states.push_back(k);
  }
  if (s.states.empty()) r.fail(traj, "holds no <ksState>");
}

}  // namespace

CommonRoadSolution parse_commonroad_solution(const std::string& text, const std::string& source) {
  const Reader r(text, source);
  pugi::xml_document doc;
  const pugi::xml_parse_result parsed = doc.load_buffer(text.data(), text.size());
  if (!parsed)
    throw InputError(r.where_offset(parsed.offset) + ": XML error: " + parsed.description());
  const pugi::xml_node root = doc.child("CommonRoadSolution");
  if (!root) throw InputError(source + ": not a CommonRoad solution (no <CommonRoadSolution>)");
  CommonRoadSolution s;
  s.source = source;
  read_benchmark_id(r, root, s);
  const pugi::xml_node traj = root.child("ksTrajectory");
  if (!traj) r.fail(root, "holds no <ksTrajectory>");
  s.planning_problem_id = r.id(traj, "planningProblem");
  read_states(r, traj, s);
  return s;
}

CommonRoadSolution load_commonroad_solution(const std::filesystem::path& path) {
  const std::string text = read_file(path, std::size_t(1) << 28);
  if (text.empty()) throw InputError(path.string() + ": empty file");
  return parse_commonroad_solution(text, path.string());
}

std::vector<KsSolutionState> solution_states(const std::vector<TrajectoryRow>& rows, double dt) {
  std::vector<KsSolutionState> out;
  const std::vector<TrajectoryRow> st = at_time_steps(rows, dt);
  for (std::size_t k = 0; k < st.size(); ++k)
    out.push_back({static_cast<int>(k), st[k].x, st[k].y, st[k].steer, st[k].v, st[k].psi});
  return out;
}

// Traffic lights are no obstacles to the checker. A set-based occupancy of one exact time step k,
// which the loop keeps for the step's duration [k·dt, (k+1)·dt], is there at step k only; every
// other window holds its ends.
bool obstacle_at_step(const Obstacle& o, double t, double dt) {
  if (o.label.rfind("traffic light", 0) == 0) return false;
  if (o.label.find(commonroad_xml::kSetBased) == std::string::npos) return o.present_at(t);
  for (const auto& w : o.present) {
    const bool one_step = std::abs(w[1] - w[0] - dt) < 1e-9;
    if (t >= w[0] - 1e-9 && (one_step ? t < w[1] - 1e-9 : t <= w[1] + 1e-9)) return true;
  }
  return false;
}

bool SolutionVerdict::valid() const {
  return std::all_of(checks.begin(), checks.end(), [](const CheckVerdict& c) { return c.passed; });
}

const CheckVerdict& SolutionVerdict::check(const std::string& name) const {
  for (const CheckVerdict& c : checks)
    if (c.name == name) return c;
  throw std::out_of_range("no check " + name);
}

namespace {

// np.allclose(expected, actual, atol): |expected - actual| <= atol + 1e-5 |actual|.
bool close(double expected, double actual, double atol) {
  return std::abs(expected - actual) <= atol + 1e-5 * std::abs(actual);
}

CheckVerdict start_check(const Scenario& sc, const KsSolutionState& s0) {
  CheckVerdict c{"start", true, -1, ""};
  const VehicleState& e = sc.ego;
  auto fail = [&](const std::string& what) {
    c.passed = false;
    c.first_failing_step = s0.time_step;
    c.detail = what;
  };
  if (s0.time_step != 0)
    fail("the first state is at time step " + std::to_string(s0.time_step) + ", not 0");
  else if (!close(e.x, s0.x, 0.1) || !close(e.y, s0.y, 0.1))
    fail("position (" + show(s0.x) + ", " + show(s0.y) + ") is " +
         show(std::hypot(s0.x - e.x, s0.y - e.y)) + " m from the initial (" + show(e.x) + ", " +
         show(e.y) + "); at most 0.1 in x and y");
  else if (!close(e.psi, s0.psi, 0.1))
    fail("orientation " + show(s0.psi) + " against the initial " + show(e.psi) + "; at most 0.1");
  else if (!close(e.vx, s0.v, 2.0))
    fail("velocity " + show(s0.v) + " against the initial " + show(e.vx) + "; at most 2.0");
  return c;
}

CheckVerdict feasibility_check(const std::vector<KsSolutionState>& st, const VehicleParams& p,
                               double dt, SolutionVerdict& v) {
  CheckVerdict c{"feasible", true, -1, ""};
  for (std::size_t k = 0; k + 1 < st.size(); ++k) {
    const KsTransition t = ks_transition(st[k], st[k + 1], p, dt);
    ++v.pairs;
    v.feasible_pairs += t.feasible;
    if (!t.feasible && c.passed) {
      c = {"feasible", false, st[k + 1].time_step,
           "no input within the bounds reaches it: the best lands " + show(t.error_x) + " m, " +
               show(t.error_y) + " m, " + show(t.error_psi) + " rad away (steering rate " +
               show(t.steer_rate) + " rad/s, acceleration " + show(t.accel) + " m/s^2)"};
    }
  }
  return c;
}

CheckVerdict collision_check(const Scenario& sc, const std::vector<KsSolutionState>& st,
                             const VehicleParams& p, double dt) {
  for (const KsSolutionState& s : st) {
    const double t = s.time_step * dt;
    const std::vector<Vec2> rect = footprint(p, {s.x, s.y, s.psi});
    for (const Obstacle& o0 : sc.world.obstacles) {
      if (!obstacle_at_step(o0, t, dt)) continue;
      const Obstacle o = o0.snapshot(t);
      if (o.shape != Obstacle::Shape::polygon && (o.center - Vec2(s.x, s.y)).norm() > 60.0)
        continue;
      if (footprint_distance(rect, o) <= 0.0)
        return {"obstacle_collision", false, s.time_step, "touches " + o.label};
    }
  }
  return {"obstacle_collision", true, -1, ""};
}

// The lanelet network's area: every lanelet's polygon, with its bounding box.
struct RoadArea {
  std::vector<std::vector<Vec2>> polygons;
  std::vector<std::pair<Vec2, Vec2>> boxes;

  explicit RoadArea(const std::vector<Lanelet>& lanelets) {
    for (const Lanelet& l : lanelets) {
      polygons.push_back(l.polygon());
      Vec2 lo(INFINITY, INFINITY), hi(-INFINITY, -INFINITY);
      for (const Vec2& q : polygons.back()) lo = lo.cwiseMin(q), hi = hi.cwiseMax(q);
      boxes.push_back({lo, hi});
    }
  }
  // On the road: inside a lanelet or on its edge (1 mm: lanelets share their bounds).
  bool contains(const Vec2& q) const {
    for (std::size_t i = 0; i < polygons.size(); ++i) {
      const auto& [lo, hi] = boxes[i];
      if (q.x() < lo.x() - 1e-3 || q.y() < lo.y() - 1e-3 || q.x() > hi.x() + 1e-3 ||
          q.y() > hi.y() + 1e-3)
        continue;
      if (point_in_polygon(polygons[i], q)) return true;
      const auto& poly = polygons[i];
      for (std::size_t j = 0; j < poly.size(); ++j)
        if (distance_to_segment(q, poly[j], poly[(j + 1) % poly.size()]) <= 1e-3) return true;
    }
    return false;
  }
};

// The first point of the rectangle's outline, every 5 cm, off the road; none: inside.
std::optional<Vec2> off_road(const RoadArea& road, const std::vector<Vec2>& rect) {
  for (std::size_t i = 0; i < rect.size(); ++i) {
    const Vec2 a = rect[i], b = rect[(i + 1) % rect.size()];
    const int n = std::max(1, static_cast<int>(std::ceil((b - a).norm() / 0.05)));
    for (int j = 0; j < n; ++j) {
      const Vec2 q = a + (b - a) * (static_cast<double>(j) / n);
      if (!road.contains(q)) return q;
    }
  }
  return std::nullopt;
}

CheckVerdict boundary_check(const Scenario& sc, const std::vector<KsSolutionState>& st,
                            const VehicleParams& p) {
  const RoadArea road(sc.lanelets);
  for (const KsSolutionState& s : st)
    if (const auto q = off_road(road, footprint(p, {s.x, s.y, s.psi})))
      return {
          "boundary_collision", false, s.time_step,
          "the vehicle leaves the lanelet network at (" + show(q->x()) + ", " + show(q->y()) + ")"};
  return {"boundary_collision", true, -1, ""};
}

CheckVerdict goal_check(const Scenario& sc, const std::vector<KsSolutionState>& st, double dt,
                        SolutionVerdict& v) {
  for (const KsSolutionState& s : st) {
    VehicleState e;
    e.x = s.x;
    e.y = s.y;
    e.psi = s.psi;
    e.vx = s.v;
    if (sc.goal && sc.goal->reached(s.time_step * dt, e)) {
      v.goal_step = s.time_step;
      return {"goal_reached", true, -1, "at time step " + std::to_string(s.time_step)};
    }
  }
  return {"goal_reached", false, -1,
          "no state is in the goal region (time steps 0 to " +
              std::to_string(st.empty() ? 0 : st.back().time_step) + ")"};
}

}  // namespace

SolutionVerdict check_states(const Scenario& sc, const std::vector<KsSolutionState>& states,
                             const VehicleParams& vehicle) {
  if (!sc.commonroad) throw InputError(sc.source + ": not a CommonRoad scenario");
  if (states.empty()) throw InputError(sc.source + ": the solution holds no state");
  const double dt = sc.commonroad->dt;
  SolutionVerdict v;
  v.checks.push_back(start_check(sc, states.front()));
  v.checks.push_back(feasibility_check(states, vehicle, dt, v));
  v.checks.push_back(collision_check(sc, states, vehicle, dt));
  v.checks.push_back(boundary_check(sc, states, vehicle));
  v.checks.push_back(goal_check(sc, states, dt, v));
  return v;
}

SolutionVerdict check_solution(const Scenario& sc, const CommonRoadSolution& s) {
  if (!sc.commonroad) throw InputError(sc.source + ": not a CommonRoad scenario");
  const CommonRoadInfo& info = *sc.commonroad;
  if (s.scenario_id != info.benchmark_id)
    throw InputError(s.source + ": a solution for " + printable(s.scenario_id) + ", not for " +
                     info.benchmark_id + " (" + sc.source + ")");
  if (s.planning_problem_id != info.planning_problem_id)
    throw InputError(s.source + ": a solution for planning problem " +
                     std::to_string(s.planning_problem_id) + "; " + sc.source + " poses " +
                     std::to_string(info.planning_problem_id));
  return check_states(sc, s.states, commonroad_vehicle(s.vehicle_type));
}

void record_verdict(const SolutionVerdict& v, RunMetrics& m) {
  m.official = true;
  m.official_valid = v.valid();
  m.official_feasible_pairs = v.feasible_pairs;
  m.official_pairs = v.pairs;
  m.official_failed.clear();
  m.official_first_step = -1;
  for (const CheckVerdict& c : v.checks) {
    if (c.passed) continue;
    m.official_failed += (m.official_failed.empty() ? "" : ",") + c.name;
    if (c.first_failing_step >= 0 &&
        (m.official_first_step < 0 || c.first_failing_step < m.official_first_step))
      m.official_first_step = c.first_failing_step;
  }
}

nlohmann::json verdict_json(const SolutionVerdict& v) {
  nlohmann::json checks = nlohmann::json::object();
  for (const CheckVerdict& c : v.checks)
    checks[c.name] = {
        {"passed", c.passed},
        {"first_failing_step",
         c.first_failing_step < 0 ? nlohmann::json() : nlohmann::json(c.first_failing_step)},
        {"detail", c.detail}};
  return {{"valid", v.valid()},
          {"checks", checks},
          {"feasible_pairs", v.feasible_pairs},
          {"pairs", v.pairs},
          {"goal_step", v.goal_step < 0 ? nlohmann::json() : nlohmann::json(v.goal_step)}};
}

}  // namespace tentacles
