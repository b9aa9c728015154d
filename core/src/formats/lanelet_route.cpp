#include "tentacles/formats/lanelet_route.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <queue>

namespace tentacles {

namespace {

constexpr double kTwoPi = 2.0 * std::numbers::pi;
constexpr double kStartSearchRadius = 5.0;  // [m] an initial state this close to a lanelet is on it
constexpr double kLaneChangeCost = 30.0;    // [m] route search: a lane change costs this much road
constexpr double kRouteBeyondGoal = 80.0;   // [m] reference continues past the goal lanelet

// The successor that turns least (the "straight on" choice where the route is free).
long straightest_successor(const LaneletNetwork& net, const Lanelet& l,
                           const std::set<long>& used) {
  long best = 0;
  double best_turn = INFINITY;
  const double h0 = heading_at(l.center, l.center.size() - 2);
  for (long s : l.successors) {
    if (used.count(s)) continue;
    const Lanelet& n = net.at(s);
    const double turn = std::abs(std::remainder(heading_at(n.center, 0) - h0, kTwoPi));
    if (turn < best_turn) {
      best_turn = turn;
      best = s;
    }
  }
  return best;
}

// Dijkstra over successor links (cost: the lanelet's length) and same-direction adjacent links
// (cost: kLaneChangeCost) from the start lanelets to any goal lanelet. Empty if none is reachable.
std::vector<long> search_route(const LaneletNetwork& net, const std::vector<long>& starts,
                               const std::set<long>& goals) {
  std::map<long, double> dist;
  std::map<long, long> prev;
  using Item = std::pair<double, long>;
  std::priority_queue<Item, std::vector<Item>, std::greater<>> open;
  for (long s : starts) {
    dist[s] = 0.0;
    open.push({0.0, s});
  }
  while (!open.empty()) {
    const auto [d, id] = open.top();
    open.pop();
    if (d > dist[id]) continue;
    if (goals.count(id)) {
      std::vector<long> route{id};
      while (prev.count(route.back())) route.push_back(prev[route.back()]);
      std::reverse(route.begin(), route.end());
      return route;
    }
    const Lanelet& l = net.at(id);
    std::vector<std::pair<long, double>> edges;
    for (long s : l.successors) edges.push_back({s, l.length()});
    if (l.adjacent_left && l.left_same_direction)
      edges.push_back({l.adjacent_left, kLaneChangeCost});
    if (l.adjacent_right && l.right_same_direction)
      edges.push_back({l.adjacent_right, kLaneChangeCost});
    for (const auto& [n, c] : edges) {
      if (!net.index.count(n)) continue;
      const double nd = d + c;
      if (!dist.count(n) || nd < dist[n]) {
        dist[n] = nd;
        prev[n] = id;
        open.push({nd, n});
      }
    }
  }
  return {};
}

bool adjacent(const Lanelet& a, long b) {
  return (a.adjacent_left == b && a.left_same_direction) ||
         (a.adjacent_right == b && a.right_same_direction);
}

// The reference along a route: centre lines in order; a lane change A → B blends from A's centre
// line into B's over A's length (a smooth-step weight), then goes on along B's successors.
std::vector<Vec2> route_reference(const LaneletNetwork& net, const std::vector<long>& route) {
  std::vector<Vec2> out;
  auto append = [&](const std::vector<Vec2>& pts) {
    for (const Vec2& p : pts)
      if (out.empty() || (p - out.back()).norm() > 1e-3) out.push_back(p);
  };
  for (std::size_t i = 0; i < route.size(); ++i) {
    const Lanelet& a = net.at(route[i]);
    std::size_t j = i;
    while (j + 1 < route.size() && adjacent(net.at(route[j]), route[j + 1])) ++j;
    if (j == i) {
      append(a.center);
      continue;
    }
    const Lanelet& b = net.at(route[j]);
    const std::size_t n = std::max<std::size_t>(
        20, static_cast<std::size_t>(std::max(a.length(), b.length()) / 2.0) + 2);
    const std::vector<Vec2> ca = resample(a.center, n), cb = resample(b.center, n);
    std::vector<Vec2> blend;
    for (std::size_t k = 0; k < n; ++k) {
      const double u = static_cast<double>(k) / static_cast<double>(n - 1);
      const double w = u * u * (3.0 - 2.0 * u);
      blend.push_back((1.0 - w) * ca[k] + w * cb[k]);
    }
    append(blend);
    i = j;
  }
  return out;
}

// The lanelets the ego starts on, best aligned first: those holding it and heading its way;
// failing that, those within kStartSearchRadius; failing that, the nearest one (with a note).
std::vector<long> start_lanelets(const LaneletNetwork& net, const Vec2& ego, double heading,
                                 std::vector<std::string>& notes) {
  std::vector<std::pair<double, long>> inside, near;  // heading mismatch, id
  double nearest_d = INFINITY;
  long nearest = net.lanelets.front().id;
  for (const Lanelet& l : net.lanelets) {
    const auto [d, h] = to_center(l, ego);
    if (d < nearest_d) {
      nearest_d = d;
      nearest = l.id;
    }
    const double mismatch = std::abs(std::remainder(h - heading, kTwoPi));
    if (mismatch >= 0.5 * std::numbers::pi) continue;
    if (point_in_polygon(l.polygon(), ego))
      inside.push_back({mismatch, l.id});
    else if (d <= kStartSearchRadius)
      near.push_back({mismatch, l.id});
  }
  std::vector<std::pair<double, long>>& starts = inside.empty() ? near : inside;
  if (starts.empty()) {
    starts.push_back({0.0, nearest});
    notes.push_back(
        "the initial state is on no lanelet heading its way; the route starts "
        "on the nearest lanelet, " +
        std::to_string(nearest));
  }
  std::sort(starts.begin(), starts.end());
  std::vector<long> ids;
  for (const auto& s : starts) ids.push_back(s.second);
  return ids;
}

// Lanelets whose centre line enters a goal area, or that hold an area's centroid.
std::set<long> lanelets_of_areas(const LaneletNetwork& net, const GoalRegion& goal) {
  std::set<long> out;
  for (const GoalState& g : goal.any_of)
    for (const auto& area : g.areas) {
      const Vec2 mid = centroid(area);
      for (const Lanelet& l : net.lanelets) {
        bool hit = false;
        for (const Vec2& c : l.center) hit = hit || point_in_polygon(area, c);
        if (hit || point_in_polygon(l.polygon(), mid)) out.insert(l.id);
      }
    }
  return out;
}

}  // namespace

std::vector<Vec2> resample(const std::vector<Vec2>& p, std::size_t n) {
  std::vector<double> s(p.size(), 0.0);
  for (std::size_t i = 1; i < p.size(); ++i) s[i] = s[i - 1] + (p[i] - p[i - 1]).norm();
  std::vector<Vec2> out;
  std::size_t j = 0;
  for (std::size_t k = 0; k < n; ++k) {
    const double target = s.back() * static_cast<double>(k) / static_cast<double>(n - 1);
    while (j + 2 < p.size() && s[j + 1] < target) ++j;
    const double seg = s[j + 1] - s[j];
    const double u = seg > 0 ? std::clamp((target - s[j]) / seg, 0.0, 1.0) : 0.0;
    out.push_back(p[j] + u * (p[j + 1] - p[j]));
  }
  return out;
}

Route plan_route(const LaneletNetwork& net, const Vec2& ego, double ego_heading, double ego_speed,
                 std::set<long> goal_lanelets, const GoalRegion& goal, double duration) {
  Route out;
  const std::vector<long> start_ids = start_lanelets(net, ego, ego_heading, out.notes);
  if (goal_lanelets.empty()) goal_lanelets = lanelets_of_areas(net, goal);
  std::vector<long>& route = out.lanelets;
  if (!goal_lanelets.empty()) {
    route = search_route(net, start_ids, goal_lanelets);
    if (route.empty())
      out.notes.push_back(
          "no route to the goal lanelets over successor and adjacent links: "
          "the reference goes straight on from the start");
  }
  if (route.empty()) route = {start_ids.front()};
  // Continue straight on beyond the goal (or from the start, for a goal in time only).
  std::set<long> used(route.begin(), route.end());
  const double want = goal_lanelets.empty()
                          ? std::max(ego_speed, 10.0) * duration + kRouteBeyondGoal
                          : kRouteBeyondGoal;
  double extra = 0.0;
  while (extra < want) {
    const long next = straightest_successor(net, net.at(route.back()), used);
    if (!next) break;
    route.push_back(next);
    used.insert(next);
    extra += net.at(next).length();
  }
  out.reference = route_reference(net, route);
  return out;
}

}  // namespace tentacles
