#include "tentacles/base/provenance.hpp"

#include <array>
#include <cstdio>
#include <fstream>
#include <memory>

#include "tentacles/base/simd.hpp"

namespace tentacles {
namespace {

std::string run(const std::string& command) {
  std::unique_ptr<FILE, int (*)(FILE*)> pipe(popen(command.c_str(), "r"), pclose);
  if (!pipe) return {};
  std::string out;
  std::array<char, 256> buf{};
  while (fgets(buf.data(), buf.size(), pipe.get())) out += buf.data();
  while (!out.empty() && (out.back() == '\n' || out.back() == '\r')) out.pop_back();
  return out;
}

std::string cpu_model() {
  std::ifstream in("/proc/cpuinfo");
  std::string line;
  while (std::getline(in, line)) {
    if (line.rfind("model name", 0) == 0) {
      const auto colon = line.find(':');
      if (colon != std::string::npos) return line.substr(line.find_first_not_of(' ', colon + 1));
    }
  }
  return "unknown";
}

}  // namespace

BuildInfo build_info() {
  static const BuildInfo info = [] {
    BuildInfo b;
    const std::string dir = TENTACLES_SOURCE_DIR;
    b.git_sha = run("git -C '" + dir + "' rev-parse HEAD 2>/dev/null");
    if (b.git_sha.empty())
      b.git_sha = "unknown";
    else if (!run("git -C '" + dir +
                  "' status --porcelain --untracked-files=no -- . ':(exclude)results' 2>/dev/null")
                  .empty())
      b.git_sha += "+dirty";
    b.build_type = TENTACLES_BUILD_TYPE;
    b.compiler = TENTACLES_COMPILER;
    b.flags = TENTACLES_CXX_FLAGS;
    b.cpu = cpu_model();
    return b;
  }();
  return info;
}

nlohmann::json provenance(int threads, std::uint64_t seed, const nlohmann::json& config) {
  const BuildInfo b = build_info();
  return {{"git_sha", b.git_sha},   {"build_type", b.build_type},
          {"compiler", b.compiler}, {"flags", b.flags},
          {"cpu", b.cpu},           {"simd_level", to_string(simd_level())},
          {"threads", threads},     {"seed", seed},
          {"config", config}};
}

}  // namespace tentacles
