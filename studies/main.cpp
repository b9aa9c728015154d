// tentacles: the command line over the core library. Bad input exits with code 2 and one message.
#include <cstdio>
#include <iostream>
#include <vector>

#include "command_line.hpp"
#include "mpi_runs.hpp"
#include "tentacles/base/error.hpp"

int main(int argc, char** argv) {
  using namespace tentacles;
  cli::CommandLine cl;
  try {
    cl.app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = cl.app.exit(e);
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
      code = cl.run();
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
