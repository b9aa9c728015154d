#include "tentacles/commonroad.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <map>
#include <numbers>
#include <pugixml.hpp>
#include <queue>
#include <set>
#include <sstream>

#include "tentacles/error.hpp"
#include "tentacles/io.hpp"

namespace tentacles {

namespace {

constexpr double kTwoPi = 2.0 * std::numbers::pi;
constexpr double kTrafficLightDepth = 0.5;  // [m] a red light is a wall this deep at its stop line
constexpr double kStartSearchRadius = 5.0;  // [m] an initial state this close to a lanelet is on it
constexpr double kLaneChangeCost = 30.0;    // [m] route search: a lane change costs this much road
constexpr double kRouteBeyondGoal = 80.0;   // [m] reference continues past the goal lanelet
constexpr int kCirclePolygonSides = 32;

// Errors name the file and the line of the element they concern.
class Reader {
 public:
  Reader(const std::string& text, std::string source) : source_(std::move(source)) {
    starts_.push_back(0);
    for (std::size_t i = 0; i < text.size(); ++i)
      if (text[i] == '\n') starts_.push_back(i + 1);
  }

  std::string where(const pugi::xml_node& n) const {
    const auto off = static_cast<std::size_t>(std::max<std::ptrdiff_t>(0, n.offset_debug()));
    const auto it = std::upper_bound(starts_.begin(), starts_.end(), off);
    return source_ + ":" + std::to_string(it - starts_.begin());
  }
  std::string where_offset(std::ptrdiff_t off) const {
    const auto it = std::upper_bound(starts_.begin(), starts_.end(),
                                     static_cast<std::size_t>(std::max<std::ptrdiff_t>(0, off)));
    const std::size_t line = static_cast<std::size_t>(it - starts_.begin());
    return source_ + ":" + std::to_string(line) + ":" +
           std::to_string(static_cast<std::size_t>(off) - starts_[line - 1] + 1);
  }

  [[noreturn]] void fail(const pugi::xml_node& n, const std::string& what) const {
    throw InputError(where(n) + ": <" + n.name() + "> " + what);
  }

  pugi::xml_node child(const pugi::xml_node& n, const char* name) const {
    const pugi::xml_node c = n.child(name);
    if (!c) fail(n, std::string("needs a <") + name + "> element");
    return c;
  }

  // The element's text as a finite number.
  double number(const pugi::xml_node& n) const {
    std::string t = n.text().as_string();
    const auto b = t.find_first_not_of(" \t\r\n");
    const auto e = t.find_last_not_of(" \t\r\n");
    t = b == std::string::npos ? "" : t.substr(b, e - b + 1);
    double v = 0.0;
    const auto res = std::from_chars(t.data(), t.data() + t.size(), v);
    if (t.empty() || res.ec != std::errc() || res.ptr != t.data() + t.size())
      fail(n, "= \"" + printable(t) + "\" is not a number");
    if (!std::isfinite(v)) fail(n, "= " + printable(t) + " must be a finite number");
    return v;
  }
  double number(const pugi::xml_node& n, const char* name) const { return number(child(n, name)); }

  long id(const pugi::xml_node& n, const char* attr) const {
    const pugi::xml_attribute a = n.attribute(attr);
    if (!a) fail(n, std::string("needs an attribute ") + attr);
    const std::string t = a.value();
    long v = 0;
    const auto res = std::from_chars(t.data(), t.data() + t.size(), v);
    if (t.empty() || res.ec != std::errc() || res.ptr != t.data() + t.size())
      fail(n, std::string(attr) + "=\"" + printable(t) + "\" is not an integer id");
    return v;
  }

  Vec2 point(const pugi::xml_node& p) const { return {number(p, "x"), number(p, "y")}; }

  std::vector<Vec2> points(const pugi::xml_node& n, std::size_t at_least) const {
    std::vector<Vec2> out;
    for (const pugi::xml_node& p : n.children("point")) {
      if (out.size() == kMaxPolylinePoints)
        fail(n, "has more than " + std::to_string(kMaxPolylinePoints) + " points");
      out.push_back(point(p));
    }
    if (out.size() < at_least)
      fail(n, "has " + std::to_string(out.size()) + " points, needs at least " +
                  std::to_string(at_least));
    return out;
  }

  // <exact>v</exact>, or <intervalStart>/<intervalEnd>: returns [lo, hi].
  std::array<double, 2> range(const pugi::xml_node& n) const {
    if (n.child("exact")) {
      const double v = number(n, "exact");
      return {v, v};
    }
    const double lo = number(n, "intervalStart"), hi = number(n, "intervalEnd");
    if (hi < lo) fail(n, "interval [" + show(lo) + ", " + show(hi) + "] is empty");
    return {lo, hi};
  }
  // An exact value; intervals are uncertain states this importer does not represent.
  double exact(const pugi::xml_node& n) const {
    if (!n.child("exact"))
      fail(n, "is an interval (an uncertain state); only exact values are supported here");
    return number(n, "exact");
  }

