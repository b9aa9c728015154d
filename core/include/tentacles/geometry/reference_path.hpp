// The reference trajectory: a polyline in the vehicle frame (default: the line y = 0).
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "tentacles/geometry/geometry.hpp"

namespace tentacles {

struct ReferencePath {
  std::vector<Vec2> points;

  // The x axis, long enough for any fan.
  static ReferencePath x_axis();

  struct Nearest {
    double distance;  // [m]
    double heading;   // [rad] heading of the segment holding the nearest point
    Vec2 point;
  };
  // The last segment's heading, kept by the caller across queries on one path: the tentacles of
  // a fan mostly meet the same segment, and its atan2 is then computed once.
  struct HeadingMemo {
    std::size_t segment{static_cast<std::size_t>(-1)};
    double heading{0.0};
  };
  // Polyline projection over every segment (nearest_on_segments); degenerate (zero-length)
  // segments are skipped, and validate() guarantees one remains.
  Nearest nearest(const Vec2& p, HeadingMemo* memo = nullptr) const;
  // The heading [rad] of segment i (from points[i] to points[i + 1]), through the memo. Inline:
  // the memo's hit, the common case in a fan, costs no call.
  double segment_heading(std::size_t i, HeadingMemo* memo = nullptr) const {
    if (memo && memo->segment == i) return memo->heading;
    return computed_heading(i, memo);
  }
  double computed_heading(std::size_t i, HeadingMemo* memo) const;  // its atan2, memoised
};

// At least 2 finite points, not all coinciding.
void validate(const ReferencePath& ref, const std::string& where = "reference");

// Lines "x,y"; one header line and '#' comments allowed. Errors name the file and line.
ReferencePath read_reference_csv(const std::filesystem::path& path);

}  // namespace tentacles
