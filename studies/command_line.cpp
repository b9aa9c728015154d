#include "command_line.hpp"

#include "tentacles/base/error.hpp"
#include "tentacles/base/provenance.hpp"

namespace tentacles::cli {

CommandLine::CommandLine()
    : app("tentacles: the clothoid-tentacle local planner and its benchmark harness") {
  app.require_subcommand(1);
  // The version and the commit this binary's results record (provenance.hpp).
  app.set_version_flag("--version", [] {
    return std::string("tentacles ") + TENTACLES_VERSION + " (git " + build_info().git_sha + ")";
  });
  commands = {add_fan(app),        add_plan(app),    add_simulate(app),
              add_generate(app),   add_compare(app), add_tune(app),
              add_sweep(app),      add_study(app),   add_check_solution(app),
              add_ground_eval(app)};
}

int CommandLine::run() const {
  int code = 1;
  for (const auto& c : commands)
    if (c.app->parsed()) code = c.run();
  return code;
}

int run_command(const std::vector<std::string>& args) {
  CommandLine cl;
  std::vector<std::string> reversed(args.rbegin(), args.rend());  // CLI11 consumes from the back
  try {
    cl.app.parse(reversed);
  } catch (const CLI::ParseError& e) {
    if (e.get_exit_code() == 0) return cl.app.exit(e);  // --help
    throw InputError(e.what());
  }
  return cl.run();
}

}  // namespace tentacles::cli