 private:
  std::string source_;
  std::vector<std::size_t> starts_;
};

Vec2 rotate(const Vec2& p, double a) {
  const double c = std::cos(a), s = std::sin(a);
  return {c * p.x() - s * p.y(), s * p.x() + c * p.y()};
}

double polyline_length(const std::vector<Vec2>& p) {
  double l = 0.0;
  for (std::size_t i = 1; i < p.size(); ++i) l += (p[i] - p[i - 1]).norm();
  return l;
}

// The mean of a polygon's vertices.
Vec2 centroid(const std::vector<Vec2>& poly) {
  Vec2 c(0, 0);
  for (const Vec2& p : poly) c += p / static_cast<double>(poly.size());
  return c;
}

// Arc length along a polyline of the point nearest to p.
double arc_position(const std::vector<Vec2>& poly, const Vec2& p) {
  double best = INFINITY, at = 0.0, s = 0.0;
  for (std::size_t i = 0; i + 1 < poly.size(); ++i) {
    const Vec2 ab = poly[i + 1] - poly[i];
    const double len = ab.norm();
    const double u = len > 0 ? std::clamp((p - poly[i]).dot(ab) / (len * len), 0.0, 1.0) : 0.0;
    const double d = (poly[i] + u * ab - p).norm();
    if (d < best) {
      best = d;
      at = s + u * len;
    }
    s += len;
  }
  return at;
}

// `n` points at equal fractions of the polyline's length.
std::vector<Vec2> resample(const std::vector<Vec2>& p, std::size_t n) {
  std::vector<double> s(p.size(), 0.0);
  for (std::size_t i = 1; i < p.size(); ++i) s[i] = s[i - 1] + (p[i] - p[i - 1]).norm();
  std::vector<Vec2> out;
  std::size_t j = 0;
  for (std::size_t k = 0; k < n; ++k) {
    const double target = s.back() * static_cast<double>(k) / static_cast<double>(n - 1);
    while (j + 2 < p.size() && s[j + 1] < target) ++j;
    const double seg = s[j + 1] - s[j];
    const double u = seg > 0 ? std::clamp((target - s[j]) / seg, 0.0, 1.0) : 0.0;
    out.push_back(p[j] + u * (p[j + 1] - p[j]));
  }
  return out;
}

// A shape element (rectangle, circle, polygon; a shapeGroup gives several) in its own frame.
std::vector<Obstacle> read_shapes(const Reader& r, const pugi::xml_node& shape,
                                  bool in_group = false) {
  std::vector<Obstacle> out;
  for (const pugi::xml_node& s : shape.children()) {
    if (s.type() != pugi::node_element) continue;
    const std::string kind = s.name();
    Obstacle o;
    if (kind == "rectangle") {
      o.shape = Obstacle::Shape::rectangle;
      o.length = r.number(s, "length");
      o.width = r.number(s, "width");
      if (!(o.length > 0) || !(o.width > 0)) r.fail(s, "needs a positive length and width");
      o.heading = s.child("orientation") ? r.number(s, "orientation") : 0.0;
      if (s.child("center")) o.center = r.point(s.child("center"));
    } else if (kind == "circle") {
      o.shape = Obstacle::Shape::circle;
      o.radius = r.number(s, "radius");
      if (!(o.radius > 0)) r.fail(s, "radius = " + show(o.radius) + " must be > 0");
      if (s.child("center")) o.center = r.point(s.child("center"));
    } else if (kind == "polygon") {
      o.shape = Obstacle::Shape::polygon;
      o.points = r.points(s, 3);
    } else if (kind == "shapeGroup") {
      if (in_group) r.fail(s, "is nested in a shapeGroup; a group holds basic shapes only");
      for (Obstacle& g : read_shapes(r, s, true)) out.push_back(std::move(g));
      continue;
    } else {
      r.fail(s, "is not a shape this importer knows (rectangle, circle, polygon, shapeGroup)");
    }
    out.push_back(std::move(o));
  }
  if (out.empty()) r.fail(shape, "holds no shape");
  return out;
}

// A shape placed at a pose.
Obstacle placed(Obstacle o, const Vec2& pos, double psi) {
  o.center = pos + rotate(o.center, psi);
  o.heading += psi;
  for (Vec2& p : o.points) p = pos + rotate(p, psi);
  return o;
}

std::vector<Vec2> as_polygon(const Obstacle& o) {
  if (o.shape != Obstacle::Shape::circle) return o.outline();
  std::vector<Vec2> poly;
  for (int k = 0; k < kCirclePolygonSides; ++k) {
    const double a = kTwoPi * k / kCirclePolygonSides;
    poly.push_back(o.center + o.radius * Vec2(std::cos(a), std::sin(a)));
  }
  return poly;
}

double heading_at(const std::vector<Vec2>& p, std::size_t i) {
  const std::size_t a = std::min(i, p.size() - 2);
  const Vec2 d = p[a + 1] - p[a];
  return std::atan2(d.y(), d.x());
}

struct Network {
  std::vector<Lanelet> lanelets;
  std::map<long, std::size_t> index;
  const Lanelet& at(long id) const { return lanelets[index.at(id)]; }
};

// Distance from p to a lanelet's centre line and the centre line's heading there.
std::pair<double, double> to_center(const Lanelet& l, const Vec2& p) {
  double best = INFINITY, heading = 0.0;
  for (std::size_t i = 0; i + 1 < l.center.size(); ++i) {
    const double d = distance_to_segment(p, l.center[i], l.center[i + 1]);
    if (d < best) {
      best = d;
      heading = heading_at(l.center, i);
    }
  }
  return {best, heading};
}

// The successor that turns least (the "straight on" choice where the route is free).
long straightest_successor(const Network& net, const Lanelet& l, const std::set<long>& used) {
  long best = 0;
  double best_turn = INFINITY;
  const double h0 = heading_at(l.center, l.center.size() - 2);
  for (long s : l.successors) {
    if (used.count(s)) continue;
    const Lanelet& n = net.at(s);
    const double turn = std::abs(std::remainder(heading_at(n.center, 0) - h0, kTwoPi));
    if (turn < best_turn) {
      best_turn = turn;
      best = s;
    }
  }
  return best;
}

// Dijkstra over successor links (cost: the lanelet's length) and same-direction adjacent links
// (cost: kLaneChangeCost) from the start lanelets to any goal lanelet. Empty if none is reachable.
std::vector<long> search_route(const Network& net, const std::vector<long>& starts,
                               const std::set<long>& goals) {
  std::map<long, double> dist;
  std::map<long, long> prev;
  using Item = std::pair<double, long>;
  std::priority_queue<Item, std::vector<Item>, std::greater<>> open;
  for (long s : starts) {
    dist[s] = 0.0;
    open.push({0.0, s});
  }
  while (!open.empty()) {
    const auto [d, id] = open.top();
    open.pop();
    if (d > dist[id]) continue;
    if (goals.count(id)) {
      std::vector<long> route{id};
      while (prev.count(route.back())) route.push_back(prev[route.back()]);
      std::reverse(route.begin(), route.end());
      return route;
    }
    const Lanelet& l = net.at(id);
    std::vector<std::pair<long, double>> edges;
    for (long s : l.successors) edges.push_back({s, l.length()});
    if (l.adjacent_left && l.left_same_direction)
      edges.push_back({l.adjacent_left, kLaneChangeCost});
    if (l.adjacent_right && l.right_same_direction)
      edges.push_back({l.adjacent_right, kLaneChangeCost});
    for (const auto& [n, c] : edges) {
      if (!net.index.count(n)) continue;
      const double nd = d + c;
      if (!dist.count(n) || nd < dist[n]) {
        dist[n] = nd;
        prev[n] = id;
        open.push({nd, n});
      }
    }
  }
  return {};
}

bool adjacent(const Lanelet& a, long b) {
  return (a.adjacent_left == b && a.left_same_direction) ||
         (a.adjacent_right == b && a.right_same_direction);
}

// The reference along a route: centre lines in order; a lane change A → B blends from A's centre
// line into B's over A's length (a smooth-step weight), then goes on along B's successors.
std::vector<Vec2> route_reference(const Network& net, const std::vector<long>& route) {
  std::vector<Vec2> out;
  auto append = [&](const std::vector<Vec2>& pts) {
    for (const Vec2& p : pts)
      if (out.empty() || (p - out.back()).norm() > 1e-3) out.push_back(p);
  };
  for (std::size_t i = 0; i < route.size(); ++i) {
    const Lanelet& a = net.at(route[i]);
    std::size_t j = i;
    while (j + 1 < route.size() && adjacent(net.at(route[j]), route[j + 1])) ++j;
    if (j == i) {
      append(a.center);
      continue;
    }
    const Lanelet& b = net.at(route[j]);
    const std::size_t n = std::max<std::size_t>(
        20, static_cast<std::size_t>(std::max(a.length(), b.length()) / 2.0) + 2);
    const std::vector<Vec2> ca = resample(a.center, n), cb = resample(b.center, n);
    std::vector<Vec2> blend;
    for (std::size_t k = 0; k < n; ++k) {
      const double u = static_cast<double>(k) / static_cast<double>(n - 1);
      const double w = u * u * (3.0 - 2.0 * u);
      blend.push_back((1.0 - w) * ca[k] + w * cb[k]);
    }
    append(blend);
    i = j;
  }
  return out;
}

// A whole number of time steps, |n| <= 1e9.
double whole_steps(const Reader& r, const pugi::xml_node& n) {
  const double v = r.number(n);
  if (v != std::floor(v) || std::abs(v) > 1e9)
    r.fail(n, "= " + show(v) + " must be a whole number of time steps, at most 1e9");
  return v;
}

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

}  // namespace

double Lanelet::length() const {
  return polyline_length(center);
}

std::vector<Vec2> Lanelet::polygon() const {
  std::vector<Vec2> p = left;
  p.insert(p.end(), right.rbegin(), right.rend());
  return p;
}

Scenario parse_commonroad(const std::string& text, const std::string& source,
                          const CommonRoadOptions& opt) {
  Reader r(text, source);
  pugi::xml_document doc;
  const pugi::xml_parse_result parsed = doc.load_buffer(text.data(), text.size());
  if (!parsed)
    throw InputError(r.where_offset(parsed.offset) + ": XML error: " + parsed.description());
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
  auto info = std::make_shared<CommonRoadInfo>();
  if (!root.attribute("timeStepSize")) r.fail(root, "needs a timeStepSize attribute");
  {
    const std::string t = root.attribute("timeStepSize").value();
    double dt = 0.0;
    const auto res = std::from_chars(t.data(), t.data() + t.size(), dt);
    if (res.ec != std::errc() || res.ptr != t.data() + t.size() || !(dt >= 1e-3) || !(dt <= 10.0))
      r.fail(root, "timeStepSize = \"" + printable(t) + "\" must be a number in [0.001, 10] s");
    info->dt = dt;
  }
  const double dt = info->dt;
  info->benchmark_id = root.attribute("benchmarkID").value();
  if (info->benchmark_id.empty()) r.fail(root, "needs a benchmarkID attribute");

  // Lanelets.
  Network net;
  std::map<long, pugi::xml_node> lanelet_nodes;
  for (const pugi::xml_node& ln : root.children("lanelet")) {
    Lanelet l;
    l.id = r.id(ln, "id");
    if (net.index.count(l.id)) r.fail(ln, "id " + std::to_string(l.id) + " is used twice");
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
    net.index[l.id] = net.lanelets.size();
    lanelet_nodes[l.id] = ln;
    net.lanelets.push_back(std::move(l));
  }
  if (net.lanelets.empty()) r.fail(root, "has no <lanelet>: there is no drivable area");
  // Every reference must name a lanelet.
  for (const Lanelet& l : net.lanelets) {
    const pugi::xml_node ln = lanelet_nodes[l.id];
    auto check = [&](long ref, const char* what) {
      if (ref && !net.index.count(ref))
        r.fail(ln, std::string(what) + " ref " + std::to_string(ref) + " names no lanelet");
    };
    for (long s : l.successors) check(s, "successor");
    for (long s : l.predecessors) check(s, "predecessor");
    check(l.adjacent_left, "adjacentLeft");
    check(l.adjacent_right, "adjacentRight");
  }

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
  const pugi::xml_node init = r.child(pp, "initialState");
  const pugi::xml_node init_pos = r.child(init, "position");
  if (!init_pos.child("point")) r.fail(init_pos, "of the initial state must be a <point>");
  const Vec2 p0 = r.point(init_pos.child("point"));
  sc.ego.x = p0.x();
  sc.ego.y = p0.y();
  sc.ego.psi = r.exact(r.child(init, "orientation"));
  sc.ego.vx = r.exact(r.child(init, "velocity"));
  if (sc.ego.vx < 0) r.fail(init.child("velocity"), "= " + show(sc.ego.vx) + " must be >= 0");
  if (init.child("yawRate")) sc.ego.yaw_rate = r.exact(init.child("yawRate"));
  if (init.child("slipAngle") && r.exact(init.child("slipAngle")) != 0.0)
    info->notes.push_back("initial slipAngle ignored (the ego starts without sideslip)");
  const double t_init = init.child("time") ? r.exact(init.child("time")) * dt : 0.0;
  if (t_init != 0.0)
    r.fail(init.child("time"),
           "= " + show(t_init / dt) +
               ": only planning problems starting at time step 0 are supported");

  GoalRegion goal;
  std::set<long> goal_lanelets;
  for (const pugi::xml_node& gs : pp.children("goalState")) {
    GoalState g;
    const auto t = r.range(r.child(gs, "time"));
    g.t_start = t[0] * dt;
    g.t_end = t[1] * dt;
    if (const pugi::xml_node pos = gs.child("position")) {
      for (const pugi::xml_node& e : pos.children()) {
        if (e.type() != pugi::node_element) continue;
        if (std::string(e.name()) == "lanelet") {
          const long id = r.id(e, "ref");
          if (!net.index.count(id)) r.fail(e, "ref " + std::to_string(id) + " names no lanelet");
          goal_lanelets.insert(id);
          g.areas.push_back(net.at(id).polygon());
        } else if (std::string(e.name()) == "point") {
          r.fail(e, "a goal position must be an area (rectangle, circle, polygon or lanelets)");
        }
      }
      // Shapes directly under <position> (rectangle, circle, polygon, shapeGroup).
      bool has_shape = false;
      for (const pugi::xml_node& e : pos.children())
        if (e.type() == pugi::node_element && std::string(e.name()) != "lanelet") has_shape = true;
      if (has_shape) {
        pugi::xml_document tmp;
        pugi::xml_node holder = tmp.append_child("shape");
        for (const pugi::xml_node& e : pos.children())
          if (e.type() == pugi::node_element && std::string(e.name()) != "lanelet")
            holder.append_copy(e);
        // Shapes are read from the copy; errors still point at the goal's <position>.
        try {
          for (const Obstacle& o : read_shapes(r, holder)) g.areas.push_back(as_polygon(o));
        } catch (const InputError& e) {
          r.fail(pos, std::string("goal position: ") + e.what());
        }
      }
      if (g.areas.empty()) r.fail(pos, "of the goal holds no area");
    }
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
      info->goal_speed = std::isnan(info->goal_speed) ? a[0] : std::min(info->goal_speed, a[0]);
    }
    goal.any_of.push_back(std::move(g));
  }
  if (goal.any_of.empty()) r.fail(pp, "has no <goalState>");
  sc.duration = goal.t_end();
  if (!std::isfinite(sc.duration) || sc.duration <= 0.0)
    r.fail(pp, "goal time window ends at " + show(sc.duration) + " s; it must end after 0");
  if (sc.duration > 3600.0)
    r.fail(pp, "goal time window ends at " + show(sc.duration) + " s; at most 3600 s is run");

