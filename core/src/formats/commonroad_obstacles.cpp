#include <set>

#include "commonroad_xml.hpp"
#include "tentacles/formats/commonroad.hpp"
#include "tentacles/formats/lanelet_route.hpp"

namespace tentacles::commonroad_xml {

namespace {

constexpr double kTrafficLightDepth = 0.5;  // [m] a red light is a wall this deep at its stop line

// Windows [t0, t1] within [0, horizon] in which a traffic light shows red, red-yellow or yellow.
std::vector<std::array<double, 2>> stop_windows(const Reader& r, const pugi::xml_node& light,
                                                double dt, double horizon) {
  const pugi::xml_node cycle = r.child(light, "cycle");
  std::vector<std::pair<long, bool>> phases;  // duration [steps], stop
  long total = 0;
  for (const pugi::xml_node& e : cycle.children("cycleElement")) {
    const double dur = whole_steps(r, r.child(e, "duration"));
    if (!(dur > 0)) r.fail(e, "duration = " + show(dur) + " must be a positive number of steps");
    const std::string color = r.child(e, "color").text().as_string();
    static const std::set<std::string> known{"red", "redYellow", "yellow", "green", "inactive"};
    if (!known.count(color)) r.fail(e.child("color"), "= \"" + color + "\" is not a light colour");
    phases.push_back(
        {static_cast<long>(dur), color == "red" || color == "redYellow" || color == "yellow"});
    total += static_cast<long>(dur);
  }
  if (phases.empty()) r.fail(cycle, "has no <cycleElement>");
  const long offset =
      cycle.child("timeOffset") ? static_cast<long>(whole_steps(r, cycle.child("timeOffset"))) : 0;
  std::vector<std::array<double, 2>> out;
  const long steps = static_cast<long>(std::ceil(horizon / dt)) + 1;
  for (long k = 0; k <= steps; ++k) {
    long pos = ((k - offset) % total + total) % total;
    bool stop = false;
    for (const auto& [d, s] : phases) {
      if (pos < d) {
        stop = s;
        break;
      }
      pos -= d;
    }
    if (!stop) continue;
    const double t0 = static_cast<double>(k) * dt, t1 = static_cast<double>(k + 1) * dt;
    if (!out.empty() && std::abs(out.back()[1] - t0) < 1e-9)
      out.back()[1] = t1;
    else
      out.push_back({t0, t1});
  }
  return out;
}

// One recorded vehicle (or other road user): its shape along the states of its trajectory.
// A set-based prediction: the obstacle at its initial state for the first time step, then each
// occupancy's shapes (world frame) while its time (a step k: [k·dt, (k+1)·dt]; an interval
// [a, b]: [a·dt, max(b, a + 1)·dt]) lasts.
std::vector<Obstacle> read_occupancies(const Reader& r, const pugi::xml_node& dn,
                                       const pugi::xml_node& set, const std::string& label,
                                       double dt) {
  std::vector<Obstacle> out;
  const pugi::xml_node init = r.child(dn, "initialState");
  const pugi::xml_node pos = r.child(init, "position");
  if (!pos.child("point")) r.fail(pos, "is not a point (an uncertain position is not supported)");
  const double t0 = r.exact(r.child(init, "time")) * dt;
  for (const Obstacle& s : read_shapes(r, r.child(dn, "shape"))) {
    Obstacle o = placed(s, r.point(pos.child("point")), r.exact(r.child(init, "orientation")));
    o.present = {{t0, t0 + dt}};
    out.push_back(std::move(o));
  }
  for (const pugi::xml_node& occ : set.children("occupancy")) {
    const auto steps = r.range(r.child(occ, "time"));
    const std::array<double, 2> window = {steps[0] * dt, std::max(steps[1], steps[0] + 1) * dt};
    for (Obstacle o : read_shapes(r, r.child(occ, "shape"))) {
      o.present = {window};
      out.push_back(std::move(o));
    }
  }
  if (out.size() == 1) r.fail(set, "holds no <occupancy>");
  for (Obstacle& o : out) o.label = label;
  return out;
}

Obstacle read_dynamic(const Reader& r, const pugi::xml_node& dn, long id, double dt) {
  if (dn.child("probabilityDistribution"))
    r.fail(dn.child("probabilityDistribution"),
           "is a probabilistic prediction; this importer runs recorded trajectories only");
  const std::vector<Obstacle> shapes = read_shapes(r, r.child(dn, "shape"));
  if (shapes.size() != 1 || shapes[0].shape == Obstacle::Shape::polygon ||
      shapes[0].center.norm() > 0.0)
    r.fail(dn.child("shape"), "of a dynamic obstacle must be one centred rectangle or circle here");
  const std::string type = dn.child("type").text().as_string();
  Obstacle o = shapes[0];
  const double shape_heading = o.heading;
  auto add_state = [&](const pugi::xml_node& st) {
    const pugi::xml_node pos = r.child(st, "position");
    if (!pos.child("point")) r.fail(pos, "is not a point (an uncertain position is not supported)");
    const Vec2 p = r.point(pos.child("point"));
    const double t = r.exact(r.child(st, "time")) * dt;
    const double psi = r.exact(r.child(st, "orientation"));
    if (!o.waypoints.empty() && !(t > o.waypoints.back()[0]))
      r.fail(st, "time " + show(t / dt) + " is not after the state before");
    o.waypoints.push_back({t, p.x(), p.y()});
    o.waypoint_headings.push_back(psi + shape_heading);
  };
  const pugi::xml_node init = r.child(dn, "initialState");
  add_state(init);
  // The initial state's velocity is part of the present: the prediction uses it until the
  // recording has a past (sensing.hpp, current_velocity). A negative speed drives backwards.
  if (const pugi::xml_node v = init.child("velocity")) {
    const double speed = r.exact(v), psi = o.waypoint_headings.front() - shape_heading;
    o.velocity = speed * Vec2(std::cos(psi), std::sin(psi));
  }
  if (const pugi::xml_node tr = dn.child("trajectory"))
    for (const pugi::xml_node& st : tr.children("state")) add_state(st);
  o.center = {o.waypoints.front()[1], o.waypoints.front()[2]};
  o.heading = o.waypoint_headings.front();
  // A recorded vehicle exists from its first to its last state (CommonRoad's convention).
  o.present = {{o.waypoints.front()[0], o.waypoints.back()[0]}};
  o.label = "dynamic obstacle " + std::to_string(id) + (type.empty() ? "" : " (" + type + ")");
  return o;
}

}  // namespace

void read_obstacles(const Reader& r, const pugi::xml_node& root, double dt, World& world,
                    CommonRoadInfo& info) {
  for (const pugi::xml_node& so : root.children("staticObstacle")) {
    const long id = r.id(so, "id");
    const pugi::xml_node st = r.child(so, "initialState");
    const pugi::xml_node pos = r.child(st, "position");
    if (!pos.child("point")) r.fail(pos, "of a static obstacle must be a <point>");
    const Vec2 p = r.point(pos.child("point"));
    const double psi = st.child("orientation") ? r.exact(st.child("orientation")) : 0.0;
    for (const Obstacle& s : read_shapes(r, r.child(so, "shape"))) {
      Obstacle o = placed(s, p, psi);
      o.label = "static obstacle " + std::to_string(id);
      world.obstacles.push_back(std::move(o));
    }
    ++info.static_obstacles;
  }
  for (const pugi::xml_node& eo : root.children("environmentObstacle")) {
    const long id = r.id(eo, "id");
    for (Obstacle o : read_shapes(r, r.child(eo, "shape"))) {
      o.label = "environment obstacle " + std::to_string(id);
      world.obstacles.push_back(std::move(o));
    }
  }
  for (const pugi::xml_node& dn : root.children("dynamicObstacle")) {
    const long id = r.id(dn, "id");
    if (const pugi::xml_node set = dn.child("occupancySet")) {
      if (dn.child("trajectory"))
        r.fail(dn, "holds both a <trajectory> and an <occupancySet>; give one prediction");
      const std::string type = dn.child("type").text().as_string();
      for (Obstacle& o : read_occupancies(r, dn, set,
                                          "dynamic obstacle " + std::to_string(id) + " (" +
                                              (type.empty() ? "" : type + ", ") + kSetBased + ")",
                                          dt))
        world.obstacles.push_back(std::move(o));
      ++info.set_based_obstacles;
    } else {
      world.obstacles.push_back(read_dynamic(r, dn, id, dt));
    }
    ++info.dynamic_obstacles;
  }
}

void read_traffic_lights(const Reader& r, const pugi::xml_node& root, const LaneletNetwork& net,
                         const std::map<long, pugi::xml_node>& lanelet_nodes, double dt,
                         double horizon, World& world, CommonRoadInfo& info) {
  std::map<long, pugi::xml_node> lights;
  for (const pugi::xml_node& tl : root.children("trafficLight")) lights[r.id(tl, "id")] = tl;
  info.traffic_lights = static_cast<int>(lights.size());
  for (const Lanelet& l : net.lanelets) {
    const pugi::xml_node ln = lanelet_nodes.at(l.id);
    std::set<long> refs;
    for (const pugi::xml_node& t : ln.children("trafficLightRef")) refs.insert(r.id(t, "ref"));
    const pugi::xml_node stop = ln.child("stopLine");
    for (const pugi::xml_node& t : stop.children("trafficLightRef")) refs.insert(r.id(t, "ref"));
    for (long ref : refs) {
      if (!lights.count(ref))
        r.fail(ln, "trafficLightRef " + std::to_string(ref) + " names no traffic light");
      const pugi::xml_node tl = lights[ref];
      if (tl.child("active") && std::string(tl.child("active").text().as_string()) == "false")
        continue;
      const std::size_t n = l.left.size();
      Vec2 a = l.left[n - 1], b = l.right[n - 1];
      if (stop && stop.child("point")) {
        const std::vector<Vec2> pts = r.points(stop, 2);
        a = pts[0];
        b = pts[1];
      }
      const Vec2 d = (l.center[n - 1] - l.center[n - 2]).normalized() * kTrafficLightDepth;
      Obstacle w;
      w.shape = Obstacle::Shape::polygon;
      w.points = {a, a + d, b + d, b};
      w.present = stop_windows(r, tl, dt, horizon);
      if (w.present.empty()) continue;  // green throughout the scenario
      w.label = "traffic light " + std::to_string(ref) + " at lanelet " + std::to_string(l.id);
      world.obstacles.push_back(std::move(w));
    }
  }
  if (info.traffic_lights > 0)
    info.notes.push_back("traffic lights: red and yellow phases are walls at the stop lines");
}

}  // namespace tentacles::commonroad_xml
