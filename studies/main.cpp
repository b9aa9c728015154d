// tentacles: the command line over the core library. Bad input exits with code 2 and one message.
#include <iostream>
#include <vector>

#include "commands.hpp"
#include "tentacles/error.hpp"

int main(int argc, char** argv) {
  using namespace tentacles;
  CLI::App app{"tentacles: the clothoid-tentacle local planner and its benchmark harness"};
  app.require_subcommand(1);
  const std::vector<cli::Subcommand> commands = {
      cli::add_fan(app),     cli::add_plan(app), cli::add_simulate(app), cli::add_generate(app),
      cli::add_compare(app), cli::add_tune(app), cli::add_sweep(app),    cli::add_study(app)};
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? 0 : 2;
  }
  try {
    for (const auto& c : commands)
      if (c.app->parsed()) return c.run();
  } catch (const InputError& e) {
    std::cerr << "tentacles: error: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "tentacles: internal error: " << e.what() << "\n";
    return 1;
  }
  return 1;
}