  // The drivable area: a quad per bound segment; open ends extended (the map stops there).
  for (const Lanelet& l : net.lanelets) {
    if (std::find(l.types.begin(), l.types.end(), "sidewalk") != l.types.end()) continue;
    for (std::size_t i = 0; i + 1 < l.left.size(); ++i)
      sc.world.lanes.push_back({l.left[i], l.left[i + 1], l.right[i + 1], l.right[i]});
    auto extend = [&](const Vec2& a, const Vec2& b, const Vec2& dir) {
      const Vec2 d = dir.normalized() * opt.open_end_extension;
      sc.world.lanes.push_back({a, a + d, b + d, b});
    };
    const std::size_t n = l.left.size();
    if (l.successors.empty() && opt.open_end_extension > 0)
      extend(l.left[n - 1], l.right[n - 1], l.center[n - 1] - l.center[n - 2]);
    if (l.predecessors.empty() && opt.open_end_extension > 0)
      extend(l.left[0], l.right[0], l.center[0] - l.center[1]);
  }

  // Obstacles.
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
      sc.world.obstacles.push_back(std::move(o));
    }
    ++info->static_obstacles;
  }
  for (const pugi::xml_node& eo : root.children("environmentObstacle")) {
    const long id = r.id(eo, "id");
    for (Obstacle o : read_shapes(r, r.child(eo, "shape"))) {
      o.label = "environment obstacle " + std::to_string(id);
      sc.world.obstacles.push_back(std::move(o));
    }
  }
  for (const pugi::xml_node& dn : root.children("dynamicObstacle")) {
    const long id = r.id(dn, "id");
    if (dn.child("occupancySet"))
      r.fail(dn.child("occupancySet"),
             "is a set-based prediction; this importer runs recorded trajectories only");
    if (dn.child("probabilityDistribution"))
      r.fail(dn.child("probabilityDistribution"),
             "is a probabilistic prediction; this importer runs recorded trajectories only");
    const std::vector<Obstacle> shapes = read_shapes(r, r.child(dn, "shape"));
    if (shapes.size() != 1 || shapes[0].shape == Obstacle::Shape::polygon ||
        shapes[0].center.norm() > 0.0)
      r.fail(dn.child("shape"),
             "of a dynamic obstacle must be one centred rectangle or circle here");
    const std::string type = dn.child("type").text().as_string();
    Obstacle o = shapes[0];
    const double shape_heading = o.heading;
    auto add_state = [&](const pugi::xml_node& st) {
      const pugi::xml_node pos = r.child(st, "position");
      if (!pos.child("point"))
        r.fail(pos, "is not a point (an uncertain position is not supported)");
      const Vec2 p = r.point(pos.child("point"));
      const double t = r.exact(r.child(st, "time")) * dt;
      const double psi = r.exact(r.child(st, "orientation"));
      if (!o.waypoints.empty() && !(t > o.waypoints.back()[0]))
        r.fail(st, "time " + show(t / dt) + " is not after the state before");
      o.waypoints.push_back({t, p.x(), p.y()});
      o.waypoint_headings.push_back(psi + shape_heading);
    };
    add_state(r.child(dn, "initialState"));
    if (const pugi::xml_node tr = dn.child("trajectory"))
      for (const pugi::xml_node& st : tr.children("state")) add_state(st);
    o.center = {o.waypoints.front()[1], o.waypoints.front()[2]};
    o.heading = o.waypoint_headings.front();
    // A recorded vehicle exists from its first to its last state (CommonRoad's convention).
    o.present = {{o.waypoints.front()[0], o.waypoints.back()[0]}};
    o.label = "dynamic obstacle " + std::to_string(id) + (type.empty() ? "" : " (" + type + ")");
    sc.world.obstacles.push_back(std::move(o));
    ++info->dynamic_obstacles;
  }

  // Traffic lights: red and yellow phases are walls across the stop lines of their lanelets.
  std::map<long, pugi::xml_node> lights;
  for (const pugi::xml_node& tl : root.children("trafficLight")) lights[r.id(tl, "id")] = tl;
  info->traffic_lights = static_cast<int>(lights.size());
  for (const Lanelet& l : net.lanelets) {
    const pugi::xml_node ln = lanelet_nodes[l.id];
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
      w.present = stop_windows(r, tl, dt, sc.duration + 1.0);
      if (w.present.empty()) continue;  // green throughout the scenario
      w.label = "traffic light " + std::to_string(ref) + " at lanelet " + std::to_string(l.id);
      sc.world.obstacles.push_back(std::move(w));
    }
  }
  if (info->traffic_lights > 0)
    info->notes.push_back("traffic lights: red and yellow phases are walls at the stop lines");
  if (root.child("trafficSign"))
    info->notes.push_back("traffic signs (speed limits, priorities) are not used");

  // The route: from the lanelet the ego starts on to a goal lanelet.
  // Lanelets holding the ego and heading its way; failing that, those within kStartSearchRadius;
  // failing that, the nearest one. Best aligned first.
  std::vector<std::pair<double, long>> inside, near;  // heading mismatch, id
  const Vec2 ego(sc.ego.x, sc.ego.y);
  double nearest_d = INFINITY;
  long nearest = net.lanelets.front().id;
  for (const Lanelet& l : net.lanelets) {
    const auto [d, h] = to_center(l, ego);
    if (d < nearest_d) {
      nearest_d = d;
      nearest = l.id;
    }
    const double mismatch = std::abs(std::remainder(h - sc.ego.psi, kTwoPi));
    if (mismatch >= 0.5 * std::numbers::pi) continue;
    if (point_in_polygon(l.polygon(), ego))
      inside.push_back({mismatch, l.id});
    else if (d <= kStartSearchRadius)
      near.push_back({mismatch, l.id});
  }
  std::vector<std::pair<double, long>>& starts = inside.empty() ? near : inside;
  if (starts.empty()) {
    starts.push_back({0.0, nearest});
    info->notes.push_back(
        "the initial state is on no lanelet heading its way; the route starts "
        "on the nearest lanelet, " +
        std::to_string(nearest));
  }
  std::sort(starts.begin(), starts.end());
  if (goal_lanelets.empty())
    for (const GoalState& g : goal.any_of)
      for (const auto& area : g.areas) {
        const Vec2 mid = centroid(area);
        for (const Lanelet& l : net.lanelets) {
          bool hit = false;
          for (const Vec2& c : l.center) hit = hit || point_in_polygon(area, c);
          if (hit || point_in_polygon(l.polygon(), mid)) goal_lanelets.insert(l.id);
        }
      }
  std::vector<long> start_ids;
  for (const auto& s : starts) start_ids.push_back(s.second);
  std::vector<long> route;
  if (!goal_lanelets.empty()) {
    route = search_route(net, start_ids, goal_lanelets);
    if (route.empty())
      info->notes.push_back(
          "no route to the goal lanelets over successor and adjacent links: "
          "the reference goes straight on from the start");
  }
  if (route.empty()) route = {start_ids.front()};
  // Continue straight on beyond the goal (or from the start, for a goal in time only).
  {
    std::set<long> used(route.begin(), route.end());
    const double want = goal_lanelets.empty()
                            ? std::max(sc.ego.vx, 10.0) * sc.duration + kRouteBeyondGoal
                            : kRouteBeyondGoal;
    double extra = 0.0;
    while (extra < want) {
      const long next = straightest_successor(net, net.at(route.back()), used);
      if (!next) break;
      route.push_back(next);
      used.insert(next);
      extra += net.at(next).length();
    }
  }
  info->route = route;
  sc.reference.points = route_reference(net, route);
  if (sc.reference.points.size() < 2) r.fail(pp, "gives a reference path of one point");

  // Target speed: the route distance to the goal over the middle of its time window, for a goal
  // with an area; otherwise the initial speed.
  sc.target_speed = sc.ego.vx;
  {
    const GoalState& g = goal.any_of.front();
    if (!g.areas.empty()) {
      const Vec2 c = centroid(g.areas.front());
      const double dist =
          arc_position(sc.reference.points, c) - arc_position(sc.reference.points, ego);
      const double t_mid = 0.5 * (g.t_start + g.t_end);
      if (dist > 0 && t_mid > 0) {
        sc.target_speed = dist / t_mid;
        info->notes.push_back("target speed " + show(std::round(sc.target_speed * 100) / 100) +
                              " m/s: route distance to the goal / middle of its time window");
      }
    }
    if (g.has_speed && g.speed_hi < sc.target_speed && g.areas.empty())
      sc.target_speed = g.speed_hi;
  }
  sc.goal = std::move(goal);
  info->lanelets = std::move(net.lanelets);
  sc.commonroad = info;
  validate(sc.world);
  return sc;
}

