#include "tentacles/base/csv.hpp"

#include <charconv>
#include <cmath>
#include <sstream>

#include "tentacles/base/error.hpp"
#include "tentacles/base/io.hpp"

namespace tentacles {
namespace {

std::string trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t\r");
  if (b == std::string::npos) return {};
  return s.substr(b, s.find_last_not_of(" \t\r") - b + 1);
}

bool parse_double(const std::string& text, double& out) {
  const std::string t = trim(text);
  if (t.empty()) return false;
  const char* first = t.data();
  if (*first == '+') ++first;
  const auto res = std::from_chars(first, t.data() + t.size(), out);
  return res.ec == std::errc() && res.ptr == t.data() + t.size();
}

}  // namespace

std::vector<CsvRow> read_numeric_csv(const std::filesystem::path& path, int min_cols, int max_cols,
                                     std::size_t max_rows) {
  const std::string text = read_file(path, std::size_t(1) << 28);
  std::istringstream in(text);
  std::vector<CsvRow> rows;
  std::string line;
  int number = 0;
  bool first_data_line = true;
  while (std::getline(in, line)) {
    ++number;
    const std::string t = trim(line);
    if (t.empty() || t[0] == '#') continue;
    std::vector<std::string> fields;
    std::stringstream ss(t);
    std::string field;
    while (std::getline(ss, field, ',')) fields.push_back(field);
    if (!t.empty() && t.back() == ',') fields.push_back("");
    std::vector<double> values;
    bool any_number = false;
    for (const auto& f : fields) {
      double v;
      if (parse_double(f, v)) any_number = true;
      values.push_back(v);
    }
    if (!any_number && first_data_line) {  // a header line: no field is a number
      first_data_line = false;
      continue;
    }
    first_data_line = false;
    const std::string where = path.string() + ":" + std::to_string(number);
    if (static_cast<int>(fields.size()) < min_cols || static_cast<int>(fields.size()) > max_cols)
      throw InputError(where + ": " + std::to_string(fields.size()) + " columns, expected " +
                       (min_cols == max_cols
                            ? std::to_string(min_cols)
                            : std::to_string(min_cols) + " to " + std::to_string(max_cols)) +
                       " in '" + printable(t) + "'");
    for (std::size_t c = 0; c < fields.size(); ++c) {
      double v;
      if (!parse_double(fields[c], v))
        throw InputError(where + ": column " + std::to_string(c + 1) + " = '" +
                         printable(trim(fields[c]), 40) + "' is not a number");
      values[c] = v;
      if (!std::isfinite(v))
        throw InputError(where + ": column " + std::to_string(c + 1) + " = " + show(v) +
                         " is not finite");
    }
    if (rows.size() >= max_rows)
      throw InputError(path.string() + ": more than " + std::to_string(max_rows) + " rows");
    rows.push_back({number, std::move(values)});
  }
  if (rows.empty()) throw InputError(path.string() + ": no data rows");
  return rows;
}

}  // namespace tentacles
