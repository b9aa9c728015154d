// The driving agent (agent.hpp): it sees what the car observes and nothing else, and one step on a
// fixed grid is the planner's own cycle.
#include <random>

#include "tentacles/agent/agent.hpp"
#include "tentacles/sim/sensing.hpp"
#include "tentacles/sim/simulation.hpp"
#include "test_support.hpp"

using namespace tentacles;

namespace {

Obstacle rectangle(Vec2 centre, double length, double width, Vec2 velocity = {0, 0}) {
  Obstacle o;
  o.shape = Obstacle::Shape::rectangle;
  o.center = centre;
  o.length = length;
  o.width = width;
  o.velocity = velocity;
  return o;
}

// The car at 3 m/s on an open plane, a wall across its lane 6.5 m behind it; with `hidden`, a
// faster car 25 m behind, in the wall's shadow for the whole run. Read from the world, that car
// would lift the speed command (SpeedPolicyParams::rear_range).
Scenario shadowed(bool hidden) {
  Scenario sc;
  sc.name = "shadowed";
  sc.duration = 4.0;  // the hidden car, at 3.5 m/s, reaches the wall only after 5 s
  sc.reference.points = {{-50.0, 0.0}, {200.0, 0.0}};
  sc.ego.vx = 3.0;
  sc.target_speed = 3.0;
  sc.world.obstacles.push_back(rectangle({-6.5, 0.0}, 1.0, 6.0));
  if (hidden) sc.world.obstacles.push_back(rectangle({-25.0, 0.0}, 4.0, 1.8, {3.5, 0.0}));
  return sc;
}

bool same_rows(const RunResult& a, const RunResult& b) {
  if (a.rows.size() != b.rows.size()) return false;
  for (std::size_t i = 0; i < a.rows.size(); ++i) {
    const TrajectoryRow &p = a.rows[i], &q = b.rows[i];
    if (p.x != q.x || p.y != q.y || p.v != q.v || p.steer != q.steer || p.v_cmd != q.v_cmd ||
        p.selected != q.selected || p.reason != q.reason)
      return false;
  }
  return true;
}

}  // namespace

TEST(Agent, ALidarCannotSeeACarInAWallsShadowNorCanTheAgent) {
  SimConfig cfg;
  cfg.sensor.mode = SensorMode::lidar;
  // The sensor reports the wall and not the car behind it.
  Sensor sensor(shadowed(true).world, cfg.sensor, "shadowed");
  sensor.begin(shadowed(true).world, 0.0, Pose2{}, 1);
  ASSERT_EQ(sensor.seen().size(), 2u);
  EXPECT_EQ(sensor.seen()[0], 1);
  EXPECT_EQ(sensor.seen()[1], 0);
  // So the agent's decisions are those without the car, to the last bit.
  const RunResult with = simulate(shadowed(true), cfg), without = simulate(shadowed(false), cfg);
  EXPECT_TRUE(same_rows(with, without));
  // The control: the map sensor reports every object present, and the car closing in from
  // behind lifts the speed command.
  cfg.sensor.mode = SensorMode::map;
  const RunResult seen = simulate(shadowed(true), cfg), unseen = simulate(shadowed(false), cfg);
  EXPECT_FALSE(same_rows(seen, unseen));
  bool rear = false;
  for (const TrajectoryRow& r : seen.rows) rear |= r.reason == SpeedReason::rear;
  EXPECT_TRUE(rear);
}

TEST(Agent, OneStepOnAFixedGridIsThePlannersCycle) {
  // Under the paper's constant speed the agent's decision is the planner's, on seeded grids at
  // every engine; the command is the target speed or the fallback brake.
  const GridSpec spec = GridSpec::ego_centred(200, 200, 0.25);
  std::mt19937_64 rng(7);
  for (int trial = 0; trial < 24; ++trial) {
    OccupancyGrid g(spec, Cell::free);
    std::bernoulli_distribution blocked(0.01 + 0.002 * trial);
    for (Cell& c : g.cells) c = blocked(rng) ? Cell::occupied : Cell::free;
    const double speed = 1.0 + trial % 8, steer = 0.02 * (trial % 5) - 0.04;
    AgentParams p;
    p.engine.engine = static_cast<Engine>(trial % 3);
    p.speed.mode = SpeedMode::constant;
    Mission m;
    m.reference = ReferencePath::x_axis();
    m.target_speed = speed;
    Agent agent(p, m, spec);
    FixedGrid source(g);
    Observation obs;
    obs.ego.vx = speed;
    obs.ego.steer = steer;
    obs.grid = &source;
    const Command cmd = agent.step(obs);
    Planner planner(p.family, p.fan, p.planner, spec, p.engine);
    const Decision d = planner.plan(pack(g), speed, steer, ReferencePath::x_axis());
    const Decision& a = agent.record().decision;
    ASSERT_EQ(a.selected, d.selected) << trial;
    ASSERT_EQ(a.fallback, d.fallback) << trial;
    for (std::size_t k = 0; k < d.records.size(); ++k)
      ASSERT_EQ(a.records[k].combined, d.records[k].combined) << trial << " " << k;
    EXPECT_EQ(cmd.v_cmd, speed);
    EXPECT_EQ(cmd.speed_reason, d.fallback ? SpeedReason::fallback : SpeedReason::target);
    EXPECT_EQ(cmd.brake > 0.0, d.fallback);
  }
}

TEST(Agent, FixedGridRestoresWhatTheAgentDrewOn) {
  const GridSpec spec = GridSpec::ego_centred(64, 64, 0.25);
  OccupancyGrid g(spec, Cell::free);
  g.at(3, 5) = Cell::occupied;
  FixedGrid source(g);
  OccupancyGrid& first = source.sense({10, 10, 20, 20});
  EXPECT_EQ(source.filled().ix1, 63);  // the first call hands over every cell
  first.at(12, 12) = Cell::occupied;   // a prediction drawn
  OccupancyGrid& second = source.sense({0, 0, 5, 5});
  EXPECT_EQ(second.at(12, 12), Cell::free);
  EXPECT_EQ(second.at(3, 5), Cell::occupied);
  second.at(1, 1) = Cell::occupied;
  EXPECT_EQ(source.sense({30, 30, 40, 40}).at(1, 1), Cell::free);
  EXPECT_EQ(source.filled().ix0, 30);
}
