#include "tentacles/agent/lane_prediction.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "tentacles/perception/lanelet.hpp"

namespace tentacles {

std::vector<Obstacle> LaneTrack::at(const Obstacle& now, double tau) const {
  std::vector<Obstacle> out;
  for (const Branch& b : branches) {
    const Pose2 from = b.line.pose_at(b.s);
    const Pose2 to = b.line.pose_at(b.s + speed * tau);
    const Vec2 normal(-std::sin(to.psi), std::cos(to.psi));
    const Vec2 centre = Vec2(to.x, to.y) + b.offset * normal;
    const double turn = std::remainder(to.psi - from.psi, 2.0 * std::numbers::pi);
    const double c = std::cos(turn), s = std::sin(turn);
    Obstacle o = now;
    for (Vec2& q : o.points) {  // a polygon turns about the centre
      const Vec2 r = q - now.center;
      q = centre + Vec2(c * r.x() - s * r.y(), s * r.x() + c * r.y());
    }
    o.center = centre;
    o.heading = now.heading + turn;
    out.push_back(std::move(o));
  }
  return out;
}

LanePredictor::LanePredictor(const std::vector<Lanelet>& lanelets) : lanelets_(lanelets) {
  for (const Lanelet& l : lanelets_) polygons_.push_back(l.polygon());
}

const Lanelet* LanePredictor::find(long id) const {
  for (const Lanelet& l : lanelets_)
    if (l.id == id) return &l;
  return nullptr;
}

// Depth first through the successors until `remaining` [m] is covered or a lanelet has none
// (the last segment then goes on straight, Polyline::pose_at).
void LanePredictor::extend(std::vector<Vec2> points, long id, double remaining, int depth,
                           std::vector<std::vector<Vec2>>& out) const {
  if (static_cast<int>(out.size()) >= kMaxBranches) return;
  const Lanelet* l = find(id);
  std::vector<long> next;
  if (l && remaining > 0.0 && depth < 16) {
    for (long n : l->successors)
      if (const Lanelet* s = find(n); s && s->center.size() >= 2) next.push_back(n);
  }
  if (next.empty()) {
    out.push_back(std::move(points));
    return;
  }
  for (long n : next) {
    const Lanelet& s = *find(n);
    std::vector<Vec2> p = points;
    for (const Vec2& q : s.center)
      if ((q - p.back()).norm() > 1e-6) p.push_back(q);
    extend(std::move(p), n, remaining - s.length(), depth + 1, out);
  }
}

LaneTrack LanePredictor::track(const Vec2& center, const Vec2& velocity, double reach) const {
  LaneTrack t;
  t.speed = velocity.norm();
  if (t.speed < kMinSpeed) return t;
  const double heading = std::atan2(velocity.y(), velocity.x());
  std::vector<std::pair<double, std::size_t>> starts;  // (heading mismatch, lanelet)
  for (std::size_t i = 0; i < lanelets_.size(); ++i) {
    if (lanelets_[i].center.size() < 2 || !point_in_polygon(polygons_[i], center)) continue;
    const double mismatch = std::abs(
        std::remainder(to_center(lanelets_[i], center).heading - heading, 2.0 * std::numbers::pi));
    if (mismatch < kHeadingMatch) starts.push_back({mismatch, i});
  }
  std::sort(starts.begin(), starts.end());
  std::vector<std::vector<Vec2>> lines;
  for (const auto& [mismatch, i] : starts) {
    if (mismatch > starts.front().first + kBranchSlack) break;
    const Lanelet& l = lanelets_[i];
    const double along = Polyline(l.center).project(center).s;
    extend(l.center, l.id, reach - (l.length() - along), 0, lines);
  }
  for (std::vector<Vec2>& line : lines) {
    LaneTrack::Branch b{Polyline(std::move(line))};
    const Polyline::Projection p = b.line.project(center);
    b.s = p.s;
    b.offset = p.offset;
    t.branches.push_back(std::move(b));
  }
  return t;
}

}  // namespace tentacles
