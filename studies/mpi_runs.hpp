// Distributed runs over MPI (Open MPI), for studies that outgrow one machine. Optional at build
// time (TENTACLES_HAVE_MPI); a command enables it with --mpi under mpirun. Every rank runs the
// same command: work is spread dynamically (a shared counter on rank 0, one-sided MPI), results
// are gathered on every rank in job order, and only rank 0 writes files and prints.
#pragma once

#include <cstddef>
#include <functional>
#include <string>
#include <vector>

#include "tentacles/sim/simulation.hpp"

namespace tentacles::studies::mpi {

bool available();  // built with MPI
// Initialises MPI (from the command line's --mpi); throws InputError in a build without MPI.
void start(int* argc, char*** argv);
void stop();  // finalises MPI if started
bool active();
void barrier();  // waits for every rank (no-op without MPI)
int rank();
int size();
inline bool is_root() {
  return !active() || rank() == 0;
}

// f(0), …, f(n − 1) across the ranks; every rank gets all n results in order. A job that throws
// makes every rank throw the same InputError, naming the rank.
std::vector<RunMetrics> run_distributed(std::size_t n,
                                        const std::function<RunMetrics(std::size_t)>& f);

// The byte form in which metrics travel between ranks (exact: doubles bit for bit).
std::string serialize(const RunMetrics& m);
RunMetrics deserialize(const std::string& bytes);

}  // namespace tentacles::studies::mpi
