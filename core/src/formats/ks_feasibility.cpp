#include "tentacles/formats/ks_feasibility.hpp"

#include <algorithm>
#include <cmath>
#include <nlopt.hpp>

namespace tentacles {

namespace {

constexpr double kErrX = 0.02, kErrY = 0.02, kErrPsi = 0.03;  // the checker's margins e
constexpr int kSteps = 50;  // RK4 steps per time step: far below the margins' scale

// The checker's heading difference: the angle between the two headings' unit vectors.
double angle_between(double a, double b) {
  const double dot = std::clamp(std::cos(a) * std::cos(b) + std::sin(a) * std::sin(b), -1.0, 1.0);
  return std::acos(dot);
}

KsState rear_axle(const KsSolutionState& s, const VehicleParams& p) {
  return {s.x - p.lr * std::cos(s.psi), s.y - p.lr * std::sin(s.psi), s.steer, s.v, s.psi};
}

// A state exactly on a steering or speed bound is moved inside by 1e-7, as the checker's
// _adjust_state_bounds does, so that one input reproduces the motion.
void adjust_bounds(KsState& x, const VehicleParams& p) {
  if (x[2] == p.steer_max || x[2] == -p.steer_max) x[2] -= (x[2] > 0 ? 1.0 : -1.0) * 1e-7;
  if (x[3] == p.speed_max || x[3] == p.speed_min) x[3] -= (x[3] > 0 ? 1.0 : -1.0) * 1e-7;
}

// The input is allowed: within the bounds (rounded to 4 decimals, as input_within_bounds) and
// inside the friction circle at the first state.
bool admissible(const KsState& x0, double u1, double u2, const VehicleParams& p) {
  const double r1 = std::round(u1 * 1e4) / 1e4, r2 = std::round(u2 * 1e4) / 1e4;
  if (r1 < -p.steer_rate_max || r1 > p.steer_rate_max || r2 < -p.a_max || r2 > p.a_max)
    return false;
  const double lateral = x0[3] * x0[3] * std::tan(x0[2]) / p.wheelbase();
  return u2 * u2 + lateral * lateral <= p.a_max * p.a_max;
}

struct Problem {
  KsState x0, x1;
  const VehicleParams* p;
  double dt;
};

// The checker's objective (position_orientation_objective): the norm of the landing error in x,
// y, v and heading, plus how far x, y and v exceed the margins; a constant where the input is
// not admissible.
double objective(const std::vector<double>& u, std::vector<double>& grad, void* data) {
  (void)grad;  // derivative-free
  const Problem& q = *static_cast<const Problem*>(data);
  if (!admissible(q.x0, u[0], u[1], *q.p))
    return std::sqrt(2.0 * 2.0 + 2.0 * 2.0 + 3.0 * 3.0);  // ‖100·e‖
  const KsState s = ks_integrate(q.x0, u[0], u[1], q.dt, kSteps, *q.p);
  const double d[4] = {q.x1[0] - s[0], q.x1[1] - s[1], q.x1[3] - s[3],
                       angle_between(q.x1[4], s[4])};
  double cost = std::sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2] + d[3] * d[3]);
  const double e[3] = {kErrX, kErrY, kErrPsi};
  double over = 0.0;
  for (int i = 0; i < 3; ++i)
    if (std::abs(d[i]) > e[i]) over += (std::abs(d[i]) - e[i]) * (std::abs(d[i]) - e[i]);
  return cost + std::sqrt(over);
}

// The least objective found from `start`, bounded by the model's input bounds.
std::vector<double> minimise(Problem& q, std::vector<double> u) {
  nlopt::opt opt(nlopt::LN_BOBYQA, 2);
  opt.set_lower_bounds({-q.p->steer_rate_max, -q.p->a_max});
  opt.set_upper_bounds({q.p->steer_rate_max, q.p->a_max});
  opt.set_min_objective(objective, &q);
  opt.set_xtol_abs(1e-9);
  opt.set_maxeval(400);
  double f = 0.0;
  try {
    opt.optimize(u, f);
  } catch (const std::exception&) {
    // a round-off stop keeps the best point found
  }
  return u;
}

KsTransition judge(const Problem& q, const std::vector<double>& u) {
  KsTransition t{false, u[0], u[1], INFINITY, INFINITY, INFINITY};
  if (!admissible(q.x0, u[0], u[1], *q.p)) return t;
  const KsState s = ks_integrate(q.x0, u[0], u[1], q.dt, kSteps, *q.p);
  t.error_x = std::abs(q.x1[0] - s[0]);
  t.error_y = std::abs(q.x1[1] - s[1]);
  t.error_psi = angle_between(q.x1[4], s[4]);
  auto r4 = [](double v) { return std::round(v * 1e4) / 1e4; };
  t.feasible = r4(t.error_x) < kErrX && r4(t.error_y) < kErrY && r4(t.error_psi) < kErrPsi;
  return t;
}

}  // namespace

KsTransition ks_transition(const KsSolutionState& a, const KsSolutionState& b,
                           const VehicleParams& p, double dt) {
  Problem q{rear_axle(a, p), rear_axle(b, p), &p, dt};
  adjust_bounds(q.x0, p);
  adjust_bounds(q.x1, p);
  // From the finite differences of the states (near the answer for a smooth trajectory), and
  // from no input, as the checker starts; the better landing decides.
  const double rate = std::clamp((b.steer - a.steer) / dt, -p.steer_rate_max, p.steer_rate_max);
  const double acc = std::clamp((b.v - a.v) / dt, -p.a_max, p.a_max);
  KsTransition best = judge(q, minimise(q, {rate, acc}));
  if (!best.feasible) {
    const KsTransition other = judge(q, minimise(q, {0.0, 0.0}));
    if (other.feasible || other.error_x + other.error_y + other.error_psi <
                              best.error_x + best.error_y + best.error_psi)
      best = other;
  }
  return best;
}

}  // namespace tentacles
