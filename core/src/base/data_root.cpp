#include "tentacles/base/data_root.hpp"

#include <algorithm>
#include <cstdlib>
#include <mutex>
#include <set>
#include <vector>

#include "tentacles/base/error.hpp"

namespace tentacles {

namespace {

// The data roots resolved so far, as written and as the filesystem resolves them.
struct Roots {
  std::mutex mutex;
  std::set<std::string> seen;
};
Roots& roots() {
  static Roots r;
  return r;
}

// The forms a root's files may be named by: absolute and normal, and with links resolved.
std::vector<std::string> forms(const std::filesystem::path& p) {
  std::error_code ec;
  std::vector<std::string> out{std::filesystem::absolute(p, ec).lexically_normal().string()};
  const std::filesystem::path canonical = std::filesystem::weakly_canonical(p, ec);
  if (!ec) out.push_back(canonical.string());
  for (std::string& s : out)
    while (s.size() > 1 && s.back() == '/') s.pop_back();
  return out;
}

std::filesystem::path remembered(std::filesystem::path root) {
  Roots& r = roots();
  const std::lock_guard<std::mutex> lock(r.mutex);
  for (std::string& f : forms(root)) r.seen.insert(std::move(f));
  return root;
}

// Replaces every `prefix/` in text by `tag`.
void replace_prefix(std::string& text, const std::string& prefix, const std::string& tag) {
  if (prefix.size() < 2) return;
  const std::string from = prefix + "/";
  for (std::size_t at = text.find(from); at != std::string::npos; at = text.find(from, at)) {
    text.replace(at, from.size(), tag);
    at += tag.size();
  }
}

}  // namespace

std::filesystem::path data_root(const std::string& flag) {
  if (!flag.empty()) return remembered(flag);
  if (const char* env = std::getenv("TENTACLES_DATA_ROOT"); env && *env) return remembered(env);
  const std::filesystem::path beside_source =
      std::filesystem::path(TENTACLES_SOURCE_DIR) / ".." / "shared" / "datasets";
  std::error_code ec;
  if (std::filesystem::is_directory(beside_source, ec))
    return remembered(beside_source.lexically_normal());
  return remembered(std::filesystem::path("..") / "shared" / "datasets");
}

std::string recorded_path(const std::string& path_or_text) {
  data_root();  // the default root is always known
  std::vector<std::string> data;
  {
    Roots& r = roots();
    const std::lock_guard<std::mutex> lock(r.mutex);
    data.assign(r.seen.begin(), r.seen.end());
  }
  // The longest first: a root inside another is matched before it.
  std::sort(data.begin(), data.end(),
            [](const std::string& a, const std::string& b) { return a.size() > b.size(); });
  std::string out = path_or_text;
  for (const std::string& d : data) replace_prefix(out, d, "data:");
  for (const std::string& r : forms(TENTACLES_SOURCE_DIR)) replace_prefix(out, r, "repo:");
  return out;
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
