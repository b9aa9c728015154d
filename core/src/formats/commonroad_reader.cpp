// The CommonRoad 2020a reader: the file, read as a few read_* steps in the order of the format.
#include <algorithm>
#include <charconv>
#include <cmath>
#include <map>
#include <set>

#include "commonroad_xml.hpp"
#include "tentacles/base/io.hpp"
#include "tentacles/formats/commonroad.hpp"
#include "tentacles/formats/lanelet_route.hpp"

namespace tentacles {

using namespace commonroad_xml;

namespace {

// The <commonRoad> root of a 2020a file.
pugi::xml_node read_root(const Reader& r, const pugi::xml_document& doc,
                         const std::string& source) {
  const pugi::xml_node root = doc.child("commonRoad");
  if (!root) {
    const pugi::xml_node first = doc.first_child();
    throw InputError(source + ": not a CommonRoad file (root element <" +
                     std::string(first ? first.name() : "") + ">, expected <commonRoad>)");
  }
  const std::string version = root.attribute("commonRoadVersion").value();
  if (version != "2020a")
    r.fail(root, "commonRoadVersion = \"" + version +
                     "\" is not supported: this importer reads 2020a files (convert older "
                     "2018b files with commonroad-io)");
  return root;
}

// The time step [s] and the benchmark id.
void read_header(const Reader& r, const pugi::xml_node& root, CommonRoadInfo& info) {
  if (!root.attribute("timeStepSize")) r.fail(root, "needs a timeStepSize attribute");
  const std::string t = root.attribute("timeStepSize").value();
  double dt = 0.0;
  const auto res = std::from_chars(t.data(), t.data() + t.size(), dt);
  if (res.ec != std::errc() || res.ptr != t.data() + t.size() || !(dt >= 1e-3) || !(dt <= 10.0))
    r.fail(root, "timeStepSize = \"" + printable(t) + "\" must be a number in [0.001, 10] s");
  info.dt = dt;
  info.benchmark_id = root.attribute("benchmarkID").value();
  if (info.benchmark_id.empty()) r.fail(root, "needs a benchmarkID attribute");
}

Lanelet read_lanelet(const Reader& r, const pugi::xml_node& ln) {
  Lanelet l;
  l.id = r.id(ln, "id");
  std::vector<Vec2> left = r.points(r.child(ln, "leftBound"), 2);
  std::vector<Vec2> right = r.points(r.child(ln, "rightBound"), 2);
  const std::size_t n = std::max(left.size(), right.size());
  if (polyline_length(left) <= 0 || polyline_length(right) <= 0)
    r.fail(ln, "has a bound of zero length");
  l.left = left.size() == n ? left : resample(left, n);
  l.right = right.size() == n ? right : resample(right, n);
  for (std::size_t i = 0; i < n; ++i) l.center.push_back(0.5 * (l.left[i] + l.right[i]));
  if (!(l.length() > 0)) r.fail(ln, "has a centre line of zero length");
  for (const pugi::xml_node& s : ln.children("successor")) l.successors.push_back(r.id(s, "ref"));
  for (const pugi::xml_node& s : ln.children("predecessor"))
    l.predecessors.push_back(r.id(s, "ref"));
  if (const pugi::xml_node a = ln.child("adjacentLeft")) {
    l.adjacent_left = r.id(a, "ref");
    l.left_same_direction = std::string(a.attribute("drivingDir").value()) == "same";
  }
  if (const pugi::xml_node a = ln.child("adjacentRight")) {
    l.adjacent_right = r.id(a, "ref");
    l.right_same_direction = std::string(a.attribute("drivingDir").value()) == "same";
  }
  for (const pugi::xml_node& t : ln.children("laneletType"))
    l.types.push_back(t.text().as_string());
  return l;
}

// Every lanelet, each reference checked to name one.
LaneletNetwork read_lanelets(const Reader& r, const pugi::xml_node& root,
                             std::map<long, pugi::xml_node>& nodes) {
  LaneletNetwork net;
  for (const pugi::xml_node& ln : root.children("lanelet")) {
    Lanelet l = read_lanelet(r, ln);
    if (net.index.count(l.id)) r.fail(ln, "id " + std::to_string(l.id) + " is used twice");
    net.index[l.id] = net.lanelets.size();
    nodes[l.id] = ln;
    net.lanelets.push_back(std::move(l));
  }
  if (net.lanelets.empty()) r.fail(root, "has no <lanelet>: there is no drivable area");
  for (const Lanelet& l : net.lanelets) {
    auto check = [&](long ref, const char* what) {
      if (ref && !net.index.count(ref))
        r.fail(nodes[l.id],
               std::string(what) + " ref " + std::to_string(ref) + " names no lanelet");
    };
    for (long s : l.successors) check(s, "successor");
    for (long s : l.predecessors) check(s, "predecessor");
    check(l.adjacent_left, "adjacentLeft");
    check(l.adjacent_right, "adjacentRight");
  }
  return net;
}

// The ego's initial state; only exact values at time step 0.
VehicleState read_initial_state(const Reader& r, const pugi::xml_node& pp, double dt,
                                CommonRoadInfo& info) {
  VehicleState ego;
  const pugi::xml_node init = r.child(pp, "initialState");
  const pugi::xml_node init_pos = r.child(init, "position");
  if (!init_pos.child("point")) r.fail(init_pos, "of the initial state must be a <point>");
  const Vec2 p0 = r.point(init_pos.child("point"));
  ego.x = p0.x();
  ego.y = p0.y();
  ego.psi = r.exact(r.child(init, "orientation"));
  ego.vx = r.exact(r.child(init, "velocity"));
  if (ego.vx < 0) r.fail(init.child("velocity"), "= " + show(ego.vx) + " must be >= 0");
  if (init.child("yawRate")) ego.yaw_rate = r.exact(init.child("yawRate"));
  if (init.child("slipAngle") && r.exact(init.child("slipAngle")) != 0.0)
    info.notes.push_back("initial slipAngle ignored (the ego starts without sideslip)");
  const double t_init = init.child("time") ? r.exact(init.child("time")) * dt : 0.0;
  if (t_init != 0.0)
    r.fail(init.child("time"),
           "= " + show(t_init / dt) +
               ": only planning problems starting at time step 0 are supported");
  return ego;
}

// A goal state's <position>: lanelets (collected in goal_lanelets) and shapes, as areas.
void read_goal_position(const Reader& r, const pugi::xml_node& pos, const LaneletNetwork& net,
                        GoalState& g, std::set<long>& goal_lanelets) {
  bool has_shape = false;
  for (const pugi::xml_node& e : pos.children()) {
    if (e.type() != pugi::node_element) continue;
    const std::string name = e.name();
    if (name == "lanelet") {
      const long id = r.id(e, "ref");
      if (!net.index.count(id)) r.fail(e, "ref " + std::to_string(id) + " names no lanelet");
      goal_lanelets.insert(id);
      g.areas.push_back(net.at(id).polygon());
    } else if (name == "point") {
      r.fail(e, "a goal position must be an area (rectangle, circle, polygon or lanelets)");
    } else {
      has_shape = true;
    }
  }
  if (has_shape) {
    // Shapes directly under <position> (rectangle, circle, polygon, shapeGroup), read from a
    // copy; errors still point at the goal's <position>.
    pugi::xml_document tmp;
    pugi::xml_node holder = tmp.append_child("shape");
    for (const pugi::xml_node& e : pos.children())
      if (e.type() == pugi::node_element && std::string(e.name()) != "lanelet")
        holder.append_copy(e);
    try {
      for (const Obstacle& o : read_shapes(r, holder)) g.areas.push_back(as_polygon(o));
    } catch (const InputError& e) {
      r.fail(pos, std::string("goal position: ") + e.what());
    }
  }
  if (g.areas.empty()) r.fail(pos, "of the goal holds no area");
}

GoalState read_goal_state(const Reader& r, const pugi::xml_node& gs, const LaneletNetwork& net,
                          double dt, std::set<long>& goal_lanelets, CommonRoadInfo& info) {
  GoalState g;
  const auto t = r.range(r.child(gs, "time"));
  g.t_start = t[0] * dt;
  g.t_end = t[1] * dt;
  if (const pugi::xml_node pos = gs.child("position"))
    read_goal_position(r, pos, net, g, goal_lanelets);
  if (const pugi::xml_node o = gs.child("orientation")) {
    const auto a = r.range(o);
    g.has_heading = true;
    g.heading_lo = a[0];
    g.heading_hi = a[1];
  }
  if (const pugi::xml_node v = gs.child("velocity")) {
    const auto a = r.range(v);
    g.has_speed = true;
    g.speed_lo = a[0];
    g.speed_hi = a[1];
    info.goal_speed = std::isnan(info.goal_speed) ? a[0] : std::min(info.goal_speed, a[0]);
  }
  return g;
}

// The goal of the planning problem; the scenario runs until its last window ends.
GoalRegion read_goal(const Reader& r, const pugi::xml_node& pp, const LaneletNetwork& net,
                     double dt, std::set<long>& goal_lanelets, CommonRoadInfo& info) {
  GoalRegion goal;
  for (const pugi::xml_node& gs : pp.children("goalState"))
    goal.any_of.push_back(read_goal_state(r, gs, net, dt, goal_lanelets, info));
  if (goal.any_of.empty()) r.fail(pp, "has no <goalState>");
  const double end = goal.t_end();
  if (!std::isfinite(end) || end <= 0.0)
    r.fail(pp, "goal time window ends at " + show(end) + " s; it must end after 0");
  if (end > 3600.0)
    r.fail(pp, "goal time window ends at " + show(end) + " s; at most 3600 s is run");
  return goal;
}

// The drivable area: a quad per bound segment; open ends extended (the map stops there).
void add_drivable_area(const LaneletNetwork& net, const CommonRoadOptions& opt, World& world) {
  for (const Lanelet& l : net.lanelets) {
    if (std::find(l.types.begin(), l.types.end(), "sidewalk") != l.types.end()) continue;
    for (std::size_t i = 0; i + 1 < l.left.size(); ++i)
      world.lanes.push_back({l.left[i], l.left[i + 1], l.right[i + 1], l.right[i]});
    auto extend = [&](const Vec2& a, const Vec2& b, const Vec2& dir) {
      const Vec2 d = dir.normalized() * opt.open_end_extension;
      world.lanes.push_back({a, a + d, b + d, b});
    };
    const std::size_t n = l.left.size();
    if (l.successors.empty() && opt.open_end_extension > 0)
      extend(l.left[n - 1], l.right[n - 1], l.center[n - 1] - l.center[n - 2]);
    if (l.predecessors.empty() && opt.open_end_extension > 0)
      extend(l.left[0], l.right[0], l.center[0] - l.center[1]);
  }
}

// The least limit of the route (its zones and the goal's): what the target is raised to when the
// goal has no area.
double route_limit(const Scenario& sc) {
  double v = sc.speed_limit;
  for (const SpeedZone& z : sc.speed_zones) v = std::min(v, z.limit);
  return v;
}

// The route distance to the goal over the middle of its time window, for a goal with an area;
// otherwise the initial speed (capped by the goal's speed range for a goal without an area).
double target_speed(const Scenario& sc, const GoalRegion& goal, CommonRoadInfo& info) {
  double v = sc.ego.vx;
  const GoalState& g = goal.any_of.front();
  if (!g.areas.empty()) {
    const Polyline ref(sc.reference.points);
    const double dist =
        ref.project(centroid(g.areas.front())).s - ref.project({sc.ego.x, sc.ego.y}).s;
    const double t_mid = 0.5 * (g.t_start + g.t_end);
    if (dist > 0 && t_mid > 0) {
      v = dist / t_mid;
      info.notes.push_back("target speed " + show(std::round(v * 100) / 100) +
                           " m/s: route distance to the goal / middle of its time window");
    }
  }
  if (g.has_speed && g.speed_hi < v && g.areas.empty()) v = g.speed_hi;
  const double limit = route_limit(sc);
  if (g.areas.empty() && !g.has_speed && std::isfinite(limit) && limit > v) {
    // No place to reach: keep up with the traffic, which drives near the limit; the recording
    // does not react, and a car much slower than it is rear-ended.
    v = limit;
    info.notes.push_back("target speed " + show(std::round(v * 100) / 100) +
                         " m/s: the route's speed limit (the goal has no area)");
  }
  return v;
}

// The MAX_SPEED signs (274 in Germany, R2-1 in the US; the value in m/s) by sign id.
std::map<long, double> sign_limits(const Reader& r, const pugi::xml_node& root) {
  std::map<long, double> limits;
  for (const pugi::xml_node& sign : root.children("trafficSign"))
    for (const pugi::xml_node& e : sign.children("trafficSignElement")) {
      const std::string code = e.child("trafficSignID").text().as_string();
      if (code != "274" && code != "R2-1" && code != "MAX_SPEED") continue;
      const double v = r.number(e, "additionalValue");
      if (!(v > 0.0)) r.fail(e.child("additionalValue"), "speed limit " + show(v) + " must be > 0");
      const long id = r.id(sign, "id");
      limits[id] = limits.count(id) ? std::min(limits[id], v) : v;
    }
  return limits;
}

// A zone of the reference at `limit` over the stretch the points project onto.
SpeedZone zone_over(const Polyline& ref, const std::vector<Vec2>& points, double limit) {
  SpeedZone z{INFINITY, -INFINITY, limit};
  for (const Vec2& q : points) {
    const double s = ref.project(q).s;
    z.s_start = std::min(z.s_start, s);
    z.s_end = std::max(z.s_end, s);
  }
  return z;
}

// Each route lanelet that refers to a MAX_SPEED sign becomes a zone of the reference: a sign
// binds on its own lanelets, not on the whole route (an urban file's 7 km/h sign on a side
// street said nothing about the main road, and the car crawled there until traffic hit it).
// Signs on no route lanelet do not bind the car.
void speed_zones(const Reader& r, const pugi::xml_node& root,
                 const std::map<long, pugi::xml_node>& lanelets, const LaneletNetwork& net,
                 const Polyline& ref, Scenario& sc, CommonRoadInfo& info) {
  const std::map<long, double> limits = sign_limits(r, root);
  double least = INFINITY;
  for (const long l : info.route) {
    const auto node = lanelets.find(l);
    if (node == lanelets.end()) continue;
    double limit = INFINITY;
    for (const pugi::xml_node& sign : node->second.children("trafficSignRef")) {
      const auto it = limits.find(sign.attribute("ref").as_llong());
      if (it != limits.end()) limit = std::min(limit, it->second);
    }
    const std::vector<Vec2>& c = net.at(l).center;
    if (!std::isfinite(limit) || c.size() < 2) continue;
    sc.speed_zones.push_back(zone_over(ref, {c.front(), c.back()}, limit));
    least = std::min(least, limit);
  }
  if (std::isfinite(least))
    info.notes.push_back(std::to_string(sc.speed_zones.size()) +
                         " speed-limit zones from the route's traffic signs, the least " +
                         show(std::round(least * 100) / 100) + " m/s");
  else if (!limits.empty())
    info.notes.push_back("speed-limit signs, but none on the route: the route is not limited");
}

// The goal's highest speed, which a car arriving faster would miss. A goal area's binds as a zone
// over the stretch of the reference the area spans, entered at that speed (crawling to it from
// the start got the car stuck in traffic); a goal state without an area binds everywhere and is
// returned (INFINITY when none does).
double goal_speed_limit(const GoalRegion& goal, const Polyline& ref, Scenario& sc,
                        CommonRoadInfo& info) {
  double hi = -INFINITY;  // the goal is met in any one of its states
  bool zoned = false;
  for (const GoalState& g : goal.any_of) {
    if (!g.has_speed || g.areas.empty()) {
      hi = std::max(hi, g.has_speed ? g.speed_hi : INFINITY);
      continue;
    }
    for (const std::vector<Vec2>& area : g.areas)
      sc.speed_zones.push_back(zone_over(ref, area, g.speed_hi));
    zoned = true;
  }
  if (zoned)
    info.notes.push_back("the goal's highest speed binds over its areas' stretch of the route");
  if (std::isfinite(hi))
    info.notes.push_back("speed limit " + show(std::round(hi * 100) / 100) +
                         " m/s: the goal's highest speed");
  return zoned && !std::isfinite(hi) ? INFINITY : hi;
}

}  // namespace

Scenario parse_commonroad(const std::string& text, const std::string& source,
                          const CommonRoadOptions& opt) {
  const Reader r(text, source);
  pugi::xml_document doc;
  const pugi::xml_parse_result parsed = doc.load_buffer(text.data(), text.size());
  if (!parsed)
    throw InputError(r.where_offset(parsed.offset) + ": XML error: " + parsed.description());
  const pugi::xml_node root = read_root(r, doc, source);
  auto info = std::make_shared<CommonRoadInfo>();
  read_header(r, root, *info);
  std::map<long, pugi::xml_node> lanelet_nodes;
  LaneletNetwork net = read_lanelets(r, root, lanelet_nodes);
  Scenario sc;
  sc.name = info->benchmark_id;
  sc.source = source;
  // Planning problem: the first one (the file may hold several).
  const pugi::xml_node pp = r.child(root, "planningProblem");
  info->planning_problem_id = r.id(pp, "id");
  if (std::distance(root.children("planningProblem").begin(),
                    root.children("planningProblem").end()) > 1)
    info->notes.push_back("several planning problems: only " +
                          std::to_string(info->planning_problem_id) + " (the first) is run");
  sc.ego = read_initial_state(r, pp, info->dt, *info);
  std::set<long> goal_lanelets;
  GoalRegion goal = read_goal(r, pp, net, info->dt, goal_lanelets, *info);
  sc.duration = goal.t_end();
  add_drivable_area(net, opt, sc.world);
  read_obstacles(r, root, info->dt, sc.world, *info);
  read_traffic_lights(r, root, net, lanelet_nodes, info->dt, sc.duration + 1.0, sc.world, *info);
  if (root.child("trafficSign"))
    info->notes.push_back("traffic signs other than speed limits (priorities) are not used");
  Route route = plan_route(net, {sc.ego.x, sc.ego.y}, sc.ego.psi, sc.ego.vx, goal_lanelets, goal,
                           sc.duration);
  info->notes.insert(info->notes.end(), route.notes.begin(), route.notes.end());
  info->route = std::move(route.lanelets);
  sc.reference.points = std::move(route.reference);
  if (sc.reference.points.size() < 2) r.fail(pp, "gives a reference path of one point");
  const Polyline route_line(sc.reference.points);
  speed_zones(r, root, lanelet_nodes, net, route_line, sc, *info);
  sc.speed_limit = goal_speed_limit(goal, route_line, sc, *info);
  sc.target_speed = target_speed(sc, goal, *info);
  sc.goal = std::move(goal);
  sc.time_step = info->dt;
  sc.lanelets = std::move(net.lanelets);
  sc.commonroad = info;
  validate(sc.world);
  return sc;
}

Scenario load_commonroad(const std::filesystem::path& path, const CommonRoadOptions& opt) {
  const std::string text = read_file(path, std::size_t(1) << 30);
  if (text.empty()) throw InputError(path.string() + ": empty file");
  return parse_commonroad(text, path.string(), opt);
}

}  // namespace tentacles
