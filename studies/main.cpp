// tentacles: the command line over the core library. Bad input exits with code 2 and one message.
#include <cstdio>
#include <iostream>
#include <vector>

#include "commands.hpp"
#include "mpi_runs.hpp"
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
  // Under --mpi every rank runs the command; rank 0 alone prints and writes.
  struct MpiSession {
    MpiSession(int* argc, char*** argv) {
      if (!cli::mpi_requested()) return;
      studies::mpi::start(argc, argv);
      if (!studies::mpi::is_root() && !std::freopen("/dev/null", "w", stdout)) std::fclose(stdout);
    }
    ~MpiSession() { studies::mpi::stop(); }
  };
  int code = 1;
  try {
    MpiSession session(&argc, &argv);
    try {
      for (const auto& c : commands)
        if (c.app->parsed()) code = c.run();
    } catch (const InputError& e) {
      if (studies::mpi::is_root()) std::cerr << "tentacles: error: " << e.what() << "\n";
      code = 2;
    } catch (const std::exception& e) {
      std::cerr << "tentacles: internal error"
                << (studies::mpi::active() ? " on rank " + std::to_string(studies::mpi::rank())
                                           : std::string())
                << ": " << e.what() << "\n";
      code = 1;
    }
  } catch (const InputError& e) {  // --mpi in a build without MPI
    std::cerr << "tentacles: error: " << e.what() << "\n";
    return 2;
  }
  return code;
}
