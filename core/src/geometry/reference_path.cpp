#include "tentacles/geometry/reference_path.hpp"

#include <cmath>
#include <sstream>

#include "tentacles/base/csv.hpp"
#include "tentacles/base/error.hpp"

namespace tentacles {

ReferencePath ReferencePath::x_axis() {
  return {{{-1e4, 0.0}, {1e4, 0.0}}};
}

ReferencePath::Nearest ReferencePath::nearest(const Vec2& p, HeadingMemo* memo) const {
  const SegmentHit h = nearest_on_segments(points, p, {0, points.size() - 1, false, false});
  if (!std::isfinite(h.distance2)) return {INFINITY, 0.0, points.front()};
  return {std::sqrt(h.distance2), segment_heading(h.segment, memo), h.point};
}

double ReferencePath::computed_heading(std::size_t i, HeadingMemo* memo) const {
  const Vec2 ab = points[i + 1] - points[i];
  const double heading = std::atan2(ab.y(), ab.x());
  if (memo) *memo = {i, heading};
  return heading;
}

void validate(const ReferencePath& ref, const std::string& where) {
  if (ref.points.size() < 2)
    throw InputError(where + ": has " + std::to_string(ref.points.size()) +
                     " point(s), needs at least 2");
  bool distinct = false;
  for (std::size_t i = 0; i < ref.points.size(); ++i) {
    require_finite(where + " point " + std::to_string(i) + " x", ref.points[i].x());
    require_finite(where + " point " + std::to_string(i) + " y", ref.points[i].y());
    if (i > 0 && ref.points[i] != ref.points[i - 1]) distinct = true;
  }
  if (!distinct) throw InputError(where + ": all points coincide, so it has no direction");
}

ReferencePath read_reference_csv(const std::filesystem::path& path) {
  ReferencePath ref;
  for (const CsvRow& row : read_numeric_csv(path, 2, 2))
    ref.points.push_back({row.values[0], row.values[1]});
  validate(ref, path.string());
  return ref;
}

}  // namespace tentacles
