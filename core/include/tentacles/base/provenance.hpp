// What every result file records about how it was made (OMPL's self-describing logs).
#pragma once

#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>

namespace tentacles {

struct BuildInfo {
  std::string git_sha;     // HEAD of the source tree at run time, "+dirty" when modified
  std::string build_type;  // CMAKE_BUILD_TYPE
  std::string compiler;    // id and version
  std::string flags;       // CMAKE_CXX_FLAGS plus the build type's flags
  std::string cpu;         // model name from /proc/cpuinfo
};

BuildInfo build_info();

// {"git_sha", "build_type", "compiler", "flags", "cpu", "threads", "seed", "config"}.
nlohmann::json provenance(int threads, std::uint64_t seed, const nlohmann::json& config);

}  // namespace tentacles
