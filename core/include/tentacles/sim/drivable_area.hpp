// Where the car may drive: the road quads and lanelet polygons of a bounded world, with a bucket
// index so that a point tests only the few quads near it. The closed loop's road-edge check and
// the tests use this one class.
#pragma once

#include <cstddef>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include "tentacles/geometry/geometry.hpp"
#include "tentacles/sim/world.hpp"

namespace tentacles {

class DrivableArea {
 public:
  // The free area of `world` (road quads and lanes; none for an unbounded world). `source` names
  // the scenario in errors: a quad may span at most 1 km.
  explicit DrivableArea(const World& world, const std::string& source = "world");

  bool bounded() const { return bounded_; }
  bool contains(const Vec2& p) const;
  // Every corner of the polygon (a footprint) on the drivable area; true for an unbounded world.
  bool covers(const std::vector<Vec2>& polygon) const;

  static constexpr double kBucket = 10.0;  // [m] side of an index bucket

 private:
  using Bucket = std::pair<long, long>;
  static Bucket bucket_of(const Vec2& p);

  bool bounded_{false};
  std::vector<std::vector<Vec2>> quads_;
  std::vector<std::pair<Vec2, Vec2>> boxes_;  // lower and upper corner of each quad
  std::map<Bucket, std::vector<std::size_t>> buckets_;
};

}  // namespace tentacles
