#include "tentacles/planner/select.hpp"

#include <immintrin.h>

#include <algorithm>
#include <cmath>

#include "tentacles/base/error.hpp"
#include "tentacles/base/simd.hpp"
#include "tentacles/base/tolerances.hpp"
#include "tentacles/geometry/nearest_batch.hpp"
#include "tentacles/planner/criteria.hpp"

namespace tentacles {

const FieldTable<PlannerParams>& planner_fields() {
  using P = PlannerParams;
  using R = Rule;
  static const FieldTable<P> t{
      "planner",
      {field("a0", &P::a0, "", "weight of the clearance criterion", R::non_negative()),
       field("a1", &P::a1, "", "weight of the curvature criterion", R::non_negative()),
       field("a2", &P::a2, "", "weight of the trajectory criterion", R::non_negative()),
       field("clearance_half_distance", &P::clearance_half_distance, "m", "L_0.5", R::positive()),
       field("heading_weight", &P::heading_weight, "m/rad", "ca", R::non_negative()),
       field("sample_step", &P::sample_step, "m", "classification sample spacing, >= 0.01",
             R::range(0.01, 1e9)),
       field("fallback_margin", &P::fallback_margin, "m", "stop this far before an obstacle",
             R::non_negative()),
       field("fallback_decel_max", &P::fallback_decel_max, "m/s^2", "fallback braking cap",
             R::positive())}};
  return t;
}

void validate(const PlannerParams& p) {
  check_fields(planner_fields(), p);
}

namespace {

// a is preferred to b: lower score, then smaller |σ|, then lower index.
bool better(double score_a, const TentacleRecord& a, double score_b, const TentacleRecord& b) {
  if (std::abs(score_a - score_b) > kScoreTieEps) return score_a < score_b;
  const double sa = std::abs(a.sharpness), sb = std::abs(b.sharpness);
  if (std::abs(sa - sb) > kSharpnessTieEps) return sa < sb;
  return a.index < b.index;
}

}  // namespace

std::vector<Pose> criterion_poses(const Fan& fan) {
  std::vector<Pose> out;
  out.reserve(fan.tentacles.size());
  for (const Tentacle& t : fan.tentacles)
    out.push_back(t.path.eval(std::min(fan.collision_distance, t.length)));
  return out;
}

namespace {

// out[i] = √in[i], eight at a time where the CPU has AVX-512: the square root is correctly
// rounded either way, so the same bits as std::sqrt, which the compiler keeps scalar for errno.
__attribute__((target("avx512f"))) void roots_avx512(const double* in, std::size_t n, double* out) {
  for (std::size_t i = 0; i < n; i += 8) {
    const auto lanes = static_cast<__mmask8>(n - i >= 8 ? 0xFF : (1u << (n - i)) - 1u);
    _mm512_mask_storeu_pd(out + i, lanes, _mm512_sqrt_pd(_mm512_maskz_loadu_pd(lanes, in + i)));
  }
}

void roots(const double* in, std::size_t n, double* out) {
  if (simd_at_least(SimdLevel::avx512)) return roots_avx512(in, n, out);
  for (std::size_t i = 0; i < n; ++i) out[i] = std::sqrt(in[i]);
}

// V_dist of every criterion pose into `out`, as trajectory_distance() gives it: the nearest
// reference segments of the whole fan in one batch, each segment's heading through one
// HeadingMemo. In passes (coordinates, search, roots, values), each a loop of its own with no
// call inside, and into buffers a thread keeps from cycle to cycle (no allocation a cycle).
void trajectory_distances(const std::vector<Pose>& poses, const ReferencePath& reference,
                          double heading_weight, std::vector<double>& out) {
  thread_local std::vector<double> x, y, d2, root;
  thread_local std::vector<NearestSegment> hits;
  const std::size_t n = poses.size();
  for (std::vector<double>* v : {&x, &y, &d2, &root}) v->resize(n);
  hits.resize(n);
  out.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    x[i] = poses[i].x;
    y[i] = poses[i].y;
  }
  nearest_segments(reference.points, x.data(), y.data(), n, hits.data());
  for (std::size_t i = 0; i < n; ++i) d2[i] = hits[i].distance2;
  roots(d2.data(), n, root.data());  // ∞ stays ∞
  ReferencePath::HeadingMemo memo;
  for (std::size_t i = 0; i < n; ++i) {
    if (!std::isfinite(hits[i].distance2)) {  // no segment with a length: as nearest() says
      out[i] = trajectory_value(INFINITY, poses[i].theta, 0.0, heading_weight);
      continue;
    }
    out[i] = trajectory_value(root[i], poses[i].theta,
                              reference.segment_heading(hits[i].segment, &memo), heading_weight);
  }
}

}  // namespace

