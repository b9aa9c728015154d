// CommonRoad by its own rules: the benchmark's vehicles, the KS model as the loop drives it, the
// feasibility of state pairs, the solution files the loop writes and the checker that reads any.
#include <cmath>
#include <filesystem>
#include <string>

#include "tentacles/formats/commonroad.hpp"
#include "tentacles/formats/commonroad_check.hpp"
#include "tentacles/formats/commonroad_solution.hpp"
#include "tentacles/formats/commonroad_vehicle.hpp"
#include "tentacles/formats/run.hpp"
#include "tentacles/formats/scenario_reader.hpp"
#include "test_support.hpp"

namespace tentacles {
namespace {

namespace fs = std::filesystem;

fs::path shipped(const std::string& name) {
  return fs::path(TENTACLES_TEST_DATA_ROOT) / "commonroad" / "scenarios" / (name + ".xml");
}

TEST(CommonRoadVehicle, TheThreeTypesHaveCommonRoadsParameters) {
  const VehicleParams bmw = commonroad_vehicle(2);
  EXPECT_EQ(bmw.model, VehicleModel::ks);
  EXPECT_DOUBLE_EQ(bmw.length, 4.508);
  EXPECT_DOUBLE_EQ(bmw.width, 1.610);
  EXPECT_NEAR(bmw.lf, 1.1562, 1e-4);
  EXPECT_NEAR(bmw.lr, 1.4227, 1e-4);
  EXPECT_DOUBLE_EQ(bmw.steer_max, 1.066);
  EXPECT_DOUBLE_EQ(bmw.steer_rate_max, 0.4);
  EXPECT_DOUBLE_EQ(bmw.v_switch, 7.319);
  EXPECT_DOUBLE_EQ(bmw.a_max, 11.5);
  EXPECT_DOUBLE_EQ(commonroad_vehicle(1).steer_max, 0.910);
  EXPECT_DOUBLE_EQ(commonroad_vehicle(3).v_switch, 7.824);
  EXPECT_EQ(commonroad_vehicle_id(commonroad_vehicle(3)), "KS3");
  testing::expect_input_error([] { commonroad_vehicle(4); }, "commonroad_type = 4");
}

TEST(CommonRoadVehicle, TheKsModelSaturatesWhatItCannotDo) {
  VehicleParams p = commonroad_vehicle(2);
  VehicleState s;
  s.vx = 10.0;
  // A full-lock command: the steering angle grows at 0.4 rad/s at most.
  for (int k = 0; k < 500; ++k) s = step_vehicle(s, p, 1.0, 10.0);
  EXPECT_LE(s.steer, 0.4 * 0.5 + 1e-9);
  // ...and never past what the friction circle allows at this speed.
  EXPECT_LE(s.vx * s.vx * std::tan(s.steer) / p.wheelbase(), p.a_max + 1e-9);
  // Above v_switch the drive's limit is a_max v_switch / v.
  EXPECT_NEAR(ks_acceleration(p, 14.638, 11.5), 11.5 * 7.319 / 14.638, 1e-12);
  EXPECT_EQ(ks_acceleration(p, p.speed_max, 1.0), 0.0);
  EXPECT_EQ(ks_steering_rate(p, p.steer_max, 0.3), 0.0);
  EXPECT_EQ(ks_steering_rate(p, 0.0, -0.9), -0.4);
}

// States of the KS model under held inputs, as a solution holds them.
std::vector<KsSolutionState> ks_states(const VehicleParams& p, double u1, double u2, int n) {
  std::vector<KsSolutionState> out;
  KsState x{0.0, 0.0, 0.0, 8.0, 0.3};
  for (int k = 0; k < n; ++k) {
    out.push_back(
        {k, x[0] + p.lr * std::cos(x[4]), x[1] + p.lr * std::sin(x[4]), x[2], x[3], x[4]});
    x = ks_integrate(x, u1, u2, 0.1, 100, p);
  }
  return out;
}

TEST(KsFeasibility, TheModelsOwnMotionIsFeasibleAndMoreIsNot) {
  const VehicleParams p = commonroad_vehicle(2);
  const auto ok = ks_states(p, 0.3, -2.0, 20);
  for (std::size_t k = 0; k + 1 < ok.size(); ++k)
    EXPECT_TRUE(ks_transition(ok[k], ok[k + 1], p, 0.1).feasible) << k;
  // Steering at 0.8 rad/s: twice what the BMW can.
  VehicleParams fast = p;
  fast.steer_rate_max = 2.0;
  const auto quick = ks_states(fast, 0.8, 0.0, 20);
  int infeasible = 0;
  for (std::size_t k = 0; k + 1 < quick.size(); ++k)
    infeasible += !ks_transition(quick[k], quick[k + 1], p, 0.1).feasible;
  EXPECT_GT(infeasible, 0);
  // A jump sideways of 5 cm in one step.
  KsSolutionState b = ok[1];
  b.x += 0.05 * std::sin(b.psi);
  b.y -= 0.05 * std::cos(b.psi);
  EXPECT_FALSE(ks_transition(ok[0], b, p, 0.1).feasible);
}

TEST(CommonRoadCheck, TheRunsVerdictIsTheCheckersOnItsOwnFile) {
  for (const std::string name : {"USA_US101-4_1_T-1", "ZAM_Tutorial-1_2_T-1"}) {
    SimConfig cfg;
    const Scenario s = load_scenario(shipped(name), cfg, {});
    ASSERT_EQ(cfg.vehicle.model, VehicleModel::ks);
    ASSERT_EQ(cfg.vehicle.commonroad_type, 2);
    const RunResult r = run_scenario(s, cfg);
    ASSERT_TRUE(r.metrics.official);
    const std::string xml = commonroad_solution_xml(s, r.rows, cfg.vehicle, "SM1");
    const SolutionVerdict v = check_solution(s, parse_commonroad_solution(xml, name));
    EXPECT_EQ(v.valid(), r.metrics.official_valid) << name;
    EXPECT_TRUE(v.check("start").passed) << name;
    EXPECT_EQ(v.feasible_pairs, v.pairs) << name;
    EXPECT_EQ(v.pairs + 1, static_cast<int>(std::floor(r.rows.back().t / 0.1 + 1e-9)) + 1);
    // The run ends on the time step that decides it.
    EXPECT_NEAR(std::remainder(r.rows.back().t, 0.1), 0.0, 1e-9) << name;
    if (r.metrics.goal_reached) EXPECT_EQ(v.goal_step * 0.1, r.metrics.goal_time);
  }
}

// A solution file around `states` (x y steer v psi time per state).
std::string solution_text(const std::string& id, const std::string& states) {
  return "<?xml version=\"1.0\"?>\n<CommonRoadSolution benchmark_id=\"" + id +
         "\">\n<ksTrajectory planningProblem=\"458\">\n" + states +
         "</ksTrajectory>\n</CommonRoadSolution>\n";
}

std::string state(int t, double x = 0.0) {
  return "<ksState><x>" + std::to_string(x) +
         "</x><y>0</y><steeringAngle>0</steeringAngle><velocity>1</velocity>"
         "<orientation>0</orientation><time>" +
         std::to_string(t) + "</time></ksState>\n";
}

TEST(CommonRoadCheck, BadSolutionsAreRefusedByNameAndPlace) {
  const std::string id = "KS2:SM1:USA_US101-4_1_T-1:2020a";
  auto refused = [](const std::string& text, const std::string& what) {
    testing::expect_input_error([&] { parse_commonroad_solution(text, "sol.xml"); }, what);
  };
  refused("not xml <", "sol.xml:1");
  refused(solution_text(id, state(0) + state(2)), "the state at time step 1 is missing");
  refused(solution_text(id, state(0) + state(1) + state(1)), "out of order");
  refused(solution_text("XY2:SM1:USA_US101-4_1_T-1:2020a", state(0)), "\"XY\"");
  refused(solution_text("ST2:SM1:USA_US101-4_1_T-1:2020a", state(0)), "only KS");
  refused(solution_text("KS7:SM1:USA_US101-4_1_T-1:2020a", state(0)), "vehicle type");
  refused(solution_text(id, "<ksState><x>1</x><y>0</y></ksState>"), "<steeringAngle>");
  // A solution for another scenario.
  const Scenario other = load_commonroad(shipped("ZAM_Tutorial-1_2_T-1"));
  const CommonRoadSolution s = parse_commonroad_solution(solution_text(id, state(0)), "sol.xml");
  testing::expect_input_error([&] { check_solution(other, s); }, "a solution for USA_US101");
}

TEST(CommonRoadCheck, TheStartIsTheInitialStateAtTheCentre) {
  const Scenario s = load_commonroad(shipped("USA_US101-4_1_T-1"));
  const VehicleParams p = commonroad_vehicle(2);
  KsSolutionState s0{0, s.ego.x, s.ego.y, 0.0, s.ego.vx, s.ego.psi};
  EXPECT_TRUE(check_states(s, {s0}, p).check("start").passed);
  // The rear axle where the centre belongs: 1.42 m off.
  KsSolutionState rear = s0;
  rear.x -= p.lr * std::cos(s.ego.psi);
  rear.y -= p.lr * std::sin(s.ego.psi);
  const CheckVerdict c = check_states(s, {rear}, p).check("start");
  EXPECT_FALSE(c.passed);
  EXPECT_EQ(c.first_failing_step, 0);
}

// A straight lanelet from x = 0 to 100, 4 m wide, a goal area over x in [56, 59], time step 0.1 s.
Scenario straight_road() {
  Scenario s;
  auto info = std::make_shared<CommonRoadInfo>();
  info->benchmark_id = "TEST_Straight-1_1_T-1";
  s.commonroad = info;
  s.source = "straight";
  Lanelet l;
  l.id = 1;
  l.left = {{0.0, 2.0}, {100.0, 2.0}};
  l.right = {{0.0, -2.0}, {100.0, -2.0}};
  l.center = {{0.0, 0.0}, {100.0, 0.0}};
  s.lanelets = {l};
  s.ego.x = 10.0;
  s.ego.vx = 50.0;
  GoalState g;
  g.t_start = 0.0;
  g.t_end = 10.0;
  g.areas = {{{56.0, -2.0}, {59.0, -2.0}, {59.0, 2.0}, {56.0, 2.0}}};
  s.goal = GoalRegion{{g}};
  return s;
}

// States along the x axis from x0, dx apart.
std::vector<KsSolutionState> along_x(double x0, double dx, int n) {
  std::vector<KsSolutionState> out;
  for (int k = 0; k < n; ++k) out.push_back({k, x0 + dx * k, 0.0, 0.0, dx / 0.1, 0.0});
  return out;
}

TEST(CommonRoadCheck, TheGoalCountsAtTheTimeStepsOnly) {
  const Scenario s = straight_road();
  const VehicleParams p = commonroad_vehicle(2);
  // 5 m a step: x = 55 and 60 straddle the goal area, which the car crosses between them.
  EXPECT_FALSE(check_states(s, along_x(10.0, 5.0, 12), p).check("goal_reached").passed);
  const SolutionVerdict v = check_states(s, along_x(10.0, 4.7, 12), p);  // x = 57.0 at step 10
  EXPECT_TRUE(v.check("goal_reached").passed);
  EXPECT_EQ(v.goal_step, 10);
}

TEST(CommonRoadCheck, LeavingTheLaneletNetworkFailsWhereItHappens) {
  const Scenario s = straight_road();
  const VehicleParams p = commonroad_vehicle(2);
  // 9 m steps from x = 16: the front is at 99.25 m at step 9, past the network's end (100 m)
  // at step 10.
  const CheckVerdict c = check_states(s, along_x(16.0, 9.0, 12), p).check("boundary_collision");
  EXPECT_FALSE(c.passed);
  EXPECT_EQ(c.first_failing_step, 10);
  EXPECT_TRUE(check_states(s, along_x(16.0, 9.0, 9), p).check("boundary_collision").passed);
}

TEST(CommonRoadCheck, TouchingAnObstacleIsACollision) {
  Scenario s = straight_road();
  const VehicleParams p = commonroad_vehicle(2);
  const double edge = 10.0 + 0.5 * p.length;  // the rectangle's front at the initial state
  Obstacle o;
  o.shape = Obstacle::Shape::polygon;
  o.points = {{edge, -1.0}, {edge + 2.0, -1.0}, {edge + 2.0, 1.0}, {edge, 1.0}};
  o.label = "static obstacle 7";
  s.world.obstacles = {o};
  const std::vector<KsSolutionState> still{{0, 10.0, 0.0, 0.0, 0.0, 0.0}};
  const CheckVerdict c = check_states(s, still, p).check("obstacle_collision");
  EXPECT_FALSE(c.passed);
  EXPECT_EQ(c.first_failing_step, 0);
  // 1 cm further away, and a traffic light where the obstacle was, are no collision.
  s.world.obstacles[0].points = {
      {edge + 0.01, -1.0}, {edge + 2.0, -1.0}, {edge + 2.0, 1.0}, {edge + 0.01, 1.0}};
  EXPECT_TRUE(check_states(s, still, p).check("obstacle_collision").passed);
  s.world.obstacles[0].points = o.points;
  s.world.obstacles[0].label = "traffic light 3 at lanelet 1";
  EXPECT_TRUE(check_states(s, still, p).check("obstacle_collision").passed);
}

}  // namespace
}  // namespace tentacles
