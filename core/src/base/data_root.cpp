#include "tentacles/base/data_root.hpp"

#include <cstdlib>

#include "tentacles/base/error.hpp"

namespace tentacles {

std::filesystem::path data_root(const std::string& flag) {
  if (!flag.empty()) return flag;
  if (const char* env = std::getenv("TENTACLES_DATA_ROOT"); env && *env) return env;
  const std::filesystem::path beside_source =
      std::filesystem::path(TENTACLES_SOURCE_DIR) / ".." / "shared" / "datasets";
  std::error_code ec;
  if (std::filesystem::is_directory(beside_source, ec)) return beside_source.lexically_normal();
  return std::filesystem::path("..") / "shared" / "datasets";
}

std::filesystem::path dataset_path(const std::string& relative, const std::string& flag) {
  const std::filesystem::path root = data_root(flag);
  const std::filesystem::path p = root / relative;
  std::error_code ec;
  if (!std::filesystem::exists(p, ec))
    throw InputError(p.string() + ": not found under the data root " + root.string() +
                     " (set --data-root or TENTACLES_DATA_ROOT; see README, Data)");
  return p;
}

}  // namespace tentacles
