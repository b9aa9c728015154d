#include "tentacles/agent/reference_offset.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

#include "tentacles/base/error.hpp"
#include "tentacles/geometry/geometry.hpp"
#include "tentacles/planner/classify.hpp"

namespace tentacles {

const FieldTable<OffsetParams>& offset_fields() {
  using P = OffsetParams;
  using R = Rule;
  static const FieldTable<P> t{
      "reference_offset",
      {field("mode", &P::mode, "", "move the reference around what blocks it"),
       field("max_offset", &P::max_offset, "m", "the largest offset, either side", R::positive()),
       field("offset_step", &P::offset_step, "m", "between the offsets tried",
             R::range(0.05, 10.0)),
       field("sample_step", &P::sample_step, "m", "along a corridor", R::range(0.05, 10.0)),
       field("closing_speed", &P::closing_speed, "m/s",
             "an obstacle slower than this along the reference blocks it"),
       field("horizon", &P::horizon, "s",
             "oncoming traffic blocks from where it will be this much later", R::non_negative())}};
  return t;
}

void validate(const OffsetParams& p) {
  check_fields(offset_fields(), p);
}

namespace {

// The reference's points every `step` from s0 to s1, with their heading's sine and cosine: the
// corridors of every offset tried are these points moved sideways.
struct CorridorPoint {
  double x, y, sin_psi, cos_psi;
};
std::vector<CorridorPoint> corridor_points(const Polyline& line, double s0, double s1,
                                           double step) {
  std::vector<CorridorPoint> out;
  for (double s = s0; s <= s1 + 1e-9; s += step) {
    const Pose2 q = line.pose_at(s);
    out.push_back({q.x, q.y, std::sin(q.psi), std::cos(q.psi)});
  }
  return out;
}

// The reference, moved by d, is free of blocked cells within dc. The point that blocked the last
// offset tried (`blocked`, updated) is tested first: what blocks one offset mostly blocks the
// next, and the answer does not depend on the order.
bool corridor_free(const BitGrid& g, const CellBox& region, const std::vector<CorridorPoint>& line,
                   double d, double dc, std::size_t& blocked) {
  auto free_at = [&](std::size_t i) {
    const CorridorPoint& q = line[i];
    return !disk_blocked(g, region, q.x - d * q.sin_psi, q.y + d * q.cos_psi, dc);
  };
  if (blocked < line.size() && !free_at(blocked)) return false;
  for (std::size_t i = 0; i < line.size(); ++i)
    if (i != blocked && !free_at(i)) {
      blocked = i;
      return false;
    }
  return true;
}

// The signed lateral place [m] (left positive) of the nearest obstacle that blocks the reference
// ahead, from `from` to `to` along it: observed, within dc of it, and slower than `closing`
// along it; NAN when none does.
double blocker(const std::vector<ObservedObject>& objects, const Pose2& pose, const Polyline& line,
               double from, double to, double dc, double closing, double horizon) {
  double best_s = INFINITY, side = NAN;
  for (const ObservedObject& o : objects) {
    const Obstacle& now = o.shape;
    const Polyline::Projection pr = line.project(pose.to_local(now.center));
    if (pr.s < from || pr.s >= best_s) continue;
    if (now.distance(pose.to_world(pr.point)) > dc) continue;
    const Vec2 heading(std::cos(pr.heading + pose.psi), std::sin(pr.heading + pose.psi));
    const double along = o.velocity.dot(heading);
    if (along >= closing) continue;
    // Oncoming traffic counts from further: where it will be `horizon` s from now.
    if (pr.s > to + std::max(0.0, -along) * horizon) continue;
    best_s = pr.s;
    side = pr.offset;
  }
  return side;
}

ReferencePath shifted(const ReferencePath& local, double d) {
  ReferencePath out;
  const std::size_t n = local.points.size();
  for (std::size_t i = 0; i < n; ++i) {
    const Vec2 a = local.points[i == 0 ? 0 : i - 1], b = local.points[i + 1 < n ? i + 1 : i];
    const Vec2 u = (b - a).normalized();
    out.points.push_back(local.points[i] + d * Vec2(-u.y(), u.x()));
  }
  return out;
}

}  // namespace

ReferencePath ReferenceOffset::apply(const ReferencePath& local, const BitGrid& grid,
                                     const CellBox& region,
                                     const std::vector<ObservedObject>& objects, const Pose2& pose,
                                     double dc, double look_ahead) {
  if (!avoid_) return local;
  const Polyline line(local.points);
  const double s_car = line.project({0.0, 0.0}).s;
  const double s0 = s_car + 3.0, s1 = std::min(line.length(), s_car + look_ahead);
  const double side = blocker(objects, pose, line, s_car, s1, dc, p_.closing_speed, p_.horizon);
  if (std::isnan(side) || s1 <= s0) {
    offset_ = 0.0;
    return local;
  }
  const CellBox in = region.clipped(grid.spec);
  const std::vector<CorridorPoint> corridor = corridor_points(line, s0, s1, p_.sample_step);
  std::size_t blocked = corridor.size();  // none yet
  auto fits = [&](double d) { return corridor_free(grid, in, corridor, d, dc, blocked); };
  if (offset_ == 0.0 || !fits(offset_)) {
    offset_ = 0.0;
    const double away = side > 0.0 ? -1.0 : 1.0;  // first the side away from the obstacle
    for (double d = p_.offset_step; d <= p_.max_offset + 1e-9 && offset_ == 0.0;
         d += p_.offset_step)
      for (const double sign : {away, -away})
        if (offset_ == 0.0 && fits(sign * d)) offset_ = sign * d;
  }
  return offset_ == 0.0 ? local : shifted(local, offset_);
}

}  // namespace tentacles
