// Scenario files and configuration JSON: the field tables (every field overridable by name and
// recorded), the strict reader's messages, the writer read back, and the metrics list.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>

#include "mpi_runs.hpp"
#include "run_output.hpp"
#include "tentacles/base/json_reader.hpp"
#include "tentacles/formats/config_json.hpp"
#include "tentacles/formats/scenario_reader.hpp"
#include "tentacles/formats/scenario_writer.hpp"
#include "tentacles/perception/point_cloud.hpp"
#include "test_support.hpp"

namespace tentacles {
namespace {

using nlohmann::json;

// A value for a field that obeys its rule and differs from `now`.
json changed(const Rule& rule, const json& now) {
  if (now.is_boolean()) return !now.get<bool>();
  if (now.is_string()) {
    for (const std::string& c : rule.choices)
      if (c != now.get<std::string>()) return c;
    return now;
  }
  if (now.is_number_integer()) {
    const long v = now.get<long>();
    return rule.kind == Rule::Kind::range && v + 2 > rule.hi ? v - 2 : v + 2;  // odd stays odd
  }
  const double v = now.get<double>();
  if (rule.kind == Rule::Kind::range) return 0.5 * (v + (v + 0.01 <= rule.hi ? rule.hi : rule.lo));
  return v + 0.125;
}

// Every field of a table: changed in JSON, applied by name, recorded back the same.
template <class T>
void every_field_round_trips(const FieldTable<T>& table) {
  SCOPED_TRACE(table.section);
  const T defaults{};
  json in = to_json(table, defaults);
  ASSERT_EQ(in.size(), table.fields.size()) << "two fields share a name";
  for (const Field<T>& f : table.fields) in[f.name] = changed(f.rule, in[f.name]);
  T t{};
  apply_json(table, in, "/" + std::string(table.section), "test.json", t);
  EXPECT_EQ(to_json(table, t), in);
  for (const Field<T>& f : table.fields) EXPECT_NE(to_json(table, defaults)[f.name], in[f.name]);
}

TEST(FieldTables, EveryFieldIsOverridableByNameAndRecorded) {
  every_field_round_trips(fan_fields());
  every_field_round_trips(planner_fields());
  every_field_round_trips(vehicle_fields());
  every_field_round_trips(controller_fields());
  every_field_round_trips(sensor_fields());
  every_field_round_trips(prediction_fields());
  every_field_round_trips(simulation_fields());
  every_field_round_trips(lidar_fields());
  every_field_round_trips(cloud_fields());
  every_field_round_trips(bin_fields());
  every_field_round_trips(speed_fields());
  every_field_round_trips(offset_fields());
}

TEST(FieldTables, TheResolvedConfigurationRecordsEverySection) {
  SimConfig c;
  c.sensor.lidar.mount_y = 0.3;
  c.fan.vh_count = 41;
  const json j = sim_config_json(c);
  EXPECT_EQ(j["sensor"]["mount_y"], 0.3);  // once recorded nowhere
  EXPECT_EQ(j["fan"]["vh_count"], 41);
  for (const std::string& s : config_sections()) {
    if (s == "simulation") continue;  // its fields sit at the top level
    EXPECT_TRUE(j.contains(s)) << s;
  }
  EXPECT_EQ(j["fan"].size(), fan_fields().fields.size());
  EXPECT_EQ(j["sensor"].size(), sensor_fields().fields.size());
  EXPECT_TRUE(j.contains("plan_period") && j.contains("rasterize_full") && j.contains("seed"));
}

TEST(FieldTables, MessagesNameThePointerAndTheRule) {
  auto apply = [](const std::string& text) {
    SimConfig c;
    apply_sections(json::parse(text), "", "p.json", c);
  };
  testing::expect_input_error([&] { apply(R"({"fan": {"t0": -1}})"); },
                              "p.json: /fan/t0 = -1: must be > 0");
  testing::expect_input_error([&] { apply(R"({"fan": {"count": 1}})"); },
                              "/fan/count = 1: must be in [2, 10001]");
  testing::expect_input_error([&] { apply(R"({"fan": {"count": 4.5}})"); },
                              "/fan/count = 4.5: must be an integer");
  testing::expect_input_error([&] { apply(R"({"vehicle": {"mas": 1}})"); },
                              "/vehicle/mas = 1: unknown key");
  testing::expect_input_error([&] { apply(R"({"sensor": {"mode": "radar"}})"); },
                              "/sensor/mode = \"radar\": is not one of map, lidar");
  testing::expect_input_error([&] { apply(R"({"prediction": {"enabled": 1}})"); },
                              "/prediction/enabled = 1: must be true or false");
  testing::expect_input_error([&] { apply(R"({"planner": []})"); },
                              "/planner = []: must be an object");
  // validate() names the section and the field for values set in code.
  SimConfig c;
  c.vehicle.mass = -2;
  testing::expect_input_error([&] { validate(c); }, "vehicle mass = -2 must be > 0");
  c = SimConfig{};
  c.fan.vh_count = 40;
  testing::expect_input_error([&] { validate(c); }, "fan vh_count = 40 must be odd");
}

TEST(JsonReader, RefusesDuplicateKeysAndDeepNesting) {
  testing::expect_input_error([] { parse_json_strict(R"({"a": 1, "a": 2})", "d.json"); },
                              "d.json: duplicate key 'a'");
  testing::expect_input_error([] { parse_json_strict(std::string(100, '['), "n.json"); },
                              "nesting deeper than 64");
  testing::expect_input_error([] { parse_json_strict("{\"a\": }", "m.json"); },
                              "m.json: malformed JSON");
}

TEST(ScenarioFiles, SectionsOverrideTheConfigurationByName) {
  const std::string text = R"({"road": {"centerline": [[0, 0], [100, 0]]},
    "prediction": {"enabled": true, "horizon": 2},
    "simulation": {"plan_period": 0.2},
    "sensor": {"mount_y": 0.25},
    "fan": {"vh_radius_ratio": 1.2}})";
  SimConfig c;
  parse_scenario(text, "s.json", c, ".");
  EXPECT_TRUE(c.prediction.enabled);
  EXPECT_EQ(c.prediction.horizon, 2.0);
  EXPECT_EQ(c.plan_period, 0.2);
  EXPECT_EQ(c.sensor.lidar.mount_y, 0.25);
  EXPECT_EQ(c.fan.vh_radius_ratio, 1.2);
}

