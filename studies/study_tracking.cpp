#include "study_tracking.hpp"

#include <cmath>
#include <cstdio>

#include "tentacles/agent/tracking.hpp"
#include "tentacles/base/io.hpp"
#include "tentacles/base/provenance.hpp"

namespace tentacles::studies {

std::string run_tracking_study(const std::filesystem::path& dir) {
  const VehicleParams vp;
  nlohmann::json rows = nlohmann::json::array();
  std::string md =
      "From 1 m beside the path, 20 s at constant speed: the largest error after 5 s, the error at "
      "20 s, and the "
      "largest steering angle used.\n\n| law | path | v [m/s] | max \\|e\\| after 5 s [m] | "
      "\\|e\\| at 20 s [m] | max \\|δ\\| [rad] |\n"
      "|---|---|---:|---:|---:|---:|\n";
  for (const SteeringLaw law : {SteeringLaw::ii, SteeringLaw::pure_pursuit})
    for (const bool circle : {false, true})
      for (const double v : {3.0, 6.0, 10.0, 15.0}) {
        ControllerParams c;
        c.law = law;
        const double kappa = circle ? 1.0 / 60.0 : 0.0;
        const TrackedPath path =
            TrackedPath::from_tentacle(saturated_clothoid(kappa, 0.0, 800.0, 1.0), Pose2{}, 0.25);
        VehicleState s;
        s.vx = v;
        s.y = -1.0;
        double late_max = 0, steer_max = 0, e = 0;
        for (int k = 0; k < 2000; ++k) {
          const double cmd = steering_command(c, vp, s, path);
          for (int i = 0; i < 10; ++i) s = step_vehicle(s, vp, cmd, v);
          e = path.project({s.x, s.y}).e;
          if (k >= 500) late_max = std::max(late_max, std::abs(e));
          steer_max = std::max(steer_max, std::abs(s.steer));
        }
        rows.push_back({{"law", to_string(law)},
                        {"path", circle ? "circle R 60 m" : "line"},
                        {"speed", v},
                        {"max_error_after_5s", late_max},
                        {"error_at_20s", std::abs(e)},
                        {"max_steer", steer_max}});
        char line[200];
        std::snprintf(line, sizeof line, "| %s | %s | %.0f | %.3f | %.4f | %.3f |\n",
                      to_string(law).c_str(), circle ? "circle R 60 m" : "line", v, late_max,
                      std::abs(e), steer_max);
        md += line;
      }
  const ControllerParams d;
  const nlohmann::json config = {{"K", d.K},
                                 {"lambda", d.lambda},
                                 {"preview_time", d.preview_time},
                                 {"lookahead_time", d.lookahead_time},
                                 {"lookahead_min", d.lookahead_min}};
  write_file_atomic(
      dir / "tracking.json",
      nlohmann::json{{"provenance", provenance(1, 0, config)}, {"rows", rows}}.dump(1) + "\n");
  return md;
}

}  // namespace tentacles::studies
