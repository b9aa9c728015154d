#include "tentacles/sim/run_metrics.hpp"

#include <algorithm>

namespace tentacles {

double finite_min(const std::vector<double>& v) {
  double out = INFINITY;
  for (const double d : v)
    if (std::isfinite(d)) out = std::min(out, d);
  return out;
}

double percentile(const std::vector<double>& sorted, double q) {
  if (sorted.empty()) return 0.0;
  const auto at = static_cast<std::size_t>(q * static_cast<double>(sorted.size()));
  return sorted[std::min(sorted.size() - 1, at)];
}

void record_gaps(const std::vector<ObstacleGap>& gaps, const VehicleParams& v, RunMetrics& m) {
  for (const ObstacleGap& g : gaps) {
    m.min_clearance = std::min(m.min_clearance, g.distance);
    const Obstacle& o = g.obstacle;
    const double reach =
        0.5 * v.length +
        (o.shape == Obstacle::Shape::circle ? o.radius : 0.5 * std::max(o.length, o.width) + 1.0);
    if (std::abs(g.relative.x() - v.body_centre()) <= reach) {
      double& lsd = m.lateral_security_distance[g.index];
      lsd = std::isnan(lsd) ? g.distance : std::min(lsd, g.distance);
    }
  }
}

void MetricsAccumulator::add(const StepSample& sample, RunMetrics& m) {
  const VehicleState& st = *sample.state;
  const double e = sample.lateral_error;
  sq_e_ += e * e;
  m.max_lateral_error = std::max(m.max_lateral_error, e);
  sq_r_ += st.yaw_rate * st.yaw_rate;
  m.max_yaw_rate = std::max(m.max_yaw_rate, std::abs(st.yaw_rate));
  m.max_sideslip = std::max(m.max_sideslip, std::abs(st.beta()));
  m.max_lateral_accel = std::max(m.max_lateral_accel, std::abs(st.lateral_accel));
  // Rates need the step before: the first step has none.
  if (!first_) {
    const double steer_rate = (st.steer - prev_.steer) / dt_;
    const double yaw_accel = (st.yaw_rate - prev_.yaw_rate) / dt_;
    const double jx = (st.accel - prev_.accel) / dt_,
                 jy = (st.lateral_accel - prev_.lateral_accel) / dt_;
    sq_sr_ += steer_rate * steer_rate;
    sq_ra_ += yaw_accel * yaw_accel;
    sq_j_ += jx * jx + jy * jy;
    sq_jx_ += jx * jx;
    sq_jy_ += jy * jy;
    m.long_jerk.max = std::max(m.long_jerk.max, std::abs(jx));
    m.lat_jerk.max = std::max(m.lat_jerk.max, std::abs(jy));
  }
  if (n_ % static_cast<std::size_t>(plan_every_) == 0) {  // a planning step
    if (n_ > 0) {
      const double h = dt_ * plan_every_;
      const double px = (st.accel - plan_ax_) / h, py = (st.lateral_accel - plan_ay_) / h;
      sq_px_ += px * px;
      sq_py_ += py * py;
      m.long_jerk.max_plan = std::max(m.long_jerk.max_plan, std::abs(px));
      m.lat_jerk.max_plan = std::max(m.lat_jerk.max_plan, std::abs(py));
      ++plans_;
    }
    plan_ax_ = st.accel;
    plan_ay_ = st.lateral_accel;
  }
  sq_a_ += st.accel * st.accel + st.lateral_accel * st.lateral_accel;
  sq_d_ += st.steer * st.steer;
  prev_ = st;
  first_ = false;
  ++n_;
}

void MetricsAccumulator::finish(RunMetrics& m) {
  auto rms = [](double sum_sq, std::size_t n) {
    return n ? std::sqrt(sum_sq / static_cast<double>(n)) : 0.0;
  };
  const std::size_t rates = n_ > 1 ? n_ - 1 : 0;
  m.rms_lateral_error = rms(sq_e_, n_);
  m.rms_yaw_rate = rms(sq_r_, n_);
  m.rms_steering_rate = rms(sq_sr_, rates);
  m.rms_jerk = rms(sq_j_, rates);
  m.long_jerk.rms = rms(sq_jx_, rates);
  m.lat_jerk.rms = rms(sq_jy_, rates);
  m.long_jerk.rms_plan = rms(sq_px_, plans_);
  m.lat_jerk.rms_plan = rms(sq_py_, plans_);
  m.rms_yaw_accel = rms(sq_ra_, rates);
  m.rms_accel = rms(sq_a_, n_);
  m.rms_steer = rms(sq_d_, n_);
  std::sort(latencies_.begin(), latencies_.end());
  if (!latencies_.empty()) {
    m.latency_p50_us = percentile(latencies_, 0.5);
    m.latency_p99_us = percentile(latencies_, 0.99);
    m.latency_max_us = latencies_.back();
  }
  std::sort(cycles_.begin(), cycles_.end());
  if (!cycles_.empty()) {
    m.cycle_p50_us = percentile(cycles_, 0.5);
    m.cycle_p99_us = percentile(cycles_, 0.99);
  }
  if (planning_us_ > 0.0) m.candidates_per_us = static_cast<double>(candidates_) / planning_us_;
}

}  // namespace tentacles
