#include "tentacles/simulation.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <map>
#include <numbers>

#include "tentacles/commonroad.hpp"
#include "tentacles/error.hpp"

namespace tentacles {

void validate(const SimConfig& c) {
  validate(c.fan);
  validate(c.planner);
  validate(c.vehicle);
  validate(c.controller);
  validate(c.sensor.lidar);
  if (c.sensor.mode != "map" && c.sensor.mode != "lidar")
    throw InputError("sensor mode = '" + c.sensor.mode + "' is not one of map, lidar");
  if (c.sensor.grid_size < 16 || c.sensor.grid_size > 4096)
    fail_value("sensor grid_size", c.sensor.grid_size, "must be in [16, 4096]");
  require_positive("sensor resolution", c.sensor.resolution);
  require_positive("plan_period", c.plan_period);
  require_positive("predict_horizon", c.predict_horizon);
  require_positive("predict_step", c.predict_step);
  if (c.controller.period < c.vehicle.step)
    fail_value("controller period", c.controller.period,
               "must be >= the vehicle step " + show(c.vehicle.step));
}

std::vector<Vec2> footprint(const VehicleParams& v, const Pose2& pose) {
  const double overhang = 0.5 * (v.length - v.wheelbase());
  const double front = v.lf + overhang, rear = v.lr + overhang, hw = 0.5 * v.width;
  return {pose.to_world({front, hw}), pose.to_world({-rear, hw}), pose.to_world({-rear, -hw}),
          pose.to_world({front, -hw})};
}

namespace {

bool segments_intersect(const Vec2& a, const Vec2& b, const Vec2& c, const Vec2& d) {
  auto cross = [](const Vec2& o, const Vec2& p, const Vec2& q) {
    return (p.x() - o.x()) * (q.y() - o.y()) - (p.y() - o.y()) * (q.x() - o.x());
  };
  const double d1 = cross(c, d, a), d2 = cross(c, d, b), d3 = cross(a, b, c), d4 = cross(a, b, d);
  return ((d1 > 0) != (d2 > 0)) && ((d3 > 0) != (d4 > 0));
}

double polygon_distance(const std::vector<Vec2>& a, const std::vector<Vec2>& b) {
  if (point_in_polygon(a, b[0]) || point_in_polygon(b, a[0])) return 0.0;
  double d = INFINITY;
  for (std::size_t i = 0; i < a.size(); ++i)
    for (std::size_t j = 0; j < b.size(); ++j) {
      const Vec2 &a0 = a[i], &a1 = a[(i + 1) % a.size()], &b0 = b[j], &b1 = b[(j + 1) % b.size()];
      if (segments_intersect(a0, a1, b0, b1)) return 0.0;
      d = std::min({d, distance_to_segment(a0, b0, b1), distance_to_segment(a1, b0, b1),
                    distance_to_segment(b0, a0, a1), distance_to_segment(b1, a0, a1)});
    }
  return d;
}

// The reference polyline near a point, as a window of indices, searched from a hint.
struct ReferenceTracker {
  const ReferencePath* ref;
  bool closed;
  std::vector<double> s;  // cumulative arc length
  std::size_t index{0};
  bool initialised{false};

  ReferenceTracker(const ReferencePath& r, bool c) : ref(&r), closed(c) {
    s.push_back(0.0);
    for (std::size_t i = 1; i < r.points.size(); ++i)
      s.push_back(s.back() + (r.points[i] - r.points[i - 1]).norm());
  }
  double length() const {
    return closed ? s.back() + (ref->points.front() - ref->points.back()).norm() : s.back();
  }
  std::size_t segments() const { return closed ? ref->points.size() : ref->points.size() - 1; }
  const Vec2& pt(std::size_t i) const { return ref->points[i % ref->points.size()]; }

