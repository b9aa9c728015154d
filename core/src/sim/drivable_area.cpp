#include "tentacles/sim/drivable_area.hpp"

#include <cmath>

#include "tentacles/base/error.hpp"

namespace tentacles {

DrivableArea::Bucket DrivableArea::bucket_of(const Vec2& p) {
  return {static_cast<long>(std::floor(p.x() / kBucket)),
          static_cast<long>(std::floor(p.y() / kBucket))};
}

DrivableArea::DrivableArea(const World& world, const std::string& source)
    : bounded_(world.bounded()), quads_(world.free_area()) {
  for (const auto& q : quads_) {
    Vec2 lo = q[0], hi = q[0];
    for (const Vec2& p : q) {
      lo = lo.cwiseMin(p);
      hi = hi.cwiseMax(p);
    }
    boxes_.emplace_back(lo, hi);
  }
  for (std::size_t i = 0; i < quads_.size(); ++i) {
    const Bucket lo = bucket_of(boxes_[i].first), hi = bucket_of(boxes_[i].second);
    if ((hi.first - lo.first + 1) * (hi.second - lo.second + 1) > 10000)
      throw InputError(source + ": a road or lane quad spans more than 1 km");
    for (long bx = lo.first; bx <= hi.first; ++bx)
      for (long by = lo.second; by <= hi.second; ++by) buckets_[{bx, by}].push_back(i);
  }
}

bool DrivableArea::contains(const Vec2& p) const {
  const auto it = buckets_.find(bucket_of(p));
  if (it == buckets_.end()) return false;
  for (const std::size_t i : it->second) {
    const auto& [lo, hi] = boxes_[i];
    if (p.x() >= lo.x() && p.y() >= lo.y() && p.x() <= hi.x() && p.y() <= hi.y() &&
        point_in_polygon(quads_[i], p))
      return true;
  }
  return false;
}

bool DrivableArea::covers(const std::vector<Vec2>& polygon) const {
  if (!bounded_) return true;
  for (const Vec2& p : polygon)
    if (!contains(p)) return false;
  return true;
}

}  // namespace tentacles
