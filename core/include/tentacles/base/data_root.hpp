// Where the third-party datasets live: the --data-root flag, else $TENTACLES_DATA_ROOT, else
// ../shared/datasets beside the source checkout, else ../shared/datasets from the current folder.
#pragma once

#include <filesystem>
#include <string>

namespace tentacles {

std::filesystem::path data_root(const std::string& flag = "");

// A dataset file under the data root; InputError naming the root when it does not exist.
std::filesystem::path dataset_path(const std::string& relative, const std::string& flag = "");

}  // namespace tentacles
