// The CommonRoad importer against the five third-party files: counts and initial states read
// independently from the XML text, recorded trajectories, closed-loop runs, solution files and
// the errors for what it cannot handle.
#include <gtest/gtest.h>

#include <cmath>
#include <pugixml.hpp>
#include <regex>

#include "tentacles/base/io.hpp"
#include "tentacles/formats/commonroad.hpp"
#include "tentacles/formats/commonroad_check.hpp"
#include "tentacles/formats/commonroad_solution.hpp"
#include "tentacles/formats/commonroad_vehicle.hpp"
#include "tentacles/formats/run.hpp"
#include "tentacles/formats/scenario_reader.hpp"
#include "tentacles/sim/sensing.hpp"
#include "test_support.hpp"

namespace tentacles {
namespace {

namespace fs = std::filesystem;

fs::path scenario_dir() {
  return fs::path(TENTACLES_TEST_DATA_ROOT) / "commonroad" / "scenarios";
}

std::vector<fs::path> shipped_files() {
  std::vector<fs::path> out;
  for (const auto& e : fs::directory_iterator(scenario_dir()))
    if (e.path().extension() == ".xml") out.push_back(e.path());
  std::sort(out.begin(), out.end());
  return out;
}

std::size_t count(const std::string& text, const std::string& what) {
  std::size_t n = 0;
  for (auto p = text.find(what); p != std::string::npos; p = text.find(what, p + 1)) ++n;
  return n;
}

// The first number after `tag` inside the planning problem's initial state.
double initial_value(const std::string& text, const std::string& tag) {
  const std::string init = text.substr(text.find("<initialState>", text.find("<planningProblem")));
  const std::string block = init.substr(0, init.find("</initialState>"));
  const std::regex re("<" + tag + ">\\s*(?:<exact>)?\\s*([-+0-9.eE]+)");
  std::smatch m;
  EXPECT_TRUE(std::regex_search(block, m, re)) << tag;
  return std::stod(m[1]);
}

TEST(CommonRoad, FiveFilesShipped) {
  EXPECT_EQ(shipped_files().size(), 5u);
}

TEST(CommonRoad, EveryFileImportsWithTheFilesCountsAndInitialState) {
  for (const fs::path& f : shipped_files()) {
    SCOPED_TRACE(f.filename().string());
    const std::string text = read_file(f, std::size_t(1) << 30);
    const Scenario s = load_commonroad(f);
    ASSERT_TRUE(s.commonroad);
    const CommonRoadInfo& cr = *s.commonroad;
    EXPECT_EQ(s.lanelets.size(), count(text, "<lanelet id="));
    EXPECT_EQ(static_cast<std::size_t>(cr.dynamic_obstacles), count(text, "<dynamicObstacle "));
    EXPECT_EQ(static_cast<std::size_t>(cr.static_obstacles), count(text, "<staticObstacle "));
    EXPECT_EQ(static_cast<std::size_t>(cr.traffic_lights), count(text, "<trafficLight id="));
    EXPECT_DOUBLE_EQ(s.ego.x, initial_value(text, "x"));
    EXPECT_DOUBLE_EQ(s.ego.y, initial_value(text, "y"));
    EXPECT_DOUBLE_EQ(s.ego.psi, initial_value(text, "orientation"));
    EXPECT_DOUBLE_EQ(s.ego.vx, initial_value(text, "velocity"));
    EXPECT_FALSE(s.world.lanes.empty());
    EXPECT_TRUE(s.world.bounded());
    ASSERT_TRUE(s.goal);
    EXPECT_GT(s.reference.points.size(), 1u);
    EXPECT_FALSE(cr.route.empty());
    // The ego starts inside the drivable area.
    bool inside = false;
    for (const auto& q : s.world.lanes) inside = inside || point_in_polygon(q, {s.ego.x, s.ego.y});
    EXPECT_TRUE(inside);
  }
}

// Each <dynamicObstacle> of file f with the obstacle the reader made of it and the time step.
template <class F>
void for_each_dynamic(const fs::path& f, F&& check) {
  const Scenario s = load_commonroad(f);
  pugi::xml_document doc;
  ASSERT_TRUE(doc.load_file(f.c_str()));
  const double dt = doc.child("commonRoad").attribute("timeStepSize").as_double();
  for (const pugi::xml_node& dn : doc.child("commonRoad").children("dynamicObstacle")) {
    const std::string label = "dynamic obstacle " + std::string(dn.attribute("id").value());
    const auto it = std::find_if(s.world.obstacles.begin(), s.world.obstacles.end(),
                                 [&](const Obstacle& o) { return o.label.rfind(label, 0) == 0; });
    ASSERT_NE(it, s.world.obstacles.end()) << label;
    check(dn, *it, dt, s.world);
  }
}

TEST(CommonRoad, DynamicObstacleFollowsItsRecordedStates) {
  const fs::path f = scenario_dir() / "USA_US101-4_1_T-1.xml";
  int checked = 0;
  for_each_dynamic(
      f, [&](const pugi::xml_node& dn, const Obstacle& ob, double dt, const World& world) {
        const Obstacle* it = &ob;
        std::vector<std::array<double, 4>> states;  // t, x, y, heading
        auto read = [&](const pugi::xml_node& st) {
          const pugi::xml_node p = st.child("position").child("point");
          states.push_back({st.child("time").child("exact").text().as_double() * dt,
                            p.child("x").text().as_double(), p.child("y").text().as_double(),
                            st.child("orientation").child("exact").text().as_double()});
        };
        read(dn.child("initialState"));
        for (const pugi::xml_node& st : dn.child("trajectory").children("state")) read(st);
        for (std::size_t k = 0; k < states.size(); ++k) {
          const auto& [t, x, y, h] = states[k];
          EXPECT_TRUE(it->present_at(t));
          const Obstacle o = it->at(t);
          EXPECT_NEAR(o.center.x(), x, 1e-9);
          EXPECT_NEAR(o.center.y(), y, 1e-9);
          EXPECT_NEAR(std::remainder(o.heading - h, 2 * M_PI), 0.0, 1e-9);
          if (k + 1 < states.size()) {  // half-way: the mean of the neighbours
            const Obstacle mid = it->at(0.5 * (t + states[k + 1][0]));
            EXPECT_NEAR(mid.center.x(), 0.5 * (x + states[k + 1][1]), 1e-9);
            EXPECT_NEAR(mid.center.y(), 0.5 * (y + states[k + 1][2]), 1e-9);
          }
          ++checked;
        }
        // Absent after its last recorded state.
        EXPECT_FALSE(it->present_at(states.back()[0] + dt));
        const World w = world.at(states.back()[0] + dt);
        EXPECT_EQ(std::count_if(w.obstacles.begin(), w.obstacles.end(),
                                [&](const Obstacle& o) { return o.label == it->label; }),
                  0);
      });
  EXPECT_GT(checked, 500);
}

// The initial state's velocity belongs to the present: the prediction has it at the first state,
// where the recording has no past yet.
TEST(CommonRoad, TheFirstStatesVelocityIsKnownAtOnce) {
  const fs::path f = scenario_dir() / "USA_US101-4_1_T-1.xml";
  int checked = 0;
  for_each_dynamic(f, [&](const pugi::xml_node& dn, const Obstacle& ob, double dt, const World&) {
    const std::string label = ob.label;
    const pugi::xml_node init = dn.child("initialState");
    const double v = init.child("velocity").child("exact").text().as_double();
    const double psi = init.child("orientation").child("exact").text().as_double();
    const double t0 = init.child("time").child("exact").text().as_double() * dt;
    const Vec2 now = current_velocity(ob, t0);
    EXPECT_NEAR(now.x(), v * std::cos(psi), 1e-9) << label;
    EXPECT_NEAR(now.y(), v * std::sin(psi), 1e-9) << label;
    ++checked;
  });
  EXPECT_GT(checked, 10);
}

TEST(CommonRoad, EveryFileRunsToItsEndWithGoalAndCosts) {
  for (const fs::path& f : shipped_files()) {
    SCOPED_TRACE(f.filename().string());
    const Scenario s = load_commonroad(f);
    SimConfig cfg;
    cfg.snapshot_every = 0;
    const RunResult r = run_scenario(s, cfg);
    const RunMetrics& m = r.metrics;
    EXPECT_TRUE(m.has_goal);
    // The run ends at the goal, a collision, or the end of the goal's time window.
    if (!m.collision && !m.goal_reached) EXPECT_NEAR(m.time, s.goal->t_end(), 0.02);
    if (m.goal_reached) {  // the last recorded state is in the goal
      VehicleState at_goal;
      at_goal.x = r.rows.back().x;
      at_goal.y = r.rows.back().y;
      at_goal.psi = r.rows.back().psi;
      at_goal.vx = r.rows.back().v;
      EXPECT_DOUBLE_EQ(r.rows.back().t, m.goal_time);
      EXPECT_TRUE(s.goal->reached(m.goal_time, at_goal));
    }
    ASSERT_EQ(m.costs.size(), 13u);
    for (const auto& [k, v] : m.costs) EXPECT_TRUE(std::isfinite(v)) << k;
    EXPECT_EQ(m.costs[0].first, "JB1");
    EXPECT_NEAR(m.costs[0].second, std::floor(r.rows.back().t / 0.1 + 1e-9) * 0.1, 1e-9);
  }
}

TEST(CommonRoad, TimeOnlyGoalIsReachedByLastingUntilIt) {
  const Scenario s = load_commonroad(scenario_dir() / "FRA_Anglet-1_1_T-1.xml");
  const RunResult r = run_scenario(s, SimConfig{});
  if (!r.metrics.collision) {
    EXPECT_TRUE(r.metrics.goal_reached);
    EXPECT_NEAR(r.metrics.goal_time, 3.3, 1e-6);
  }
}

// Loading a CommonRoad file predicts its traffic (constant velocity, from the present only) and
// reads the speed limits of the route's lanelets from their MAX_SPEED signs, as zones of the
// reference; a params file can still turn the prediction off.
TEST(CommonRoad, LoadingPredictsTrafficAndReadsTheSpeedLimit) {
  SimConfig cfg;
  const Scenario s = load_scenario(scenario_dir() / "FRA_Anglet-1_1_T-1.xml", cfg);
  EXPECT_TRUE(cfg.prediction.enabled);
  EXPECT_EQ(to_string(cfg.prediction.model), "lane_following");
  EXPECT_EQ(to_string(cfg.prediction.gate), "reach");
  ASSERT_FALSE(s.speed_zones.empty()) << "the route has 274 (MAX_SPEED) signs";
  EXPECT_EQ(s.speed_limit, INFINITY) << "the goal has no speed interval";
  for (const SpeedZone& z : s.speed_zones) {
    EXPECT_GT(z.limit, 5.0);
    EXPECT_LT(z.limit, 40.0);
    EXPECT_LE(z.s_start, z.s_end);
    EXPECT_GE(z.s_start, 0.0);
  }
  ScenarioLoad off;
  off.params = nlohmann::json::parse(R"({"prediction": {"enabled": false}})");
  off.params_file = "off.json";
  SimConfig plain;
  load_scenario(scenario_dir() / "FRA_Anglet-1_1_T-1.xml", plain, off);
  EXPECT_FALSE(plain.prediction.enabled);
}

// The fan is drawn for the car that drives: the benchmark's BMW 320i by default (its wheelbase
// a + b and steering limit for the curvatures, its width for the circular families' zone), the
// project's own car and fan with commonroad_type 0, and a params file's fan fields win.
TEST(CommonRoad, TheFanIsDrawnForTheBenchmarksCar) {
  const std::filesystem::path file = scenario_dir() / "FRA_Anglet-1_1_T-1.xml";
  SimConfig bmw;
  load_scenario(file, bmw, {});
  EXPECT_DOUBLE_EQ(bmw.fan.vehicle_width, 1.610);
  EXPECT_DOUBLE_EQ(bmw.fan.wheelbase, bmw.vehicle.lf + bmw.vehicle.lr);
  EXPECT_NEAR(bmw.fan.wheelbase, 2.579, 1e-3);
  EXPECT_DOUBLE_EQ(bmw.fan.steer_max, 1.066);
  ScenarioLoad own;
  own.params = nlohmann::json::parse(R"({"vehicle": {"commonroad_type": 0}})");
  own.params_file = "own.json";
  SimConfig project;
  load_scenario(file, project, own);
  EXPECT_EQ(project.fan.vehicle_width, FanParams{}.vehicle_width);
  EXPECT_EQ(project.fan.wheelbase, FanParams{}.wheelbase);
  EXPECT_EQ(project.fan.steer_max, FanParams{}.steer_max);
  ScenarioLoad set;
  set.params = nlohmann::json::parse(R"({"fan": {"vehicle_width": 2.0}})");
  set.params_file = "set.json";
  SimConfig wide;
  load_scenario(file, wide, set);
  EXPECT_EQ(wide.fan.vehicle_width, 2.0);
}

TEST(CommonRoad, SolutionFileHasTheStructureCommonRoadExpects) {
  const Scenario s = load_commonroad(scenario_dir() / "USA_US101-4_1_T-1.xml");
  SimConfig cfg;
  cfg.vehicle = commonroad_vehicle(2);
  const RunResult r = run_scenario(s, cfg);
  const std::string xml = commonroad_solution_xml(s, r.rows, cfg.vehicle, "SM1");
  pugi::xml_document doc;
  ASSERT_TRUE(doc.load_string(xml.c_str()));
  const pugi::xml_node root = doc.child("CommonRoadSolution");
  ASSERT_TRUE(root);
  EXPECT_STREQ(root.attribute("benchmark_id").value(), "KS2:SM1:USA_US101-4_1_T-1:2020a");
  ASSERT_EQ(std::distance(root.children().begin(), root.children().end()), 1);
  const pugi::xml_node tr = root.child("ksTrajectory");
  EXPECT_STREQ(tr.attribute("planningProblem").value(), "458");
  const std::vector<std::string> fields{"x",        "y",           "steeringAngle",
                                        "velocity", "orientation", "time"};
  int k = 0;
  for (const pugi::xml_node& st : tr.children()) {
    EXPECT_STREQ(st.name(), "ksState");
    std::vector<std::string> names;
    for (const pugi::xml_node& c : st.children()) {
      names.push_back(c.name());
      EXPECT_TRUE(std::isfinite(c.text().as_double(NAN))) << c.name();
    }
    EXPECT_EQ(names, fields);
    EXPECT_EQ(st.child("time").text().as_int(-1), k);
    ++k;
  }
  EXPECT_EQ(k, static_cast<int>(std::floor(r.rows.back().t / 0.1 + 1e-9)) + 1);
  // The first state is the initial state, where the checker reads it: the vehicle's centre.
  const pugi::xml_node first = tr.first_child();
  EXPECT_NEAR(first.child("x").text().as_double(), s.ego.x, 1e-6);
  EXPECT_NEAR(first.child("y").text().as_double(), s.ego.y, 1e-6);
  EXPECT_NEAR(first.child("velocity").text().as_double(), s.ego.vx, 1e-6);
  testing::expect_input_error([&] { commonroad_solution_xml(s, r.rows, cfg.vehicle, "XX9"); },
                              "XX9");
  // The project's own car has no benchmark id.
  testing::expect_input_error([&] { commonroad_solution_xml(s, r.rows, VehicleParams{}, "SM1"); },
                              "needs a CommonRoad vehicle");
}

// A 2020a file with what the five shipped ones do not use: a goal on the adjacent lane (a lane
// change), circle and polygon goal areas, two goal states, a shapeGroup static obstacle, an
// environment obstacle, and a second planning problem.
std::string lane_change_file() {
  auto bound = [](double y, double x0, double x1) {
    std::string b;
    for (double x = x0; x <= x1 + 1e-9; x += 10)
      b += "<point><x>" + std::to_string(x) + "</x><y>" + std::to_string(y) + "</y></point>";
    return b;
  };
  auto lanelet = [&](int id, double y_right, double x0, double x1, const std::string& links) {
    return "<lanelet id=\"" + std::to_string(id) + "\"><leftBound>" + bound(y_right + 4.5, x0, x1) +
           "</leftBound><rightBound>" + bound(y_right, x0, x1) + "</rightBound>" + links +
           "<laneletType>highway</laneletType></lanelet>";
  };
  return R"(<?xml version="1.0"?><commonRoad commonRoadVersion="2020a" benchmarkID="ZAM_Test-1_1_T-1" timeStepSize="0.1">)" +
         lanelet(10, -2.25, 0, 150,
                 R"(<successor ref="12"/><adjacentLeft ref="11" drivingDir="same"/>)") +
         lanelet(11, 2.25, 0, 150,
                 R"(<successor ref="13"/><adjacentRight ref="10" drivingDir="same"/>)") +
         lanelet(12, -2.25, 150, 300,
                 R"(<predecessor ref="10"/><adjacentLeft ref="13" drivingDir="same"/>)") +
         lanelet(13, 2.25, 150, 300,
                 R"(<predecessor ref="11"/><adjacentRight ref="12" drivingDir="same"/>)") +
         R"(<staticObstacle id="50"><type>parkedVehicle</type><shape><shapeGroup>
              <rectangle><length>2</length><width>1</width></rectangle>
              <circle><radius>0.5</radius><center><x>3</x><y>0</y></center></circle></shapeGroup></shape>
            <initialState><position><point><x>60</x><y>-40</y></point></position><orientation><exact>0</exact></orientation>
            <time><exact>0</exact></time></initialState></staticObstacle>
          <environmentObstacle id="60"><type>building</type><shape><polygon>
              <point><x>0</x><y>30</y></point><point><x>10</x><y>30</y></point><point><x>10</x><y>40</y></point>
            </polygon></shape></environmentObstacle>
          <planningProblem id="7"><initialState><position><point><x>10</x><y>0</y></point></position>
            <orientation><exact>0</exact></orientation><time><exact>0</exact></time><velocity><exact>8</exact></velocity>
            <yawRate><exact>0</exact></yawRate><slipAngle><exact>0</exact></slipAngle></initialState>
            <goalState><position><circle><radius>2</radius><center><x>200</x><y>4.5</y></center></circle></position>
              <time><intervalStart>0</intervalStart><intervalEnd>400</intervalEnd></time></goalState>
            <goalState><position><polygon><point><x>500</x><y>0</y></point><point><x>510</x><y>0</y></point>
              <point><x>510</x><y>5</y></point></polygon></position>
              <time><exact>300</exact></time></goalState></planningProblem>
          <planningProblem id="8"><initialState><position><point><x>20</x><y>0</y></point></position>
            <orientation><exact>0</exact></orientation><time><exact>0</exact></time><velocity><exact>5</exact></velocity>
            </initialState><goalState><time><exact>50</exact></time></goalState></planningProblem></commonRoad>)";
}

TEST(CommonRoad, FeaturesBeyondTheShippedFilesImportAndRun) {
  const Scenario s = parse_commonroad(lane_change_file(), "lane_change.xml");
  const CommonRoadInfo& cr = *s.commonroad;
  EXPECT_EQ(s.lanelets.size(), 4u);
  EXPECT_EQ(cr.planning_problem_id, 7);
  EXPECT_EQ(cr.static_obstacles, 1);
  ASSERT_EQ(s.goal->any_of.size(), 2u);
  // Two shapes of the group and the building are obstacles.
  EXPECT_EQ(s.world.obstacles.size(), 3u);
  // The route changes lanes: it visits a right lane (10 or 12) and ends on the left (13 ...).
  const auto& route = cr.route;
  EXPECT_EQ(route.front(), 10);
  EXPECT_NE(std::find(route.begin(), route.end(), 13), route.end());
  // The reference ends in the left lane (y = 4.5) and starts in the right one (y = 0).
  EXPECT_NEAR(s.reference.points.front().y(), 0.0, 1e-9);
  EXPECT_NEAR(s.reference.points.back().y(), 4.5, 1e-9);
  const RunResult r = run_scenario(s, SimConfig{});
  EXPECT_FALSE(r.metrics.collision) << r.metrics.collision_with;
  EXPECT_TRUE(r.metrics.goal_reached);
  EXPECT_GT(r.rows.back().y, 0.0);
}

// A goal area's speed interval binds over the area's stretch of the route, not from the start.
TEST(CommonRoad, AGoalAreasSpeedBindsWhereTheAreaIs) {
  std::string text = lane_change_file();
  const std::string first = "<intervalEnd>400</intervalEnd></time>";
  text.replace(text.find(first), first.size(),
               first +
                   "<velocity><intervalStart>0</intervalStart><intervalEnd>4</intervalEnd>"
                   "</velocity>");
  const Scenario s = parse_commonroad(text, "slow_goal.xml");
  EXPECT_EQ(s.speed_limit, INFINITY) << "the other goal state has no speed interval";
  ASSERT_EQ(s.speed_zones.size(), 1u);
  const SpeedZone& z = s.speed_zones.front();
  EXPECT_EQ(z.limit, 4.0);
  const Polyline ref(s.reference.points);
  const double at_goal = ref.project({200.0, 4.5}).s;
  EXPECT_LE(z.s_start, at_goal);
  EXPECT_GE(z.s_end, at_goal);
  EXPECT_GT(z.s_start, ref.project({10.0, 0.0}).s + 100.0) << "the start is not limited";
  const RunResult r = run_scenario(s, SimConfig{});
  EXPECT_TRUE(r.metrics.goal_reached);
}

// Errors: one message with the file, the line and the value.
class CommonRoadErrors : public ::testing::Test {
 protected:
  std::string base = read_file(scenario_dir() / "ZAM_Tutorial-1_2_T-1.xml", 1 << 26);
  static std::string replaced(std::string s, const std::string& from, const std::string& to) {
    const auto p = s.find(from);
    EXPECT_NE(p, std::string::npos) << from;
    return s.replace(p, from.size(), to);
  }
  void expect_error(const std::string& text, const std::string& fragment) {
    testing::expect_input_error([&] { parse_commonroad(text, "bad.xml"); }, fragment);
    testing::expect_input_error([&] { parse_commonroad(text, "bad.xml"); }, "bad.xml");
  }
};

TEST_F(CommonRoadErrors, OtherVersions) {
  expect_error(replaced(base, "commonRoadVersion=\"2020a\"", "commonRoadVersion=\"2018b\""),
               "2018b");
}
TEST_F(CommonRoadErrors, SetBasedPredictionsMalformed) {
  expect_error(
      replaced(base, "<trajectory>", "<occupancySet><occupancy/></occupancySet><trajectory>"),
      "holds both a <trajectory> and an <occupancySet>");
  const std::size_t a = base.find("<trajectory>"), b = base.find("</trajectory>");
  ASSERT_NE(b, std::string::npos);
  std::string set = base;
  set.replace(a, b + 13 - a,
              "<occupancySet><occupancy><time><exact>3</exact></time></occupancy>"
              "</occupancySet>");
  expect_error(set, "<occupancy> needs a <shape> element");
}

// A set-based prediction: the obstacle's initial shape for one step, then one time-varying shape
// per occupancy (what the S-1 scenarios hold).
TEST_F(CommonRoadErrors, SetBasedPredictionsBecomeTimedShapes) {
  const std::size_t a = base.find("<trajectory>"), b = base.find("</trajectory>");
  std::string text = base;
  text.replace(a, b + 13 - a,
               "<occupancySet>"
               "<occupancy><shape><circle><radius>2</radius><center><x>10</x><y>5</y></center>"
               "</circle></shape><time><exact>1</exact></time></occupancy>"
               "<occupancy><shape><rectangle><length>4</length><width>2</width><center><x>12</x>"
               "<y>5</y></center></rectangle></shape><time><intervalStart>2</intervalStart>"
               "<intervalEnd>4</intervalEnd></time></occupancy></occupancySet>");
  const Scenario s = parse_commonroad(text, "set.xml");
  std::vector<const Obstacle*> set;
  for (const Obstacle& o : s.world.obstacles)
    if (o.label.find("set-based") != std::string::npos) set.push_back(&o);
  ASSERT_EQ(set.size(), 3u);
  EXPECT_EQ(s.commonroad->set_based_obstacles, 1);
  const double dt = s.commonroad->dt;
  EXPECT_TRUE(set[1]->present_at(1.5 * dt));
  EXPECT_FALSE(set[1]->present_at(2.5 * dt));
  EXPECT_EQ(set[1]->shape, Obstacle::Shape::circle);
  EXPECT_EQ(set[1]->center, Vec2(10, 5));
  EXPECT_TRUE(set[2]->present_at(3.9 * dt));
  EXPECT_FALSE(set[2]->present_at(4.5 * dt));
  EXPECT_FALSE(set[2]->moving());  // the occupancies are the prediction: each shape stands still
  SimConfig c;
  c.snapshot_every = 0;
  EXPECT_NO_THROW(simulate(s, c));
  // CommonRoad's checker sees the occupancy of time step 1 at step 1 only.
  const VehicleParams bmw = commonroad_vehicle(2);
  const KsSolutionState far{0, -500.0, -500.0, 0.0, 0.0, 0.0};
  auto at = [](int k, double x, double y) { return KsSolutionState{k, x, y, 0.0, 0.0, 0.0}; };
  const CheckVerdict hit = check_states(s, {far, at(1, 7.0, 5.0)}, bmw).check("obstacle_collision");
  EXPECT_FALSE(hit.passed);
  EXPECT_EQ(hit.first_failing_step, 1);
  EXPECT_TRUE(check_states(s, {far, at(1, -500.0, -500.0), at(2, 7.0, 5.0)}, bmw)
                  .check("obstacle_collision")
                  .passed);
}
TEST_F(CommonRoadErrors, DanglingReferences) {
  expect_error(replaced(base, "<adjacentLeft ref=\"2\"", "<adjacentLeft ref=\"987654\""),
               "adjacentLeft ref 987654 names no lanelet");
}
TEST_F(CommonRoadErrors, NaNAndNonNumbers) {
  expect_error(replaced(base, "<x>15.0</x>", "<x>nan</x>"), "finite");
  expect_error(replaced(base, "<x>15.0</x>", "<x>fifteen</x>"), "\"fifteen\" is not a number");
}
TEST_F(CommonRoadErrors, TruncatedAndWrongRoot) {
  expect_error(base.substr(0, base.size() / 2), "XML error");
  expect_error("<?xml version=\"1.0\"?><osm/>", "not a CommonRoad file");
  expect_error(replaced(replaced(base, "<planningProblem ", "<planningProblemX "),
                        "</planningProblem>", "</planningProblemX>"),
               "<planningProblem>");
}
TEST_F(CommonRoadErrors, ErrorsNameTheLine) {
  const std::string bad = replaced(base, "<x>15.0</x>", "<x>nan</x>");
  const std::size_t line =
      1 + static_cast<std::size_t>(std::count(bad.begin(), bad.begin() + bad.find("<x>nan"), '\n'));
  expect_error(bad, "bad.xml:" + std::to_string(line) + ":");
}

}  // namespace
}  // namespace tentacles
