#include "tentacles/formats/config_json.hpp"

#include "tentacles/base/field_table.hpp"

namespace tentacles {

using nlohmann::json;

const std::set<std::string>& config_sections() {
  static const std::set<std::string> s{"fan",
                                       "planner",
                                       "vehicle",
                                       "controller",
                                       "sensor",
                                       "prediction",
                                       "speed_policy",
                                       "reference_offset",
                                       "reference_window",
                                       "recovery",
                                       "simulation",
                                       "traffic",
                                       "idm_lane",
                                       "frenet"};
  return s;
}

void apply_sections(const json& j, const std::string& ptr, const std::string& source,
                    SimConfig& c) {
  auto section = [&](const auto& table, auto& target) {
    if (j.contains(table.section))
      apply_json(table, j[table.section], ptr + "/" + table.section, source, target);
  };
  section(fan_fields(), c.fan);
  section(planner_fields(), c.planner);
  section(vehicle_fields(), c.vehicle);
  section(controller_fields(), c.controller);
  section(sensor_fields(), c.sensor);
  section(prediction_fields(), c.prediction);
  section(speed_fields(), c.speed);
  section(offset_fields(), c.offset);
  section(recovery_fields(), c.recovery);
  section(window_fields(), c.window);
  section(simulation_fields(), c);
  section(traffic_fields(), c.traffic);
  section(idm_lane_fields(), c.idm_lane);
  section(frenet_fields(), c.frenet);
}

json sim_config_json(const SimConfig& c) {
  json j = to_json(simulation_fields(), c);
  j["family"] = to_string(c.family);
  if (!c.agent.empty()) j["agent"] = c.agent;
  j["idm_lane"] = to_json(idm_lane_fields(), c.idm_lane);
  j["frenet"] = to_json(frenet_fields(), c.frenet);
  j["engine"] = to_string(c.engine.engine);
  j["threads"] = c.engine.threads;
  j["off_bin"] = to_string(c.engine.off_bin);
  j["bins"] = to_json(bin_fields(), c.engine.bins);
  j["fan"] = to_json(fan_fields(), c.fan);
  j["planner"] = to_json(planner_fields(), c.planner);
  j["vehicle"] = to_json(vehicle_fields(), c.vehicle);
  j["controller"] = to_json(controller_fields(), c.controller);
  j["sensor"] = to_json(sensor_fields(), c.sensor);
  j["traffic"] = to_json(traffic_fields(), c.traffic);
  j["prediction"] = to_json(prediction_fields(), c.prediction);
  j["speed_policy"] = to_json(speed_fields(), c.speed);
  j["reference_offset"] = to_json(offset_fields(), c.offset);
  j["recovery"] = to_json(recovery_fields(), c.recovery);
  j["reference_window"] = to_json(window_fields(), c.window);
  j["seed"] = c.seed;
  return j;
}

}  // namespace tentacles
