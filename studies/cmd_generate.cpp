// tentacles generate: seeded scenarios for the studies: obstacles on a real race track, or a
// random winding road with obstacles.
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>
#include <random>

#include "commands.hpp"
#include "scenario_gen.hpp"
#include "suites.hpp"
#include "tentacles/base/data_root.hpp"
#include "tentacles/base/error.hpp"
#include "tentacles/base/io.hpp"
#include "tentacles/formats/scenario_reader.hpp"
#include "tentacles/formats/scenario_writer.hpp"

namespace tentacles::cli {

namespace {

struct Options {
  std::string track, out, data_root;
  int obstacles{8}, count{0};
  std::uint64_t seed{1};
  double speed{10.0}, duration{0.0};
};

// generate --count N: N roads of a suite, each file named by the seed and its index and recording
// its generator arguments and drawn difficulty.
int write_suite(const Options& o) {
  if (o.count < 0 || o.count > 100000) fail_value("count", o.count, "must be in [1, 100000]");
  if (!o.track.empty()) throw InputError("--count writes a road suite; it takes no --track");
  if (o.out.empty()) throw InputError("--count needs --out, the folder to write the suite into");
  studies::write_road_suite(o.out, o.seed, o.count);
  std::cout << "generate: wrote " << o.count << " roads to " << o.out << "\n";
  return 0;
}

}  // namespace

Subcommand add_generate(CLI::App& app) {
  auto o = std::make_shared<Options>();
  CLI::App* cmd = app.add_subcommand(
      "generate", "Write a seeded scenario: obstacles on a race track, or a random road");
  cmd->add_option("--track", o->track,
                  "TUMFTM track CSV, relative to the data root (e.g. racetracks/tracks/Monza.csv)");
  cmd->add_option("--obstacles", o->obstacles, "number of obstacles")->capture_default_str();
  cmd->add_option("--seed", o->seed, "random seed")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  cmd->add_option("--speed", o->speed, "initial and target speed [m/s]")->capture_default_str();
  cmd->add_option("--duration", o->duration,
                  "[s]; default: a lap at half the speed, or the road at the speed plus 50 %");
  cmd->add_option("--count", o->count,
                  "write a road suite: this many roads, difficulty spread by --seed, into the "
                  "folder --out");
  cmd->add_option("--out", o->out, "output file (default: stdout); with --count, a folder");
  cmd->add_option("--data-root", o->data_root, "datasets folder");
  return {cmd, [o] {
            if (o->obstacles < 0 || o->obstacles > 10000)
              fail_value("obstacles", o->obstacles, "must be in [0, 10000]");
            require_range("speed", o->speed, 0.5, 30.0);
            require_non_negative("duration", o->duration);
            if (o->count != 0) return write_suite(*o);
            Scenario sc;
            std::string track_ref;
            if (!o->track.empty()) {
              const std::filesystem::path p = std::filesystem::exists(o->track)
                                                  ? std::filesystem::path(o->track)
                                                  : dataset_path(o->track, o->data_root);
              track_ref = o->track;
              sc = studies::track_scenario(p, std::filesystem::path(o->track).stem().string(),
                                           o->obstacles, o->seed, o->speed, o->duration);
            } else {
              sc = studies::random_road_scenario(o->seed, o->obstacles, o->speed, o->duration);
            }
            const nlohmann::json generator = {
                {"generator", o->track.empty() ? "random_road" : "track"},
                {"track", o->track},
                {"obstacles", o->obstacles},
                {"seed", o->seed},
                {"speed", o->speed},
                {"duration", o->duration}};
            const std::string text =
                studies::generated_scenario_json(sc, generator, track_ref).dump(1) + "\n";
            if (o->out.empty())
              std::cout << text;
            else
              write_file_atomic(o->out, text);
            return 0;
          }};
}

}  // namespace tentacles::cli
