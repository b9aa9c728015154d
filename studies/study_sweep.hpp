// Grid sweeps of the objective over one or two parameters (a0, a1, a2, dc, Lc, or speed: the
// scenarios' target and initial speed [m/s]).
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "tentacles/formats/scenario_reader.hpp"
#include "tentacles/sim/simulation.hpp"

namespace tentacles::studies {

struct SweepAxis {
  std::string name;
  double lo, hi;
  int n;
  double at(int i) const { return n == 1 ? lo : lo + (hi - lo) * i / (n - 1); }
};

// "LO:HI:N"; throws InputError naming the flag.
SweepAxis parse_axis(const std::string& name, const std::string& range, const std::string& flag);

// Writes DIR/sweep.csv and DIR/sweep.json (and, with plots, DIR/sweep.png); returns a summary line.
std::string run_sweep(const std::vector<SweepAxis>& axes,
                      const std::vector<std::filesystem::path>& scenarios, const SimConfig& base,
                      const ScenarioLoad& data_root, int jobs, const std::filesystem::path& dir,
                      bool plots);

}  // namespace tentacles::studies
