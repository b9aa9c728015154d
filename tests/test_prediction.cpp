// Prediction of moving obstacles: the constant-velocity model reads only the present and the past
// of a recording (no oracle); the "recorded" model reads its future, and the test can tell.
#include <gtest/gtest.h>

#include <cmath>

#include "tentacles/base/error.hpp"
#include "tentacles/formats/scenario_reader.hpp"
#include "tentacles/sim/simulation.hpp"
#include "test_support.hpp"

namespace tentacles {
namespace {

// A car crossing the road ahead along recorded waypoints; after t = 6 s the recording either
// goes on straight or turns back into the lane. The ego starts 5 m in, near enough that the
// crossing car's future matters to its fan before 6 s (the oracle test needs that).
std::string crossing(bool turns_back) {
  const std::string late = turns_back ? R"([8, 45, 2], [10, 45, -2], [14, 45, -2])"
                                      : R"([8, 45, 8], [10, 45, 12], [14, 45, 20])";
  return R"({"name": "crossing", "duration": 20,
    "road": {"centerline": [[0, 0], [150, 0]], "width_left": 4, "width_right": 4},
    "obstacles": [{"shape": "rectangle", "center": [45, -12], "length": 4, "width": 2,
                   "waypoints": [[0, 45, -12], [2, 45, -8], [4, 45, -4], [6, 45, 0], )" +
         late + R"(]}],
    "ego": {"x": 5, "speed": 6}, "target_speed": 6})";
}

RunResult run(const std::string& text, const std::string& model) {
  return testing::run_scenario_text(text, [&](SimConfig& c) {
    c.prediction.enabled = true;
    c.prediction.model = parse_enum<PredictionModel>(model, "model");
  });
}

// The last row index at or before time t that both runs share identically; -1 if they differ
// from the start.
int identical_until(const RunResult& a, const RunResult& b) {
  int last = -1;
  for (std::size_t k = 0; k < std::min(a.rows.size(), b.rows.size()); ++k) {
    const TrajectoryRow &p = a.rows[k], &q = b.rows[k];
    if (p.x != q.x || p.y != q.y || p.v != q.v || p.selected != q.selected) break;
    last = static_cast<int>(k);
  }
  return last;
}

TEST(Prediction, ConstantVelocityDecidesNothingFromTheFuture) {
  const RunResult a = run(crossing(false), "constant_velocity");
  const RunResult b = run(crossing(true), "constant_velocity");
  // The recordings agree up to t = 6 s (the waypoint there is shared; the next differs), so
  // every decision taken up to 6 s is the same.
  const int same = identical_until(a, b);
  ASSERT_GE(same, 0);
  EXPECT_GE(a.rows[static_cast<std::size_t>(same)].t, 6.0);
}

TEST(Prediction, TheRecordedModelReadsTheFutureAndTheTestSeesIt) {
  const RunResult a = run(crossing(false), "recorded");
  const RunResult b = run(crossing(true), "recorded");
  const int same = identical_until(a, b);
  EXPECT_LT(a.rows[static_cast<std::size_t>(std::max(same, 0))].t, 6.0);
}

TEST(Prediction, VelocityComesFromThePast) {
  Obstacle o;
  o.shape = Obstacle::Shape::circle;
  o.radius = 1;
  o.waypoints = {{0, 0, 0}, {1, 2, 0}, {2, 2, 4}};
  EXPECT_EQ(current_velocity(o, 0.0), Vec2(0, 0));  // no past yet
  const Vec2 v = current_velocity(o, 0.5);
  EXPECT_NEAR(v.x(), 2.0, 1e-9);
  EXPECT_NEAR(v.y(), 0.0, 1e-9);
  const Vec2 w = current_velocity(o, 1.05);  // half of the window on each segment
  EXPECT_NEAR(w.x(), 1.0, 1e-9);
  EXPECT_NEAR(w.y(), 2.0, 1e-9);
  Obstacle c;
  c.velocity = {3, -1};
  EXPECT_EQ(current_velocity(c, 7.0), Vec2(3, -1));
}

// Occupied cells of the grid whose centres lie in x ∈ [x0, x1] (vehicle frame).
int occupied_between(const OccupancyGrid& g, double x0, double x1) {
  int n = 0;
  for (int iy = 0; iy < g.spec.ny; ++iy)
    for (int ix = 0; ix < g.spec.nx; ++ix) {
      const double x = g.spec.origin_x + (ix + 0.5) * g.spec.resolution;
      if (x >= x0 && x <= x1 && g.at(ix, iy) == Cell::occupied) ++n;
    }
  return n;
}

TEST(Prediction, ConstantVelocityProjectsTrafficAheadNotBehind) {
  const GridSpec spec = GridSpec::ego_centred(200, 200, 0.5);
  PredictionParams p;
  p.enabled = true;
  p.model = PredictionModel::constant_velocity;
  World w;
  Obstacle o;
  o.radius = 1.0;
  o.velocity = {5.0, 0.0};
  o.center = {10.0, 0.0};  // ahead, driving away: predicted out to 10 + 5·3 = 25 m
  w.obstacles = {o};
  OccupancyGrid ahead(spec, Cell::free);
  add_predicted_obstacles(ahead, w, 0.0, Pose2{}, CellBox::all(spec), p);
  EXPECT_GT(occupied_between(ahead, 23.0, 26.0), 0);
  w.obstacles[0].center = {-12.0, 0.0};  // behind, closing in
  OccupancyGrid behind(spec, Cell::free);
  add_predicted_obstacles(behind, w, 0.0, Pose2{}, CellBox::all(spec), p);
  EXPECT_EQ(occupied_between(behind, -50.0, 50.0), 0);
}

// The "reach" gate draws a moving obstacle at t + τ only within the car's reach by then: a lead
// car pulling away is not drawn, one the car would catch is drawn where it would be caught.
TEST(Prediction, TheReachGateDrawsOnlyWhereTheCarCouldBe) {
  const GridSpec spec = GridSpec::ego_centred(400, 400, 0.25);
  PredictionParams p;
  p.enabled = true;
  p.model = PredictionModel::constant_velocity;
  p.gate = PredictionGate::reach;
  World w;
  Obstacle o;
  o.radius = 1.0;
  o.center = {20.0, 0.0};
  o.velocity = {10.0, 0.0};  // as fast as the car: never within its reach over 3 s
  w.obstacles = {o};
  const EgoReach reach{10.0, 0.0, 3.0};
  OccupancyGrid away(spec, Cell::free);
  add_predicted_obstacles(away, w, 0.0, Pose2{}, CellBox::all(spec), p, reach);
  EXPECT_EQ(occupied_between(away, -50.0, 50.0), 0);
  w.obstacles[0].velocity = {4.0,
                             0.0};  // within reach from τ = 16/6 s: drawn at τ = 3, 20 + 4·3 = 32 m
  OccupancyGrid caught(spec, Cell::free);
  add_predicted_obstacles(caught, w, 0.0, Pose2{}, CellBox::all(spec), p, reach);
  EXPECT_EQ(occupied_between(caught, 0.0, 28.0), 0);  // not at its present place
  EXPECT_GT(occupied_between(caught, 28.0, 33.0), 0);
  p.model = PredictionModel::recorded;
  EXPECT_THROW(validate(p), InputError);  // the gate needs the constant-velocity model
}

TEST(Prediction, AFasterCarBehindInTheLaneIsClosingIn) {
  World w;
  Obstacle o;
  o.radius = 1.0;
  o.center = {-15.0, 0.5};
  o.velocity = {12.0, 0.0};
  w.obstacles = {o};
  EXPECT_DOUBLE_EQ(closing_from_behind(w, 0.0, Pose2{}, 8.0, 30.0), 12.0);
  EXPECT_EQ(closing_from_behind(w, 0.0, Pose2{}, 13.0, 30.0), 0.0);  // slower than the car
  EXPECT_EQ(closing_from_behind(w, 0.0, Pose2{}, 8.0, 10.0), 0.0);   // beyond the range
  w.obstacles[0].center = {-15.0, 3.5};                              // the next lane
  EXPECT_EQ(closing_from_behind(w, 0.0, Pose2{}, 8.0, 30.0), 0.0);
}

}  // namespace
}  // namespace tentacles
