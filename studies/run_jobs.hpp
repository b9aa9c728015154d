// The one place where the studies run simulations in bulk: every (scenario, configuration) job,
// in parallel over OpenMP threads, or across MPI ranks when the command runs with --mpi. Jobs
// with the same fan share its zone tables. Results come back in job order, identical however
// they were spread.
#pragma once

#include <vector>

#include "tentacles/sim/simulation.hpp"

namespace tentacles::studies {

struct Job {
  const Scenario* scenario;
  SimConfig config;
};

// Throws InputError naming the scenario when a job fails (on every rank under MPI).
std::vector<RunMetrics> run_jobs(const std::vector<Job>& jobs, int threads);

}  // namespace tentacles::studies
