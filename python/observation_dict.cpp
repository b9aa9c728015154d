#include "observation_dict.hpp"

#include <pybind11/stl.h>

#include <cmath>

#include "tentacles/base/error.hpp"

namespace tentacles::pyapi {

double number(const py::dict& d, const char* key, const std::string& where,
              std::optional<double> fallback) {
  if (!d.contains(key)) {
    if (!fallback) throw InputError(where + ": missing \"" + key + "\"");
    return *fallback;
  }
  const double v = py::cast<double>(d[key]);
  if (!std::isfinite(v)) fail_value(where + " " + key, v, "must be finite");
  return v;
}

Vec2 pair_of(const py::handle& h, const std::string& where) {
  const auto xy = py::cast<std::vector<double>>(h);
  if (xy.size() != 2 || !std::isfinite(xy[0]) || !std::isfinite(xy[1]))
    throw InputError(where + ": must be two finite numbers [x, y]");
  return {xy[0], xy[1]};
}

ObservedObject object_from(const py::dict& d, const std::string& where) {
  ObservedObject o;
  const std::string shape = d.contains("shape") ? py::cast<std::string>(d["shape"]) : "circle";
  Obstacle& s = o.shape;
  if (shape == "circle") {
    s.shape = Obstacle::Shape::circle;
    s.center = pair_of(d["center"], where + " center");
    s.radius = number(d, "radius", where);
  } else if (shape == "rectangle") {
    s.shape = Obstacle::Shape::rectangle;
    s.center = pair_of(d["center"], where + " center");
    s.length = number(d, "length", where);
    s.width = number(d, "width", where);
    s.heading = number(d, "heading", where, 0.0);
  } else if (shape == "polygon") {
    s.shape = Obstacle::Shape::polygon;
    for (const py::handle p : py::cast<py::list>(d["points"]))
      s.points.push_back(pair_of(p, where + " points"));
    if (s.points.size() < 3) throw InputError(where + ": a polygon needs 3 points or more");
    Vec2 c(0, 0);
    for (const Vec2& p : s.points) c += p;
    s.center = c / static_cast<double>(s.points.size());
  } else {
    throw InputError(where + ": shape \"" + shape + "\" is not circle, rectangle or polygon");
  }
  if (d.contains("velocity")) o.velocity = pair_of(d["velocity"], where + " velocity");
  o.moving = d.contains("moving") ? py::cast<bool>(d["moving"]) : o.velocity.squaredNorm() > 0.0;
  return o;
}

py::dict object_dict(const ObservedObject& o) {
  py::dict d;
  const Obstacle& s = o.shape;
  if (s.shape == Obstacle::Shape::circle) {
    d["shape"] = "circle";
    d["radius"] = s.radius;
  } else if (s.shape == Obstacle::Shape::rectangle) {
    d["shape"] = "rectangle";
    d["length"] = s.length;
    d["width"] = s.width;
    d["heading"] = s.heading;
  } else {
    d["shape"] = "polygon";
    py::list points;
    for (const Vec2& p : s.points) points.append(py::make_tuple(p.x(), p.y()));
    d["points"] = points;
  }
  d["center"] = py::make_tuple(s.center.x(), s.center.y());
  d["velocity"] = py::make_tuple(o.velocity.x(), o.velocity.y());
  d["moving"] = o.moving;
  return d;
}

VehicleState ego_from(const py::dict& d, const std::string& where) {
  VehicleState s;
  s.x = number(d, "x", where, 0.0);
  s.y = number(d, "y", where, 0.0);
  s.psi = number(d, "psi", where, 0.0);
  s.vx = number(d, "v", where);
  s.steer = number(d, "steer", where, 0.0);
  s.yaw_rate = number(d, "yaw_rate", where, 0.0);
  s.vy = number(d, "vy", where, 0.0);
  s.accel = number(d, "accel", where, 0.0);
  s.lateral_accel = number(d, "lateral_accel", where, 0.0);
  return s;
}

py::dict ego_dict(const VehicleState& s) {
  py::dict d;
  d["x"] = s.x;
  d["y"] = s.y;
  d["psi"] = s.psi;
  d["v"] = s.vx;
  d["steer"] = s.steer;
  d["yaw_rate"] = s.yaw_rate;
  d["vy"] = s.vy;
  d["accel"] = s.accel;
  d["lateral_accel"] = s.lateral_accel;
  return d;
}

py::dict command_dict(const Command& c, const AgentRecord& r) {
  py::dict out;
  out["steer"] = c.steer;
  out["steer_reason"] = to_string(c.steer_reason);
  out["speed"] = c.v_cmd;
  out["speed_target"] = c.speed;
  out["speed_reason"] = to_string(c.speed_reason);
  out["brake"] = c.brake;
  out["reverse"] = c.reverse;
  out["planned"] = r.planned;
  out["selected"] = r.decision.selected;
  out["fallback"] = r.decision.fallback;
  out["searched"] = r.searched;
  return out;
}

Command command_from(const py::handle& out, const std::string& where) {
  if (!py::isinstance<py::dict>(out))
    throw InputError(where + ": step() returned " + std::string(py::repr(out)) +
                     ", not a dict {\"steer\": rad, \"speed\": m/s}");
  const py::dict d = py::reinterpret_borrow<py::dict>(out);
  Command c;
  c.steer = number(d, "steer", where);
  c.v_cmd = number(d, "speed", where);
  c.speed = number(d, "speed_target", where, c.v_cmd);
  c.brake = number(d, "brake", where, 0.0);
  if (c.brake < 0.0) fail_value(where + " brake", c.brake, "must be >= 0");
  if (d.contains("reverse")) {
    if (!py::isinstance<py::bool_>(d["reverse"]))
      throw InputError(where + " reverse: " + std::string(py::repr(d["reverse"])) +
                       ", not true or false");
    c.reverse = d["reverse"].cast<bool>();
  }
  return c;
}

}  // namespace tentacles::pyapi
