#include "tentacles/formats/json_io.hpp"

#include "tentacles/base/error.hpp"

namespace tentacles {

nlohmann::json fan_params_json(const FanParams& p) {
  return to_json(fan_fields(), p);
}

nlohmann::json fan_json(const Fan& fan, const FanParams& p, double step) {
  require_positive("step", step);
  if (fan.length / step > 1e6) fail_value("step", step, "gives more than 1e6 points a tentacle");
  nlohmann::json j = {{"family", to_string(fan.family)},
                      {"speed", fan.speed},
                      {"steer", fan.steer},
                      {"params", fan_params_json(p)},
                      {"length", fan.length},
                      {"collision_distance", fan.collision_distance},
                      {"kappa0", fan.kappa0},
                      {"kappa_max", fan.kappa_max},
                      {"kappa_limit", fan.kappa_limit},
                      {"dc", fan.dc}};
  if (fan.family == Family::vh2008) {
    j["speed_set"] = fan.speed_set;
    j["note"] = "vh2008 speed sets as restated by a public re-implementation, not verified";
  }
  nlohmann::json list = nlohmann::json::array();
  for (const Tentacle& t : fan.tentacles) {
    const SampledPath sp = sample(t.path, step);
    nlohmann::json points = nlohmann::json::array();
    for (std::size_t k = 0; k < sp.size(); ++k)
      points.push_back({sp.s[k], sp.x[k], sp.y[k], sp.theta[k], sp.kappa[k]});
    list.push_back({{"index", t.index},
                    {"kappa0", t.kappa0},
                    {"sharpness", t.sharpness},
                    {"length", t.length},
                    {"points", std::move(points)}});
  }
  j["tentacles"] = std::move(list);
  return j;
}

nlohmann::json decision_json(const Fan& fan, const Decision& d, const std::string& engine) {
  nlohmann::json list = nlohmann::json::array();
  for (const TentacleRecord& r : d.records) {
    list.push_back({{"index", r.index},
                    {"navigable", r.navigable},
                    {"obstacle_distance", r.obstacle_distance ? nlohmann::json(*r.obstacle_distance)
                                                              : nlohmann::json(nullptr)},
                    {"leaves_grid", r.leaves_grid},
                    {"sharpness", r.sharpness},
                    {"clearance", r.clearance},
                    {"curvature", r.curvature},
                    {"trajectory_distance", r.trajectory_distance},
                    {"trajectory", r.trajectory},
                    {"weighted",
                     {{"clearance", r.weighted_clearance},
                      {"curvature", r.weighted_curvature},
                      {"trajectory", r.weighted_trajectory}}},
                    {"combined", r.combined}});
  }
  return {{"family", to_string(fan.family)},
          {"engine", engine},
          {"speed", fan.speed},
          {"steer", fan.steer},
          {"collision_distance", fan.collision_distance},
          {"length", fan.length},
          {"kappa_max", fan.kappa_max},
          {"dc", fan.dc},
          {"selected", d.selected},
          {"fallback", d.fallback},
          {"deceleration", d.deceleration},
          {"deceleration_capped", d.deceleration_capped},
          {"tentacles", std::move(list)}};
}

nlohmann::json planner_params_json(const PlannerParams& p) {
  return to_json(planner_fields(), p);
}

nlohmann::json grid_spec_json(const GridSpec& g) {
  return {{"nx", g.nx},
          {"ny", g.ny},
          {"resolution", g.resolution},
          {"origin_x", g.origin_x},
          {"origin_y", g.origin_y}};
}

nlohmann::json cloud_params_json(const CloudParams& p) {
  return to_json(cloud_fields(), p);
}

}  // namespace tentacles