std::vector<TentacleRecord> score(const Fan& fan, const std::vector<Classification>& classes,
                                  const std::vector<Pose>& poses, const ReferencePath& reference,
                                  const PlannerParams& p, const ClearanceTable* clearance) {
  const std::size_t n = fan.tentacles.size();
  // Locals, not the references' fields: the records written below might alias those, which
  // kept the compiler from hoisting the curvature critic's constant divisor out of the loop.
  const double lc = fan.collision_distance, kappa_max = fan.kappa_max;
  const double a0 = p.a0, a1 = p.a1, a2 = p.a2;
  thread_local std::vector<double> dist, traj;
  trajectory_distances(poses, reference, p.heading_weight, dist);
  // Min–max normalisation over every tentacle of the fan (a loop the compiler vectorises).
  const auto [lo, hi] = std::minmax_element(dist.begin(), dist.end());
  const double vmin = *lo, vmax = *hi, span = vmax - vmin;
  traj.resize(n);
  for (std::size_t i = 0; i < n; ++i) traj[i] = vmax > vmin ? (dist[i] - vmin) / span : 0.0;
  std::vector<TentacleRecord> records;
  records.reserve(n);
  for (std::size_t i = 0; i < n; ++i) {
    const Tentacle& t = fan.tentacles[i];
    const Classification& c = classes[i];
    const double clear = clearance
                             ? (*clearance)(c.obstacle_distance)
                             : clearance_criterion(c.obstacle_distance, p.clearance_half_distance);
    const double curv = curvature_criterion(t.sharpness, kappa_max, lc);
    const double w0 = a0 * clear, w1 = a1 * curv, w2 = a2 * traj[i];
    // Built in place (a record assembled on the stack and copied stalled on its partial writes;
    // value-initialising the whole vector cost a `rep stos` per record).
    records.emplace_back(t.index, t.sharpness, c.navigable, c.obstacle_distance, c.leaves_grid,
                         clear, curv, dist[i], traj[i], w0, w1, w2, w0 + w1 + w2);
  }
  return records;
}

Decision select(std::vector<TentacleRecord> records, double speed, const PlannerParams& p) {
  Decision d;
  d.records = std::move(records);
  for (const TentacleRecord& r : d.records) {
    if (!r.navigable) continue;
    if (d.selected < 0 ||
        better(r.combined, r, d.records[d.selected].combined, d.records[d.selected]))
      d.selected = r.index;
  }
  if (d.selected >= 0) return d;

  // Fallback: the tentacle whose first obstacle is farthest (ties as above, on −distance).
  d.fallback = true;
  for (const TentacleRecord& r : d.records) {
    const double score = -r.obstacle_distance.value_or(INFINITY);
    if (d.selected < 0 ||
        better(score, r, -d.records[d.selected].obstacle_distance.value_or(INFINITY),
               d.records[d.selected]))
      d.selected = r.index;
  }
  const double stop = *d.records[d.selected].obstacle_distance - p.fallback_margin;
  const double v = speed;
  double decel = v > 0.0 ? (stop > 0.0 ? v * v / (2.0 * stop) : INFINITY) : 0.0;
  if (decel > p.fallback_decel_max) {
    decel = p.fallback_decel_max;
    d.deceleration_capped = true;
  }
  d.deceleration = decel;
  return d;
}

Decision score_and_select(const Fan& fan, const std::vector<Classification>& classes,
                          const std::vector<Pose>& poses, const ReferencePath& reference,
                          const PlannerParams& p, const ClearanceTable* clearance) {
  return select(score(fan, classes, poses, reference, p, clearance), fan.speed, p);
}

}  // namespace tentacles
