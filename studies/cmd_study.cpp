// tentacles study: the default study that scripts/study runs on the shipped datasets.
#include <iostream>
#include <memory>

#include "commands.hpp"
#include "study_engine.hpp"
#include "study_fans.hpp"
#include "tentacles/io.hpp"

namespace tentacles::cli {

Subcommand add_study(CLI::App& app) {
  struct Options {
    std::string out{"results"};
    FanParams params;
  };
  auto o = std::make_shared<Options>();
  CLI::App* cmd = app.add_subcommand("study", "Run the default study, writing under --out");
  cmd->add_option("--out", o->out, "results folder")->capture_default_str();
  add_fan_param_options(*cmd, o->params);
  return {cmd, [o] {
            const std::string table =
                studies::run_fan_study(std::filesystem::path(o->out) / "fans", o->params);
            std::cout << "Fan quantities (clothoid and circular, delta0 = 0):\n" << table;
            const std::string engine =
                studies::run_engine_study(std::filesystem::path(o->out) / "engine", o->params);
            write_file_atomic(std::filesystem::path(o->out) / "engine" / "tables.md", engine);
            std::cout << "\n" << engine;
            return 0;
          }};
}

}  // namespace tentacles::cli