Scenario load_commonroad(const std::filesystem::path& path, const CommonRoadOptions& opt) {
  const std::string text = read_file(path, std::size_t(1) << 30);
  if (text.empty()) throw InputError(path.string() + ": empty file");
  return parse_commonroad(text, path.string(), opt);
}

namespace {

// The run at the scenario's time steps 0, 1, ... (the control step at or just before each).
std::vector<TrajectoryRow> at_time_steps(const std::vector<TrajectoryRow>& rows, double dt) {
  std::vector<TrajectoryRow> out;
  if (rows.empty()) return out;
  std::size_t j = 0;
  for (int k = 0;; ++k) {
    const double t = k * dt;
    if (t > rows.back().t + 1e-9) break;
    while (j + 1 < rows.size() && rows[j + 1].t <= t + 1e-9) ++j;
    out.push_back(rows[j]);
  }
  return out;
}

// Composite Simpson's rule on equally spaced samples; a leftover last interval by the trapezoid.
double simpson(const std::vector<double>& f, double h) {
  const std::size_t n = f.size();
  if (n < 2) return 0.0;
  const std::size_t m = (n - 1) % 2 == 0 ? n : n - 1;  // samples covered by Simpson
  double s = 0.0;
  for (std::size_t i = 0; i + 2 < m; i += 2) s += h / 3.0 * (f[i] + 4.0 * f[i + 1] + f[i + 2]);
  if (m != n) s += 0.5 * h * (f[n - 2] + f[n - 1]);
  return s;
}

std::vector<double> diff(const std::vector<double>& v, double dt) {
  std::vector<double> d;
  for (std::size_t i = 1; i < v.size(); ++i) d.push_back((v[i] - v[i - 1]) / dt);
  return d;
}

std::vector<double> squared(std::vector<double> v) {
  for (double& x : v) x *= x;
  return v;
}

}  // namespace

