// The default study (what `tentacles study` and scripts/study run): a recipe of steps, each
// writing one folder under the results root.
#pragma once

#include <filesystem>
#include <string>

#include "tentacles/fan.hpp"

namespace tentacles::studies {

struct DefaultStudy {
  std::filesystem::path out{"results"};  // results root
  std::string data_root;                 // the datasets folder flag (else the default)
  FanParams fan;                         // the fans every step builds
};

// Runs every step in order, printing each step's summary.
void run_default_study(const DefaultStudy& study);

}  // namespace tentacles::studies
