#include "tentacles/formats/scenario_writer.hpp"

namespace tentacles {

using nlohmann::json;

json scenario_json(const Scenario& s, const std::string& track_csv) {
  json j;
  j["name"] = s.name;
  j["duration"] = s.duration;
  auto pts = [](const std::vector<Vec2>& v) {
    json a = json::array();
    for (const Vec2& p : v) a.push_back({p.x(), p.y()});
    return a;
  };
  if (s.world.has_road) {
    if (!track_csv.empty())
      j["road"] = {{"track_csv", track_csv}};
    else {
      json widths = json::array();
      for (std::size_t i = 0; i < s.world.road.centerline.size(); ++i)
        widths.push_back({s.world.road.width_left[i], s.world.road.width_right[i]});
      j["road"] = {{"centerline", pts(s.world.road.centerline)},
                   {"widths", widths},
                   {"closed", s.world.road.closed}};
    }
  }
  json obs = json::array();
  for (const Obstacle& o : s.world.obstacles) {
    json x;
    switch (o.shape) {
      case Obstacle::Shape::circle:
        x = {{"shape", "circle"}, {"center", {o.center.x(), o.center.y()}}, {"radius", o.radius}};
        break;
      case Obstacle::Shape::rectangle:
        x = {{"shape", "rectangle"},
             {"center", {o.center.x(), o.center.y()}},
             {"length", o.length},
             {"width", o.width},
             {"heading", o.heading}};
        break;
      case Obstacle::Shape::polygon:
        x = {{"shape", "polygon"}, {"points", pts(o.points)}};
        break;
    }
    if (o.velocity.squaredNorm() > 0) x["velocity"] = {o.velocity.x(), o.velocity.y()};
    if (!o.waypoints.empty()) x["waypoints"] = o.waypoints;
    obs.push_back(x);
  }
  j["obstacles"] = obs;
  j["ego"] = {{"x", s.ego.x}, {"y", s.ego.y}, {"heading", s.ego.psi}, {"speed", s.ego.vx}};
  j["target_speed"] = s.target_speed;
  if (s.goal_distance > 0) j["goal_distance"] = s.goal_distance;
  return j;
}

}  // namespace tentacles
