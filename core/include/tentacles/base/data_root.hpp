// Where the third-party datasets live: the --data-root flag, else $TENTACLES_DATA_ROOT, else
// ../shared/datasets beside the source checkout, else ../shared/datasets from the current folder.
#pragma once

#include <filesystem>
#include <string>

namespace tentacles {

// Each root it returns is remembered for recorded_path().
std::filesystem::path data_root(const std::string& flag = "");

// A dataset file under the data root; InputError naming the root when it does not exist.
std::filesystem::path dataset_path(const std::string& relative, const std::string& flag = "");

// A path, or a message naming paths, as results record it: a path under a data root in use
// becomes "data:" and the rest, under the repository "repo:" and the rest; any other stays as it
// is. A results tree then reads the same from any checkout and any data folder.
std::string recorded_path(const std::string& path_or_text);

}  // namespace tentacles
