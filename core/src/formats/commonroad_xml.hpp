// The CommonRoad reader's XML helpers (private to core/src): a pugixml reader whose errors name
// the file and line, and the shape elements every obstacle kind and goal area is built from.
#pragma once

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <map>
#include <numbers>
#include <pugixml.hpp>
#include <string>
#include <vector>

#include "tentacles/base/error.hpp"
#include "tentacles/sim/world.hpp"

namespace tentacles::commonroad_xml {

constexpr double kTwoPi = 2.0 * std::numbers::pi;

// What the label of an occupancy of a set-based prediction says it is (the checker reads it).
constexpr const char* kSetBased = "set-based";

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

// A whole number of time steps, |n| <= 1e9.
double whole_steps(const Reader& r, const pugi::xml_node& n);

// A shape element (rectangle, circle, polygon; a shapeGroup gives several) in its own frame.
std::vector<Obstacle> read_shapes(const Reader& r, const pugi::xml_node& shape,
                                  bool in_group = false);
// A shape placed at a pose.
Obstacle placed(Obstacle o, const Vec2& pos, double psi);
// The outline as a polygon; a circle as a regular polygon of kCirclePolygonSides.
std::vector<Vec2> as_polygon(const Obstacle& o);
constexpr int kCirclePolygonSides = 32;

}  // namespace tentacles::commonroad_xml

namespace tentacles {
struct CommonRoadInfo;
struct LaneletNetwork;
}  // namespace tentacles

namespace tentacles::commonroad_xml {

// The obstacle elements (commonroad_obstacles.cpp), appended to world.obstacles and counted in
// info: static and environment obstacles at their pose, dynamic ones along their recorded states.
void read_obstacles(const Reader& r, const pugi::xml_node& root, double dt, World& world,
                    CommonRoadInfo& info);
// Traffic lights: walls across the stop lines of their lanelets while red or yellow, up to
// `horizon` [s].
void read_traffic_lights(const Reader& r, const pugi::xml_node& root, const LaneletNetwork& net,
                         const std::map<long, pugi::xml_node>& lanelet_nodes, double dt,
                         double horizon, World& world, CommonRoadInfo& info);

}  // namespace tentacles::commonroad_xml