std::vector<std::pair<std::string, double>> commonroad_costs(const Scenario& s,
                                                             const std::vector<TrajectoryRow>& rows,
                                                             const VehicleParams& vp) {
  const CommonRoadInfo& info = *s.commonroad;
  const double dt = info.dt;
  const std::vector<TrajectoryRow> st = at_time_steps(rows, dt);
  std::vector<std::vector<Vec2>> polygons;  // of the lanelets, once for every time step
  for (const Lanelet& l : info.lanelets) polygons.push_back(l.polygon());
  std::vector<double> speed, steer, lc, orient, vel_off, near_obst;
  for (const TrajectoryRow& r : st) {
    speed.push_back(r.v / std::cos(r.beta));
    steer.push_back(r.steer);
    // Lane centre: of the lanelet holding the CoG that runs closest to the ego's heading.
    double best = INFINITY, best_d = INFINITY, heading = r.psi;
    for (std::size_t i = 0; i < info.lanelets.size(); ++i) {
      if (!point_in_polygon(polygons[i], {r.x, r.y})) continue;
      const auto [d, h] = to_center(info.lanelets[i], {r.x, r.y});
      const double mismatch = std::abs(std::remainder(h - r.psi, kTwoPi));
      if (mismatch + d < best) {
        best = mismatch + d;
        best_d = d;
        heading = h;
      }
    }
    if (!std::isfinite(best_d))  // off every lanelet: the nearest centre line
      for (const Lanelet& l : info.lanelets) {
        const auto [d, h] = to_center(l, {r.x, r.y});
        if (d < best_d) {
          best_d = d;
          heading = h;
        }
      }
    lc.push_back(best_d);
    orient.push_back(std::remainder(r.psi - heading, kTwoPi));
    vel_off.push_back(std::isnan(info.goal_speed) ? 0.0 : info.goal_speed - speed.back());
    // Distance to the nearest recorded obstacle (traffic-light walls are not obstacles here).
    const std::vector<Vec2> fp = footprint(vp, {r.x, r.y, r.psi});
    double d = INFINITY;
    for (const Obstacle& o : s.world.obstacles) {
      if (o.label.rfind("traffic light", 0) == 0 || !o.present_at(r.t)) continue;
      d = std::min(d, footprint_distance(fp, o.at(r.t)));
    }
    near_obst.push_back(std::isfinite(d) ? std::exp(-0.2 * d) : 0.0);
  }
  const double T = st.empty() ? 0.0 : st.back().t - st.front().t;
  const std::vector<double> acc = diff(speed, dt);
  const double A = simpson(squared(acc), dt);
  const double J = simpson(squared(diff(acc, dt)), dt);
  const double SA = simpson(squared(steer), dt);
  const double SR = simpson(squared(diff(steer, dt)), dt);
  const double D = simpson(near_obst, dt);
  const double LC = simpson(squared(lc), dt);
  const double V = simpson(squared(vel_off), dt);
  const double O = simpson(squared(orient), dt);
  return {{"JB1", T},
          {"SA1", 0.1 * SA + 0.1 * SR + 1e5 * D},
          {"SM1", 50 * A + 50 * SA + 50 * SR + 1 * LC + 20 * V + 50 * O},
          {"WX1", 10 * T + 1 * V + 0.1 * A + 0.1 * J + 0.1 * D + 10 * LC},
          {"T", T},
          {"A", A},
          {"J", J},
          {"SA", SA},
          {"SR", SR},
          {"D", D},
          {"LC", LC},
          {"V", V},
          {"O", O}};
}

