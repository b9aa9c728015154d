#include "tentacles/formats/track_csv.hpp"

#include "tentacles/base/csv.hpp"
#include "tentacles/base/error.hpp"

namespace tentacles {

Road read_track_csv(const std::filesystem::path& path) {
  Road road;
  road.closed = true;
  const std::vector<CsvRow> rows = read_numeric_csv(path, 4, 4);
  if (rows.size() > kMaxPolylinePoints)
    throw InputError(path.string() + ": " + std::to_string(rows.size()) + " points; at most " +
                     std::to_string(kMaxPolylinePoints) + " are read");
  for (const CsvRow& row : rows) {
    const Vec2 p(row.values[0], row.values[1]);
    if (!road.centerline.empty() && (p - road.centerline.back()).norm() < 1e-6)
      throw InputError(path.string() + ":" + std::to_string(row.line) +
                       ": point repeats the previous one");
    if (!(row.values[2] > 0) || !(row.values[3] > 0))
      throw InputError(path.string() + ":" + std::to_string(row.line) + ": track widths " +
                       show(row.values[2]) + ", " + show(row.values[3]) + " must be > 0");
    road.centerline.push_back(p);
    road.width_right.push_back(row.values[2]);
    road.width_left.push_back(row.values[3]);
  }
  if (road.centerline.size() < 3)
    throw InputError(path.string() + ": a track needs at least 3 points");
  // A closing point equal to the first is dropped: the loop closes by itself.
  if ((road.centerline.back() - road.centerline.front()).norm() < 1e-6) {
    road.centerline.pop_back();
    road.width_left.pop_back();
    road.width_right.pop_back();
  }
  return road;
}

}  // namespace tentacles
