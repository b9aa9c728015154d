#include "commands.hpp"

namespace tentacles::cli {

void add_fan_param_options(CLI::App& cmd, FanParams& p) {
  cmd.add_option("--count", p.count, "tentacles per fan")->capture_default_str();
  cmd.add_option("--t0", p.t0, "length gain t0 [s]: L = t0*v - L0")->capture_default_str();
  cmd.add_option("--L0", p.L0, "length offset L0 [m]")->capture_default_str();
  cmd.add_option("--low-speed-length", p.low_speed_length, "length at v <= 1 m/s [m]")
      ->capture_default_str();
  cmd.add_option("--wheelbase", p.wheelbase, "[m]")->capture_default_str();
  cmd.add_option("--vehicle-width", p.vehicle_width, "[m]")->capture_default_str();
  cmd.add_option("--steer-max", p.steer_max, "steering limit [rad]")->capture_default_str();
  cmd.add_option("--lateral-accel-max", p.lateral_accel_max, "amax [m/s^2]: kmax = amax/v^2")
      ->capture_default_str();
  cmd.add_option("--comfort-decel-max", p.comfort_decel_max, "acmax [m/s^2]: Lc = v^2/acmax")
      ->capture_default_str();
  cmd.add_option("--collision-distance-min", p.collision_distance_min, "floor of Lc [m]")
      ->capture_default_str();
  cmd.add_option("--dc-factor", p.circular_dc_factor,
                 "circular and vh2008 classification radius, in vehicle widths")
      ->capture_default_str();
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