  struct Near {
    double distance;  // unsigned [m]
    double s;         // arc length of the projection [m]
    double heading;
  };
  Near nearest(const Vec2& p, std::size_t window = 60) {
    const std::size_t n = segments();
    std::size_t lo = 0, count = n;
    if (initialised && n > 2 * window) {
      lo = (index + n - window) % n;
      count = 2 * window;
    }
    Near best{INFINITY, 0, 0};
    std::size_t best_i = index;
    for (std::size_t k = 0; k < count; ++k) {
      const std::size_t i = (lo + k) % n;
      const Vec2 a = pt(i), ab = pt(i + 1) - a;
      const double len2 = ab.squaredNorm();
      if (len2 <= 0) continue;
      const double t = std::clamp((p - a).dot(ab) / len2, 0.0, 1.0);
      const double d = (a + t * ab - p).norm();
      if (d < best.distance) {
        best = {d, s[i] + t * std::sqrt(len2), std::atan2(ab.y(), ab.x())};
        best_i = i;
      }
    }
    index = best_i;
    initialised = true;
    return best;
  }
  // The reference near the vehicle, in its frame: from `behind` metres back to `ahead` metres on.
  ReferencePath local_window(const Pose2& pose, double behind, double ahead) const {
    ReferencePath out;
    const std::size_t n = ref->points.size();
    const double here = s[index];
    auto arc = [&](std::size_t i) { return s[i % n]; };
    // Walk back, then forward, wrapping on closed references.
    std::size_t start = index;
    for (std::size_t k = 0; k < n; ++k) {
      if (start == 0 && !closed) break;
      const std::size_t prev = (start + n - 1) % n;
      double back = here - arc(prev);
      if (back < 0) back += length();
      if (back > behind) break;
      start = prev;
    }
    std::size_t i = start;
    for (std::size_t k = 0; k <= n; ++k) {
      out.points.push_back(pose.to_local(pt(i)));
      double fwd = arc(i) - here;
      if (fwd < -1e-9) fwd += length();
      if (fwd > ahead && out.points.size() >= 2) break;
      if (!closed && i + 1 >= n) break;
      i = (i + 1) % n;
    }
    if (out.points.size() < 2) out.points.push_back(pose.to_local(pt(index + 1)));
    return out;
  }
};

double rms(double sum_sq, std::size_t n) {
  return n ? std::sqrt(sum_sq / static_cast<double>(n)) : 0.0;
}

}  // namespace

double footprint_distance(const std::vector<Vec2>& poly, const Obstacle& o) {
  if (o.shape == Obstacle::Shape::circle) {
    if (point_in_polygon(poly, o.center)) return 0.0;
    double d = INFINITY;
    for (std::size_t i = 0; i < poly.size(); ++i)
      d = std::min(d, distance_to_segment(o.center, poly[i], poly[(i + 1) % poly.size()]));
    return std::max(0.0, d - o.radius);
  }
  return polygon_distance(poly, o.outline());
}

bool on_road(const Road& road, const std::vector<Vec2>& poly) {
  const auto quads = road.quads();
  for (const Vec2& p : poly) {
    bool inside = false;
    for (const auto& q : quads)
      if (point_in_polygon(q, p)) {
        inside = true;
        break;
      }
    if (!inside) return false;
  }
  return true;
}

bool GoalState::reached(double t, const VehicleState& s) const {
  if (t < t_start - 1e-9 || t > t_end + 1e-9) return false;
  if (has_speed && (s.vx < speed_lo || s.vx > speed_hi)) return false;
  if (has_heading) {
    // Heading within [lo, hi] modulo 2π.
    const double two_pi = 2.0 * std::numbers::pi;
    const double off = std::fmod(std::fmod(s.psi - heading_lo, two_pi) + two_pi, two_pi);
    if (off > heading_hi - heading_lo + 1e-9) return false;
  }
  if (areas.empty()) return true;
  for (const auto& a : areas)
    if (point_in_polygon(a, {s.x, s.y})) return true;
  return false;
}

bool GoalRegion::reached(double t, const VehicleState& s) const {
  for (const GoalState& g : any_of)
    if (g.reached(t, s)) return true;
  return false;
}

double GoalRegion::t_end() const {
  double e = -INFINITY;
  for (const GoalState& g : any_of) e = std::max(e, g.t_end);
  return e;
}

RunResult simulate(const Scenario& sc, const SimConfig& cfg, std::shared_ptr<FanTables> tables) {
  validate(cfg);
  validate(sc.world);
  const auto wall0 = std::chrono::steady_clock::now();
  RunResult out;
  RunMetrics& m = out.metrics;
  m.lateral_security_distance.assign(sc.world.obstacles.size(), NAN);

  const GridSpec spec =
      GridSpec::ego_centred(cfg.sensor.grid_size, cfg.sensor.grid_size, cfg.sensor.resolution);
  Planner planner(cfg.family, cfg.fan, cfg.planner, spec, cfg.engine, std::move(tables));
  ReferenceTracker ref(sc.reference, sc.reference_closed);
  if (cfg.sensor.mode == "lidar" && (!sc.world.lanes.empty() || sc.world.map))
    throw InputError(sc.source +
                     ": sensor.mode \"lidar\" needs a road given by its centerline; lanelet and "
                     "occupancy maps run with sensor.mode \"map\"");
  const auto road_quads = sc.world.free_area();
  std::vector<std::pair<Vec2, Vec2>> quad_boxes;
  for (const auto& q : road_quads) {
    Vec2 lo = q[0], hi = q[0];
    for (const Vec2& p : q) {
      lo = lo.cwiseMin(p);
      hi = hi.cwiseMax(p);
    }
    quad_boxes.emplace_back(lo, hi);
  }
  // Buckets of kBucket metres: a point tests only the quads whose boxes touch its bucket.
  constexpr double kBucket = 10.0;  // [m]
  auto bucket_of = [&](double x, double y) {
    return std::pair<long, long>(static_cast<long>(std::floor(x / kBucket)),
                                 static_cast<long>(std::floor(y / kBucket)));
  };
  std::map<std::pair<long, long>, std::vector<std::size_t>> buckets;
  for (std::size_t i = 0; i < road_quads.size(); ++i) {
    const auto lo = bucket_of(quad_boxes[i].first.x(), quad_boxes[i].first.y());
    const auto hi = bucket_of(quad_boxes[i].second.x(), quad_boxes[i].second.y());
    if ((hi.first - lo.first + 1) * (hi.second - lo.second + 1) > 10000)
      throw InputError(sc.source + ": a road or lane quad spans more than 1 km");
    for (long bx = lo.first; bx <= hi.first; ++bx)
      for (long by = lo.second; by <= hi.second; ++by) buckets[{bx, by}].push_back(i);
  }
  auto point_on_road = [&](const Vec2& p) {
    const auto it = buckets.find(bucket_of(p.x(), p.y()));
    if (it == buckets.end()) return false;
    for (const std::size_t i : it->second)
      if (p.x() >= quad_boxes[i].first.x() && p.y() >= quad_boxes[i].first.y() &&
          p.x() <= quad_boxes[i].second.x() && p.y() <= quad_boxes[i].second.y() &&
          point_in_polygon(road_quads[i], p))
        return true;
    return false;
  };

  World now = sc.world;  // what the sensor sees at the plan time
  VehicleState st = sc.ego;
  const int steps_per_control =
      std::max(1, static_cast<int>(std::lround(cfg.controller.period / cfg.vehicle.step)));
  const int controls_per_plan =
      std::max(1, static_cast<int>(std::lround(cfg.plan_period / cfg.controller.period)));
  const double dt_control = steps_per_control * cfg.vehicle.step;
  const double lap =
      sc.reference_closed ? (sc.goal_distance > 0 ? sc.goal_distance : ref.length()) : 0.0;
  TrackedPath path;
  Decision decision;
  double steer_cmd = 0.0, brake = 0.0;
  std::vector<double> latencies;
  double progress = 0.0, last_s = ref.nearest({st.x, st.y}).s;
  double sq_e = 0, sq_r = 0, sq_sr = 0, sq_j = 0, sq_a = 0, sq_d = 0;
  std::size_t n_samples = 0;
  double prev_steer = st.steer, prev_ax = 0, prev_ay = 0, prev_r = st.yaw_rate, sq_ra = 0;
  bool have_prev_acc = false;
  // With a goal window the last control step is at the scenario's end, inclusive.
  const std::size_t total_controls =
      static_cast<std::size_t>(std::ceil(sc.duration / dt_control - 1e-9)) + (sc.goal ? 1 : 0);

  for (std::size_t c = 0; c < total_controls; ++c) {
    const double t = static_cast<double>(c) * dt_control;
    const Pose2 pose{st.x, st.y, st.psi};
    if (c % static_cast<std::size_t>(controls_per_plan) == 0) {
      // Plan: grid from the world at time t, then the chosen engine.
      now.obstacles.clear();  // the obstacles present at t; the static world is not copied
      for (const Obstacle& o : sc.world.obstacles)
        if (o.present_at(t)) now.obstacles.push_back(o.at(t));
      const double v_plan = std::clamp(st.vx, 0.0, cfg.fan.speed_max);
      const double steer_plan = std::clamp(st.steer, -cfg.fan.steer_max, cfg.fan.steer_max);
      // The grid is filled only where the planner reads it (the decision is the same, tested).
      const CellBox region =
          cfg.rasterize_full ? CellBox::all(spec) : planner.reach(v_plan, steer_plan);
      OccupancyGrid grid =
          cfg.sensor.mode == "lidar"
              ? simulate_lidar(now, pose, spec, cfg.sensor.lidar, cfg.seed + c, region)
              : rasterize(now, pose, spec, region);
      if (cfg.predict_moving)
        for (const Obstacle& o : sc.world.obstacles)
          if (o.moving())
            for (double tau = cfg.predict_step; tau <= cfg.predict_horizon + 1e-9;
                 tau += cfg.predict_step)
              if (o.present_at(t + tau)) add_obstacle(grid, o.at(t + tau), pose, region);
      const BitGrid bits = pack(grid);
      const ReferencePath local = ref.local_window(pose, 10.0, cfg.fan.t0 * 15.0 + 20.0);
      const auto t0 = std::chrono::steady_clock::now();
      decision = planner.plan(bits, v_plan, steer_plan, local);
      latencies.push_back(
          std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t0).count());
      const Tentacle& chosen = planner.fan().tentacles[decision.selected];
      path = TrackedPath::from_tentacle(chosen.path, pose, 0.25);
      // Fallback: brake as the planner commands, and once stopped hold the brake (at least
      // kHoldDecel) until a tentacle is navigable again.
      constexpr double kHoldDecel = 1.0;  // [m/s²]
      brake = decision.fallback
                  ? std::min(std::max(decision.deceleration, kHoldDecel), cfg.vehicle.decel_max)
                  : 0.0;
      m.fallback_cycles += decision.fallback;
      ++m.plan_cycles;
      if (cfg.snapshot_every > 0 && (m.plan_cycles - 1) % cfg.snapshot_every == 0) {
        PlannedSnapshot snap{t, pose, decision.selected, decision.fallback, {}};
        for (const Tentacle& tt : planner.fan().tentacles) {
          std::vector<Vec2> pts;
          const SampledPath sp = sample(tt.path, 2.0);
          for (std::size_t k = 0; k < sp.size(); ++k)
            pts.push_back(pose.to_world({sp.x[k], sp.y[k]}));
          snap.tentacles.push_back(std::move(pts));
        }
        out.snapshots.push_back(std::move(snap));
      }
    }
    const TrackedPath::Projection proj = path.project(st.x, st.y);
    steer_cmd = steering_command(cfg.controller, cfg.vehicle, st, path, proj);

    // Metrics at this control step.
    const std::vector<Vec2> fp = footprint(cfg.vehicle, pose);
    // The obstacles at time t (World::at would copy the road too, every control step).
    for (std::size_t k = 0; k < sc.world.obstacles.size(); ++k) {
      if (!sc.world.obstacles[k].present_at(t)) continue;
      const Obstacle o = sc.world.obstacles[k].at(t);
      if ((o.center - Vec2(st.x, st.y)).norm() > 60.0 && o.shape != Obstacle::Shape::polygon)
        continue;
      const double d = footprint_distance(fp, o);
      m.min_clearance = std::min(m.min_clearance, d);
      const Vec2 rel = pose.to_local(o.center);
      if (d <= 0.0 && !m.collision) {
        m.collision = true;
        m.collision_with = o.label.empty() ? "obstacle " + std::to_string(k) : o.label;
        m.collision_time = t;
        m.collision_speed = st.vx;
        m.collision_moving = o.moving();
        const double half = 0.5 * cfg.vehicle.length;
        m.collision_side = rel.x() > half ? "front" : rel.x() < -half ? "rear" : "side";
      }
      // Passing: the obstacle is beside the car, within half a car length plus its own size.
      const double reach =
          0.5 * cfg.vehicle.length +
          (o.shape == Obstacle::Shape::circle ? o.radius : 0.5 * std::max(o.length, o.width) + 1.0);
      if (std::abs(rel.x() - 0.5 * (cfg.vehicle.lf - cfg.vehicle.lr)) <= reach) {
        double& lsd = m.lateral_security_distance[k];
        lsd = std::isnan(lsd) ? d : std::min(lsd, d);
      }
    }
    if (sc.world.bounded() && !m.collision)
      for (const Vec2& p : fp)
        if (!point_on_road(p)) {
          m.collision = true;
          m.collision_with = "road edge";
          m.collision_time = t;
          m.collision_speed = st.vx;
          break;
        }
    if (sc.world.map && !m.collision) {
      // The footprint, sampled at the map's resolution, against the map's blocked cells.
      const double step = std::min(0.1, sc.world.map->spec.resolution);
      const int nl = static_cast<int>(std::ceil(cfg.vehicle.length / step)),
                nw = static_cast<int>(std::ceil(cfg.vehicle.width / step));
      const Vec2 rear = (fp[1] + fp[2]) / 2.0;  // the rear edge's midpoint
      const Vec2 along = (fp[0] - fp[1]) / nl, across = (fp[3] - fp[0]) / nw;
      for (int a = 0; a <= nl && !m.collision; ++a)
        for (int b = 0; b <= nw; ++b)
          if (sc.world.map_blocked(rear + a * along + (b - 0.5 * nw) * across)) {
            m.collision = true;
            m.collision_with = "map";
            m.collision_time = t;
            m.collision_speed = st.vx;
            break;
          }
    }
    const ReferenceTracker::Near near = ref.nearest({st.x, st.y});
    double ds = near.s - last_s;
    if (sc.reference_closed) {
      if (ds < -0.5 * ref.length()) ds += ref.length();
      if (ds > 0.5 * ref.length()) ds -= ref.length();
    }
    progress += ds;
    last_s = near.s;
    sq_e += near.distance * near.distance;
    m.max_lateral_error = std::max(m.max_lateral_error, near.distance);
    sq_r += st.yaw_rate * st.yaw_rate;
    m.max_yaw_rate = std::max(m.max_yaw_rate, std::abs(st.yaw_rate));
    m.max_sideslip = std::max(m.max_sideslip, std::abs(st.beta()));
    const double steer_rate = (st.steer - prev_steer) / dt_control;
    prev_steer = st.steer;
    if (c > 0) sq_sr += steer_rate * steer_rate;
    const double yaw_accel = (st.yaw_rate - prev_r) / dt_control;
    prev_r = st.yaw_rate;
    if (c > 0) sq_ra += yaw_accel * yaw_accel;
    m.max_lateral_accel = std::max(m.max_lateral_accel, std::abs(st.lateral_accel));
    if (have_prev_acc) {
      const double jx = (st.accel - prev_ax) / dt_control,
                   jy = (st.lateral_accel - prev_ay) / dt_control;
      sq_j += jx * jx + jy * jy;
    }
    prev_ax = st.accel;
    prev_ay = st.lateral_accel;
    have_prev_acc = true;
    sq_a += st.accel * st.accel + st.lateral_accel * st.lateral_accel;
    sq_d += st.steer * st.steer;
    ++n_samples;
    out.rows.push_back({t, st.x, st.y, st.psi, st.vx, st.yaw_rate, st.beta(), st.steer, proj.e,
                        decision.selected, decision.fallback});
    m.time = t;

    if (m.collision) break;
    if (sc.goal) {
      // A goal region decides: done when reached, failed once its window has passed.
      if (sc.goal->reached(t, st)) {
        m.goal_reached = m.completed = true;
        m.goal_time = t;
        break;
      }
      if (t > sc.goal->t_end() + 1e-9) break;
    } else {
      const bool done = sc.reference_closed
                            ? progress >= lap
                            : (Vec2(st.x, st.y) - sc.reference.points.back()).norm() <= 5.0;
      if (done) {
        m.completed = true;
        break;
      }
    }
    // Advance the vehicle to the next control step.
    const double x0 = st.x, y0 = st.y;
    for (int k = 0; k < steps_per_control; ++k)
      st = step_vehicle(st, cfg.vehicle, steer_cmd, sc.target_speed, brake);
    m.distance += std::hypot(st.x - x0, st.y - y0);
    m.time = t + dt_control;
  }
  m.rms_lateral_error = rms(sq_e, n_samples);
  m.rms_yaw_rate = rms(sq_r, n_samples);
  m.rms_steering_rate = rms(sq_sr, n_samples > 1 ? n_samples - 1 : 0);
  m.rms_jerk = rms(sq_j, n_samples > 1 ? n_samples - 1 : 0);
  m.rms_yaw_accel = rms(sq_ra, n_samples > 1 ? n_samples - 1 : 0);
  m.rms_accel = rms(sq_a, n_samples);
  m.rms_steer = rms(sq_d, n_samples);
  std::sort(latencies.begin(), latencies.end());
  if (!latencies.empty()) {
    auto pct = [&](double q) {
      return latencies[std::min(
          latencies.size() - 1,
          static_cast<std::size_t>(q * static_cast<double>(latencies.size())))];
    };
    m.latency_p50_us = pct(0.5);
    m.latency_p99_us = pct(0.99);
    m.latency_max_us = latencies.back();
  }
  m.has_goal = sc.goal.has_value();
  if (sc.commonroad) m.costs = commonroad_costs(sc, out.rows, cfg.vehicle);
  m.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  return out;
}

}  // namespace tentacles