void check_cost_function(const std::string& cost) {
  static const std::set<std::string> costs{"JB1", "SA1", "SM1", "SM2", "SM3", "WX1"};
  if (!costs.count(cost))
    throw InputError("--cost = \"" + printable(cost) +
                     "\" is not a CommonRoad cost function "
                     "(JB1, SA1, SM1, SM2, SM3, WX1)");
}

std::string commonroad_solution_xml(const Scenario& s, const std::vector<TrajectoryRow>& rows,
                                    const VehicleParams& vp, const std::string& cost,
                                    const std::string& note) {
  const CommonRoadInfo& info = *s.commonroad;
  check_cost_function(cost);
  pugi::xml_document doc;
  pugi::xml_node decl = doc.append_child(pugi::node_declaration);
  decl.append_attribute("version") = "1.0";
  decl.append_attribute("encoding") = "UTF-8";
  if (!note.empty()) {
    std::string text = " " + note + " ";
    // "--" may not appear inside an XML comment.
    for (std::size_t i = text.find("--"); i != std::string::npos; i = text.find("--", i))
      text.replace(i, 2, "- -");
    doc.append_child(pugi::node_comment).set_value(text.c_str());
  }
  pugi::xml_node root = doc.append_child("CommonRoadSolution");
  root.append_attribute("benchmark_id") =
      ("KS2:" + cost + ":" + info.benchmark_id + ":2020a").c_str();
  pugi::xml_node traj = root.append_child("ksTrajectory");
  traj.append_attribute("planningProblem") = std::to_string(info.planning_problem_id).c_str();
  const std::vector<TrajectoryRow> st = at_time_steps(rows, info.dt);
  char buf[64];
  auto add = [&](pugi::xml_node n, const char* name, double v) {
    std::snprintf(buf, sizeof buf, "%.6f", v);
    n.append_child(name).text() = buf;
  };
  for (std::size_t k = 0; k < st.size(); ++k) {
    const TrajectoryRow& r = st[k];
    pugi::xml_node ks = traj.append_child("ksState");
    // The KS model's reference point is the rear axle.
    add(ks, "x", r.x - vp.lr * std::cos(r.psi));
    add(ks, "y", r.y - vp.lr * std::sin(r.psi));
    add(ks, "steeringAngle", r.steer);
    add(ks, "velocity", r.v / std::cos(r.beta));
    add(ks, "orientation", r.psi);
    ks.append_child("time").text() = static_cast<int>(k);
  }
  std::ostringstream os;
  doc.save(os, "  ");
  return os.str();
}

}  // namespace tentacles
