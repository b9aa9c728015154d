#include "commands.hpp"
#include "field_flags.hpp"

namespace tentacles::cli {

void add_fan_param_options(CLI::App& cmd, FanParams& p) {
  add_field_flags(cmd, fan_fields(), p);
}

namespace {
bool g_mpi = false;
}

void add_mpi_flag(CLI::App& cmd) {
  cmd.add_flag("--mpi", g_mpi,
               "under mpirun: spread the scenario runs over the MPI ranks (rank 0 writes)");
}

bool mpi_requested() {
  return g_mpi;
}

}  // namespace tentacles::cli
