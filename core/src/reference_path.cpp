#include "tentacles/reference_path.hpp"

#include <cmath>
#include <sstream>

#include "tentacles/csv.hpp"
#include "tentacles/error.hpp"

namespace tentacles {

ReferencePath ReferencePath::x_axis() {
  return {{{-1e4, 0.0}, {1e4, 0.0}}};
}

ReferencePath::Nearest ReferencePath::nearest(const Vec2& p) const {
  Nearest best{INFINITY, 0.0, points.front()};
  for (std::size_t i = 0; i + 1 < points.size(); ++i) {
    const Vec2 a = points[i], ab = points[i + 1] - a;
    const double len2 = ab.squaredNorm();
    if (len2 <= 0.0) continue;
    const double t = std::clamp((p - a).dot(ab) / len2, 0.0, 1.0);
    const Vec2 q = a + t * ab;
    const double d = (p - q).norm();
    if (d < best.distance) best = {d, std::atan2(ab.y(), ab.x()), q};
  }
  return best;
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
