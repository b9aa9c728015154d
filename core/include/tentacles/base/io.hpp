// File helpers: results are written atomically (a temporary file, then a rename), so a killed run
// never leaves a partial output file.
#pragma once

#include <filesystem>
#include <string>

namespace tentacles {

void write_file_atomic(const std::filesystem::path& path, const std::string& content);
// Reads a whole file; throws InputError naming the file when it is missing or unreadable.
std::string read_file(const std::filesystem::path& path, std::size_t max_bytes = std::size_t(1)
                                                                                 << 31);

}  // namespace tentacles