TEST(ScenarioFiles, TheWriterReadsBackAsTheSameScenario) {
  Scenario s;
  s.name = "round trip";
  s.duration = 12.5;
  s.world.has_road = true;
  s.world.road.centerline = {{0, 0}, {50, 5}, {100, 0}};
  s.world.road.width_left = {3.0, 3.5, 4.0};
  s.world.road.width_right = {2.0, 2.5, 3.0};
  Obstacle c;
  c.center = {30, 1};
  c.radius = 1.5;
  c.velocity = {-1, 0};
  Obstacle r;
  r.shape = Obstacle::Shape::rectangle;
  r.center = {60, -1};
  r.length = 4;
  r.width = 2;
  r.heading = 0.3;
  r.waypoints = {{0, 60, -1}, {5, 70, -1}};
  Obstacle p;
  p.shape = Obstacle::Shape::polygon;
  p.points = {{80, 0}, {82, 0}, {81, 2}};
  p.center = p.points.front();
  s.world.obstacles = {c, r, p};
  s.ego.x = 1;
  s.ego.y = 0.5;
  s.ego.psi = 0.1;
  s.ego.vx = 4;
  s.target_speed = 7;
  SimConfig cfg;
  const Scenario back = parse_scenario(scenario_json(s).dump(), "w.json", cfg, ".");
  EXPECT_EQ(back.name, s.name);
  EXPECT_EQ(back.duration, s.duration);
  EXPECT_EQ(back.world.road.centerline, s.world.road.centerline);
  EXPECT_EQ(back.world.road.width_left, s.world.road.width_left);
  EXPECT_EQ(back.world.road.width_right, s.world.road.width_right);
  ASSERT_EQ(back.world.obstacles.size(), 3u);
  EXPECT_EQ(back.world.obstacles[0].velocity, c.velocity);
  EXPECT_EQ(back.world.obstacles[1].waypoints, r.waypoints);
  EXPECT_EQ(back.world.obstacles[1].heading, r.heading);
  EXPECT_EQ(back.world.obstacles[2].points, p.points);
  EXPECT_EQ(back.ego.x, s.ego.x);
  EXPECT_EQ(back.ego.psi, s.ego.psi);
  EXPECT_EQ(back.target_speed, s.target_speed);
  EXPECT_EQ(back.reference.points, s.world.road.centerline);
}

RunMetrics sample_metrics() {
  RunMetrics m;
  m.collision = true;
  m.collision_with = "obstacle 3";
  m.collision_time = 4.5;
  m.collision_side = "rear";
  m.has_goal = true;
  m.goal_time = 3.25;
  m.costs = {{"JB1", 1.5}, {"SM1", 2.25}};
  m.lateral_security_distance = {NAN, 0.75, 1.5};
  m.rms_steer = 0.125;
  m.fallback_cycles = 7;
  m.latency_p99_us = 12.5;
  return m;
}

TEST(Metrics, TheMpiSerialisationCarriesEveryField) {
  const RunMetrics m = sample_metrics();
  const RunMetrics back = studies::mpi::deserialize(studies::mpi::serialize(m));
  EXPECT_EQ(studies::metrics_json(back).dump(), studies::metrics_json(m).dump());
  EXPECT_EQ(back.has_goal, m.has_goal);
}

