// The default study (what `tentacles study` and scripts/study run): a recipe of steps, each
// writing one folder under the results root.
#pragma once

#include <filesystem>
#include <string>

#include "tentacles/planner/fan.hpp"

namespace tentacles::studies {

struct DefaultStudy {
  std::filesystem::path out{"results"};  // results root
  std::string data_root;                 // the datasets folder flag (else the default)
  FanParams fan;                         // the fans every step builds
  // Every closed-loop suite whole (the tracks × 4 obstacle seeds, all 200 roads) instead of the
  // default slices (one seed, 100 roads).
  bool full{false};
};

// Runs every step in order, printing each step's summary; the wall time of each step and of the
// whole goes to study.json at the results root.
void run_default_study(const DefaultStudy& study);

}  // namespace tentacles::studies
