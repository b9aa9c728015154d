#include "tentacles/formats/commonroad_costs.hpp"

#include <cmath>
#include <numbers>

#include "tentacles/formats/commonroad.hpp"
#include "tentacles/formats/lanelet_route.hpp"
#include "tentacles/sim/collision.hpp"

namespace tentacles {

namespace {

constexpr double kTwoPi = 2.0 * std::numbers::pi;

// Composite Simpson's rule on equally spaced samples; a leftover last interval by the trapezoid.
double simpson(const std::vector<double>& f, double h) {
  const std::size_t n = f.size();
  if (n < 2) return 0.0;
  const std::size_t m = (n - 1) % 2 == 0 ? n : n - 1;  // samples covered by Simpson
  double s = 0.0;
  for (std::size_t i = 0; i + 2 < m; i += 2) s += h / 3.0 * (f[i] + 4.0 * f[i + 1] + f[i + 2]);
  if (m != n) s += 0.5 * h * (f[n - 2] + f[n - 1]);
  return s;
}

std::vector<double> diff(const std::vector<double>& v, double dt) {
  std::vector<double> d;
  for (std::size_t i = 1; i < v.size(); ++i) d.push_back((v[i] - v[i - 1]) / dt);
  return d;
}

std::vector<double> squared(std::vector<double> v) {
  for (double& x : v) x *= x;
  return v;
}

// Distance to the lane centre and the heading error: of the lanelet holding the CoG that runs
// closest to the ego's heading, else (off every lanelet) of the nearest centre line.
CentreDistance lane_centre(const std::vector<Lanelet>& lanelets,
                           const std::vector<std::vector<Vec2>>& polygons, const TrajectoryRow& r) {
  double best = INFINITY;
  CentreDistance out{INFINITY, r.psi};
  for (std::size_t i = 0; i < lanelets.size(); ++i) {
    if (!point_in_polygon(polygons[i], {r.x, r.y})) continue;
    const CentreDistance c = to_center(lanelets[i], {r.x, r.y});
    const double mismatch = std::abs(std::remainder(c.heading - r.psi, kTwoPi));
    if (mismatch + c.distance < best) {
      best = mismatch + c.distance;
      out = c;
    }
  }
  if (!std::isfinite(out.distance))
    for (const Lanelet& l : lanelets) {
      const CentreDistance c = to_center(l, {r.x, r.y});
      if (c.distance < out.distance) out = c;
    }
  return out;
}

// exp(−0.2 d) of the distance to the nearest recorded obstacle (traffic-light walls are not
// obstacles here); 0 with none.
double obstacle_term(const Scenario& s, const TrajectoryRow& r, const VehicleParams& vp) {
  const std::vector<Vec2> fp = footprint(vp, {r.x, r.y, r.psi});
  double d = INFINITY;
  for (const Obstacle& o : s.world.obstacles) {
    if (o.label.rfind("traffic light", 0) == 0 || !o.present_at(r.t)) continue;
    d = std::min(d, footprint_distance(fp, o.at(r.t)));
  }
  return std::isfinite(d) ? std::exp(-0.2 * d) : 0.0;
}

}  // namespace

std::vector<TrajectoryRow> at_time_steps(const std::vector<TrajectoryRow>& rows, double dt) {
  std::vector<TrajectoryRow> out;
  if (rows.empty()) return out;
  std::size_t j = 0;
  for (int k = 0;; ++k) {
    const double t = k * dt;
    if (t > rows.back().t + 1e-9) break;
    while (j + 1 < rows.size() && rows[j + 1].t <= t + 1e-9) ++j;
    out.push_back(rows[j]);
  }
  return out;
}

Costs commonroad_costs(const Scenario& s, const std::vector<TrajectoryRow>& rows,
                       const VehicleParams& vp) {
  const CommonRoadInfo& info = *s.commonroad;
  const double dt = info.dt;
  const std::vector<TrajectoryRow> st = at_time_steps(rows, dt);
  std::vector<std::vector<Vec2>> polygons;  // of the lanelets, once for every time step
  for (const Lanelet& l : s.lanelets) polygons.push_back(l.polygon());
  std::vector<double> speed, steer, lc, orient, vel_off, near_obst;
  for (const TrajectoryRow& r : st) {
    speed.push_back(r.v / std::cos(r.beta));
    steer.push_back(r.steer);
    const CentreDistance c = lane_centre(s.lanelets, polygons, r);
    lc.push_back(c.distance);
    orient.push_back(std::remainder(r.psi - c.heading, kTwoPi));
    vel_off.push_back(std::isnan(info.goal_speed) ? 0.0 : info.goal_speed - speed.back());
    near_obst.push_back(obstacle_term(s, r, vp));
  }
  const double T = st.empty() ? 0.0 : st.back().t - st.front().t;
  const std::vector<double> acc = diff(speed, dt);
  const double A = simpson(squared(acc), dt);
  const double J = simpson(squared(diff(acc, dt)), dt);
  const double SA = simpson(squared(steer), dt);
  const double SR = simpson(squared(diff(steer, dt)), dt);
  const double D = simpson(near_obst, dt);
  const double LC = simpson(squared(lc), dt);
  const double V = simpson(squared(vel_off), dt);
  const double O = simpson(squared(orient), dt);
  return {{"JB1", T},
          {"SA1", 0.1 * SA + 0.1 * SR + 1e5 * D},
          {"SM1", 50 * A + 50 * SA + 50 * SR + 1 * LC + 20 * V + 50 * O},
          {"WX1", 10 * T + 1 * V + 0.1 * A + 0.1 * J + 0.1 * D + 10 * LC},
          {"T", T},
          {"A", A},
          {"J", J},
          {"SA", SA},
          {"SR", SR},
          {"D", D},
          {"LC", LC},
          {"V", V},
          {"O", O}};
}

}  // namespace tentacles
