#include "scenario_gen.hpp"

#include <algorithm>
#include <cmath>
#include <random>

#include "tentacles/base/error.hpp"
#include "tentacles/base/provenance.hpp"
#include "tentacles/formats/scenario_reader.hpp"
#include "tentacles/formats/scenario_writer.hpp"
#include "tentacles/formats/track_csv.hpp"

namespace tentacles::studies {

namespace {

// Obstacles at seeded arc positions (none in the first 60 m), offsets within the road less
// `margin` [m] on each side so that a car can pass, radii 0.5-1.2 m.
void place_obstacles(Scenario& sc, int count, std::uint64_t seed, double margin = 2.5) {
  const Road& road = sc.world.road;
  std::vector<double> s{0.0};
  for (std::size_t i = 1; i < road.centerline.size(); ++i)
    s.push_back(s.back() + (road.centerline[i] - road.centerline[i - 1]).norm());
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const double usable = s.back() - 60.0;
  if (usable <= 0)
    throw InputError("road of " + show(s.back()) + " m is too short for obstacles (needs > 60 m)");
  for (int k = 0; k < count; ++k) {
    // Evenly spread slots with a seeded jitter, so obstacles do not pile up.
    const double at = 60.0 + usable * (k + 0.2 + 0.6 * u(rng)) / count;
    std::size_t i = 0;
    while (i + 2 < s.size() && s[i + 1] < at) ++i;
    const Vec2 a = road.centerline[i], b = road.centerline[i + 1];
    const Vec2 dir = (b - a).normalized(), normal(-dir.y(), dir.x());
    const double t = (at - s[i]) / std::max(s[i + 1] - s[i], 1e-9);
    const double wl = road.width_left[i], wr = road.width_right[i];
    Obstacle o;
    o.radius = 0.5 + 0.7 * u(rng);
    const double lo = -(wr - margin), hi = wl - margin;
    const double off = hi > lo ? lo + (hi - lo) * u(rng) : 0.0;
    o.center = a + t * (b - a) + off * normal;
    sc.world.obstacles.push_back(o);
  }
}

// The generator of a suite's file `index`: drawn from the suite's seed and the index alone, so
// that a slice of a suite holds the same files as the whole.
std::mt19937_64 suite_rng(std::uint64_t seed, int index) {
  return std::mt19937_64(seed * 1000003ULL + static_cast<std::uint64_t>(index));
}

constexpr double kGateRoad = 5.25;  // [m] half-width of the gates' three-lane road

// `laps_at` [-]: the default duration drives the road at this fraction of the speed.
void finish(Scenario& sc, int start, double speed, double duration, double laps_at) {
  const Road& r = sc.world.road;
  sc.world.has_road = true;
  const Vec2 a = r.centerline[static_cast<std::size_t>(start)],
             b = r.centerline[static_cast<std::size_t>(start) + 1];
  sc.ego.x = a.x();
  sc.ego.y = a.y();
  sc.ego.psi = std::atan2(b.y() - a.y(), b.x() - a.x());
  sc.ego.vx = speed;
  sc.target_speed = speed;
  double length = 0;
  for (std::size_t i = 1; i < r.centerline.size(); ++i)
    length += (r.centerline[i] - r.centerline[i - 1]).norm();
  sc.duration = duration > 0 ? duration : std::ceil(length / (laps_at * speed));
  sc.reference.points = r.centerline;
  sc.reference_closed = r.closed;
}

// A 620 m road of the given half-width whose heading wanders by seeded steps of up to `turn`
// [rad] every 10 m.
Road wandering_road(std::mt19937_64& rng, double turn, double half_width) {
  Road road;
  std::uniform_real_distribution<double> step(-turn, turn);
  Vec2 p(-20, 0);
  double heading = 0.0;
  for (int i = 0; i < 63; ++i) {
    road.centerline.push_back(p);
    if (i > 2) heading = std::clamp(heading + step(rng), -0.8, 0.8);
    p += 10.0 * Vec2(std::cos(heading), std::sin(heading));
  }
  road.width_left.assign(road.centerline.size(), half_width);
  road.width_right.assign(road.centerline.size(), half_width);
  return road;
}

}  // namespace

Scenario random_road_scenario(std::uint64_t seed, int obstacles, double speed, double duration) {
  Scenario sc;
  std::mt19937_64 rng(seed);
  sc.world.road = wandering_road(rng, 0.12, 5.25);
  sc.name = "random_road_seed" + std::to_string(seed);
  sc.world.has_road = true;
  place_obstacles(sc, obstacles, seed);
  finish(sc, 2, speed, duration, 1.0 / 1.5);
  return sc;
}

RoadDifficulty road_difficulty(std::uint64_t seed, int index) {
  std::mt19937_64 rng = suite_rng(seed, index);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  RoadDifficulty d;
  d.turn = 0.03 + 0.17 * u(rng);
  d.half_width = 2.6 + (5.25 - 2.6) * u(rng);
  d.pass_margin = 1.6 + 1.4 * u(rng);
  d.obstacles = static_cast<int>(std::floor(17.0 * u(rng)));
  d.moving_share = u(rng) < 0.3 ? 0.25 + 0.5 * u(rng) : 0.0;
  d.speed = 4.0 + 11.0 * u(rng);
  d.seed = rng();
  return d;
}

nlohmann::json to_json(const RoadDifficulty& d) {
  return {{"turn", d.turn},
          {"half_width", d.half_width},
          {"pass_margin", d.pass_margin},
          {"obstacles", d.obstacles},
          {"moving_share", d.moving_share},
          {"speed", d.speed},
          {"seed", d.seed}};
}

Scenario suite_road_scenario(const RoadDifficulty& d, const std::string& name) {
  Scenario sc;
  std::mt19937_64 rng(d.seed);
  sc.world.road = wandering_road(rng, d.turn, d.half_width);
  sc.name = name;
  sc.world.has_road = true;
  // A narrow road leaves no room beside an obstacle for the usual margin: keep what fits.
  place_obstacles(sc, d.obstacles, d.seed, std::min(d.pass_margin, d.half_width - 0.6));
  // A share of them drive along the road, either way, at 1-4 m/s.
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (Obstacle& o : sc.world.obstacles) {
    if (u(rng) >= d.moving_share) continue;
    const Polyline::Projection near = Polyline{sc.world.road.centerline}.project(o.center);
    const double v = (1.0 + 3.0 * u(rng)) * (u(rng) < 0.5 ? -1.0 : 1.0);
    o.velocity = v * Vec2(std::cos(near.heading), std::sin(near.heading));
  }
  finish(sc, 2, d.speed, 0.0, 1.0 / 1.5);
  return sc;
}

GateDifficulty gate_difficulty(std::uint64_t seed, int index) {
  std::mt19937_64 rng = suite_rng(seed, index);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  GateDifficulty g;
  g.speed = 6.0 + 9.0 * u(rng);
  g.gap = kGateGaps[0] + (kGateGaps[1] - kGateGaps[0]) * u(rng);
  const double room = std::max(0.0, kGateRoad - 1.0 - 0.5 * g.gap);  // a block at least 1 m wide
  g.offset = std::min(1.0, room) * (2.0 * u(rng) - 1.0);
  g.at = 80.0 + 80.0 * u(rng);
  return g;
}

nlohmann::json to_json(const GateDifficulty& g) {
  return {{"speed", g.speed}, {"gap", g.gap}, {"offset", g.offset}, {"at", g.at}};
}

Scenario suite_gate_scenario(const GateDifficulty& g, const std::string& name) {
  Scenario sc;
  sc.name = name;
  sc.world.road.centerline = {{-20, 0}, {250, 0}};
  sc.world.road.width_left = {kGateRoad, kGateRoad};
  sc.world.road.width_right = {kGateRoad, kGateRoad};
  for (const double side : {1.0, -1.0}) {  // each block from the gap's edge to the road's
    const double inner = g.offset + side * 0.5 * g.gap, outer = side * kGateRoad;
    Obstacle o;
    o.shape = Obstacle::Shape::rectangle;
    o.center = {g.at, 0.5 * (inner + outer)};
    o.length = 2.0;
    o.width = std::abs(outer - inner);
    sc.world.obstacles.push_back(o);
  }
  finish(sc, 0, g.speed, 0.0, 1.0 / 1.5);
  return sc;
}

Scenario track_scenario(const std::filesystem::path& csv, const std::string& name, int obstacles,
                        std::uint64_t seed, double speed, double duration) {
  Scenario sc;
  sc.world.road = read_track_csv(csv);
  sc.world.has_road = true;
  sc.name = name + "_" + std::to_string(obstacles) + "obs_seed" + std::to_string(seed);
  place_obstacles(sc, obstacles, seed);
  // A lap may take twice as long as at the target: bends and obstacles slow an adaptive car.
  finish(sc, 0, speed, duration, 0.5);
  return sc;
}

nlohmann::json generated_scenario_json(const Scenario& s, const nlohmann::json& generator,
                                       const std::string& track_ref) {
  nlohmann::json j = scenario_json(s, track_ref);
  j["provenance"] = provenance(1, generator.at("seed").get<std::uint64_t>(), generator);
  return j;
}

}  // namespace tentacles::studies
