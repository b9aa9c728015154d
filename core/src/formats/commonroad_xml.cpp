#include "commonroad_xml.hpp"

#include <cmath>

namespace tentacles::commonroad_xml {

namespace {

Vec2 rotate(const Vec2& p, double a) {
  const double c = std::cos(a), s = std::sin(a);
  return {c * p.x() - s * p.y(), s * p.x() + c * p.y()};
}

}  // namespace

double whole_steps(const Reader& r, const pugi::xml_node& n) {
  const double v = r.number(n);
  if (v != std::floor(v) || std::abs(v) > 1e9)
    r.fail(n, "= " + show(v) + " must be a whole number of time steps, at most 1e9");
  return v;
}

std::vector<Obstacle> read_shapes(const Reader& r, const pugi::xml_node& shape, bool in_group) {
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

}  // namespace tentacles::commonroad_xml