TEST(Metrics, JsonShowsCollisionAndGoalFieldsOnlyWhereTheyApply) {
  RunMetrics m = sample_metrics();
  json j = studies::metrics_json(m);
  EXPECT_EQ(j["collision_with"], "obstacle 3");
  EXPECT_EQ(j["collision_side"], "rear");
  EXPECT_EQ(j["goal_time"], 3.25);
  EXPECT_EQ(j["planning_latency_us"]["p99"], 12.5);
  EXPECT_EQ(j["lateral_security_distance_min"], 0.75);
  EXPECT_TRUE(j["lateral_security_distance"][0].is_null());
  EXPECT_EQ(j["commonroad_costs"]["SM1"], 2.25);
  EXPECT_FALSE(j.contains("has_goal"));
  m.collision = false;
  m.has_goal = false;
  m.costs.clear();
  j = studies::metrics_json(m);
  EXPECT_TRUE(j["collision_with"].is_null());
  EXPECT_TRUE(j["collision_time"].is_null());
  EXPECT_FALSE(j.contains("goal_reached"));
  EXPECT_FALSE(j.contains("commonroad_costs"));
}

}  // namespace
}  // namespace tentacles

namespace tentacles {
namespace {

void write_text(const std::filesystem::path& p, const std::string& text) {
  std::ofstream(p) << text;
}

// A short road with an obstacle; `sections` are written into the scenario itself.
std::string short_scenario(const std::string& sections) {
  return R"({"name": "p", "duration": 8, "road": {"centerline": [[0, 0], [80, 0]]},
    "obstacles": [{"shape": "circle", "center": [25, 0.5], "radius": 1}],
    "ego": {"speed": 6}, "target_speed": 6)" +
         sections + "}";
}

TEST(ParamsFile, EqualsTheSameOverridesWrittenInTheScenario) {
  const auto dir = testing::temp_dir("params");
  const std::string sections = R"("planner": {"a0": 0.3, "a2": 0.6}, "fan": {"dc_scale": 1.1},
    "controller": {"preview_time": 0.8})";
  write_text(dir / "inside.json", short_scenario(", " + sections));
  write_text(dir / "plain.json", short_scenario(R"(, "planner": {"a1": 0.4})"));
  write_text(dir / "params.json", "{" + sections + "}");
  ScenarioLoad load;
  read_params_file((dir / "params.json").string(), load);
  SimConfig inside, outside;
  const Scenario a = load_scenario(dir / "inside.json", inside);
  const Scenario b = load_scenario(dir / "plain.json", outside, load);
  inside.planner.a1 = 0.4;  // the plain scenario's own override, kept under the file's
  EXPECT_EQ(sim_config_json(inside), sim_config_json(outside));
  inside.engine.engine = outside.engine.engine = Engine::fast;
  const RunResult ra = simulate(a, inside), rb = simulate(b, outside);
  ASSERT_EQ(ra.rows.size(), rb.rows.size());
  for (std::size_t k = 0; k < ra.rows.size(); ++k) {
    EXPECT_EQ(ra.rows[k].x, rb.rows[k].x);
    EXPECT_EQ(ra.rows[k].selected, rb.rows[k].selected);
  }
}

TEST(ParamsFile, ItsSectionsApplyOnTopOfTheScenarios) {
  const auto dir = testing::temp_dir("params_top");
  write_text(dir / "s.json", short_scenario(R"(, "planner": {"a0": 0.9, "a1": 0.05})"));
  write_text(dir / "p.json", R"({"planner": {"a0": 0.2}, "provenance": {"git_sha": "x"}})");
  ScenarioLoad load;
  read_params_file((dir / "p.json").string(), load);
  SimConfig c;
  load_scenario(dir / "s.json", c, load);
  EXPECT_EQ(c.planner.a0, 0.2);   // the file's
  EXPECT_EQ(c.planner.a1, 0.05);  // the scenario's
}

TEST(ParamsFile, BadFilesNameTheFileAndThePlace) {
  const auto dir = testing::temp_dir("params_bad");
  auto refuse = [&](const std::string& text, const std::string& fragment) {
    write_text(dir / "bad.json", text);
    ScenarioLoad load;
    testing::expect_input_error([&] { read_params_file((dir / "bad.json").string(), load); },
                                fragment);
  };
  refuse(R"({"fan": {"t0": "7"}})", "bad.json: /fan/t0 = \"7\": must be a number");
  refuse(R"({"fan": {"count": 0}})", "bad.json: /fan/count = 0: must be in [2, 10001]");
  refuse(R"({"road": {}})", "bad.json: /road = {}: unknown key");
  refuse("", "bad.json: empty file");
  ScenarioLoad load;
  testing::expect_input_error([&] { read_params_file((dir / "none.json").string(), load); },
                              "none.json");
}

}  // namespace
}  // namespace tentacles
