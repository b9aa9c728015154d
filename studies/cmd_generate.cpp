// tentacles generate: seeded scenarios for the studies: obstacles on a real race track, or a
// random winding road with obstacles.
#include <cmath>
#include <iostream>
#include <memory>
#include <random>

#include "commands.hpp"
#include "tentacles/data_root.hpp"
#include "tentacles/error.hpp"
#include "tentacles/io.hpp"
#include "tentacles/scenario_io.hpp"

namespace tentacles::cli {

namespace {

// Obstacles at seeded arc positions (none in the first 60 m), offsets within the road less a
// 2.5 m margin on each side so that a car can pass, radii 0.5-1.2 m.
void place_obstacles(Scenario& sc, int count, std::uint64_t seed) {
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
    const double lo = -(wr - 2.5), hi = wl - 2.5;
    const double off = hi > lo ? lo + (hi - lo) * u(rng) : 0.0;
    o.center = a + t * (b - a) + off * normal;
    sc.world.obstacles.push_back(o);
  }
}

}  // namespace

Subcommand add_generate(CLI::App& app) {
  struct Options {
    std::string track, out, data_root;
    int obstacles{8};
    std::uint64_t seed{1};
    double speed{10.0}, duration{0.0};
  };
  auto o = std::make_shared<Options>();
  CLI::App* cmd = app.add_subcommand(
      "generate", "Write a seeded scenario: obstacles on a race track, or a random road");
  cmd->add_option("--track", o->track,
                  "TUMFTM track CSV, relative to the data root (e.g. racetracks/tracks/Monza.csv)");
  cmd->add_option("--obstacles", o->obstacles, "number of obstacles")->capture_default_str();
  cmd->add_option("--seed", o->seed, "random seed")->capture_default_str();
  cmd->add_option("--speed", o->speed, "initial and target speed [m/s]")->capture_default_str();
  cmd->add_option("--duration", o->duration,
                  "[s]; default: a lap or the road at the speed, plus 50 %");
  cmd->add_option("--out", o->out, "output file (default: stdout)");
  cmd->add_option("--data-root", o->data_root, "datasets folder");
  return {cmd, [o] {
            if (o->obstacles < 0 || o->obstacles > 10000)
              fail_value("obstacles", o->obstacles, "must be in [0, 10000]");
            require_range("speed", o->speed, 0.5, 30.0);
            require_non_negative("duration", o->duration);
            Scenario sc;
            std::string track_ref;
            if (!o->track.empty()) {
              const std::filesystem::path p = std::filesystem::exists(o->track)
                                                  ? std::filesystem::path(o->track)
                                                  : dataset_path(o->track, o->data_root);
              sc.world.road = read_track_csv(p);
              track_ref = o->track;
              sc.name = std::filesystem::path(o->track).stem().string() + "_" +
                        std::to_string(o->obstacles) + "obs_seed" + std::to_string(o->seed);
            } else {
              // A random winding road: 600 m of segments with seeded heading changes.
              std::mt19937_64 rng(o->seed);
              std::uniform_real_distribution<double> turn(-0.12, 0.12);
              Vec2 p(-20, 0);
              double heading = 0.0;
              for (int i = 0; i < 63; ++i) {
                sc.world.road.centerline.push_back(p);
                if (i > 2) heading = std::clamp(heading + turn(rng), -0.8, 0.8);
                p += 10.0 * Vec2(std::cos(heading), std::sin(heading));
              }
              const std::size_t n = sc.world.road.centerline.size();
              sc.world.road.width_left.assign(n, 5.25);
              sc.world.road.width_right.assign(n, 5.25);
              sc.name = "random_road_seed" + std::to_string(o->seed);
            }
            sc.world.has_road = true;
            place_obstacles(sc, o->obstacles, o->seed);
            const Road& r = sc.world.road;
            // Start a little way along the centerline, heading along it.
            const Vec2 a = r.centerline[track_ref.empty() ? 2 : 0],
                       b = r.centerline[track_ref.empty() ? 3 : 1];
            sc.ego.x = a.x();
            sc.ego.y = a.y();
            sc.ego.psi = std::atan2(b.y() - a.y(), b.x() - a.x());
            sc.ego.vx = o->speed;
            sc.target_speed = o->speed;
            double length = 0;
            for (std::size_t i = 1; i < r.centerline.size(); ++i)
              length += (r.centerline[i] - r.centerline[i - 1]).norm();
            sc.duration = o->duration > 0 ? o->duration : std::ceil(1.5 * length / o->speed);
            const std::string text = scenario_json(sc, track_ref).dump(1) + "\n";
            if (o->out.empty())
              std::cout << text;
            else
              write_file_atomic(o->out, text);
            return 0;
          }};
}

}  // namespace tentacles::cli
