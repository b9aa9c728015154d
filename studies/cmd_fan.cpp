// tentacles fan: one fan, as a table or as JSON.
#include <cstdio>
#include <iostream>
#include <memory>

#include "commands.hpp"
#include "tentacles/formats/json_io.hpp"

namespace tentacles::cli {

Subcommand add_fan(CLI::App& app) {
  struct Options {
    double speed{0.0}, steer{0.0}, step{0.25};
    std::string family{"clothoid"};
    bool json{false};
    FanParams params;
  };
  auto o = std::make_shared<Options>();
  CLI::App* cmd = app.add_subcommand("fan", "Draw one tentacle fan (paper §II-B)");
  cmd->add_option("--speed", o->speed, "vehicle speed v [m/s]")->required();
  cmd->add_option("--steer", o->steer, "current steering angle δ0 [rad]")->capture_default_str();
  cmd->add_option("--family", o->family, enum_help<Family>())->capture_default_str();
  cmd->add_option("--step", o->step, "sample spacing along each tentacle [m]")
      ->capture_default_str();
  cmd->add_flag("--json", o->json, "print one JSON object");
  add_fan_param_options(*cmd, o->params);

  return {cmd, [o] {
            const Fan fan = make_fan(parse_family(o->family), o->params, o->speed, o->steer);
            const nlohmann::json j = fan_json(fan, o->params, o->step);  // validates the step
            if (o->json) {
              std::cout << j.dump() << "\n";
              return 0;
            }
            std::printf("%s fan: v = %.3f m/s, steer = %.4f rad, L = %.3f m, Lc = %.3f m,\n",
                        to_string(fan.family).c_str(), fan.speed, fan.steer, fan.length,
                        fan.collision_distance);
            std::printf(
                "  kappa0 = %.5f 1/m, kappa_max = %.5f 1/m, kappa_limit = %.5f 1/m, dc = %.3f m\n",
                fan.kappa0, fan.kappa_max, fan.kappa_limit, fan.dc);
            std::printf("%5s %12s %12s %9s %10s %10s %10s\n", "index", "kappa0", "sharpness",
                        "length", "x_end", "y_end", "theta_end");
            for (const Tentacle& t : fan.tentacles) {
              const Pose end = t.path.eval(t.length);
              std::printf("%5d %12.6f %12.7f %9.3f %10.3f %10.3f %10.4f\n", t.index, t.kappa0,
                          t.sharpness, t.length, end.x, end.y, end.theta);
            }
            return 0;
          }};
}

}  // namespace tentacles::cli
