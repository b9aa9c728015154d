// Numeric CSV files (reference paths, race tracks): one header line and '#' comments allowed.
#pragma once

#include <filesystem>
#include <vector>

namespace tentacles {

struct CsvRow {
  int line;  // 1-based line number in the file
  std::vector<double> values;
};

// Every data row must have between min_cols and max_cols finite numbers; otherwise InputError
// naming file, line, column and value. The first non-comment line may be a header.
std::vector<CsvRow> read_numeric_csv(const std::filesystem::path& path, int min_cols, int max_cols,
                                     std::size_t max_rows = 2'000'000);

}  // namespace tentacles
