#include "tentacles/geometry/nearest_batch.hpp"

#include <immintrin.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <string>

#include "tentacles/base/error.hpp"
#include "tentacles/base/simd.hpp"

namespace tentacles {
namespace {

void nearest_portable(const std::vector<Vec2>& points, const double* x, const double* y,
                      std::size_t n, NearestSegment* out) {
  const SegmentRange all{0, points.size() - 1, false, false};
  for (std::size_t i = 0; i < n; ++i) {
    const SegmentHit h = nearest_on_segments_reference(points, {x[i], y[i]}, all);
    out[i] = {h.segment, h.distance2};
  }
}

// Squared distances of points (px, py) to segments a + t·ab, lane by lane as segment_nearest
// computes them: u = (p − a)·ab / |ab|², t = std::clamp(u, 0, 1) (u < 0 → 0, else 1 < u → 1,
// else u), d² = |a + t·ab − p|².
__attribute__((target("avx512f"))) inline __m512d lane_distance2(__m512d px, __m512d py, __m512d ax,
                                                                 __m512d ay, __m512d abx,
                                                                 __m512d aby, __m512d len2) {
  const __m512d zero = _mm512_setzero_pd(), one = _mm512_set1_pd(1.0);
  const __m512d dot = _mm512_add_pd(_mm512_mul_pd(_mm512_sub_pd(px, ax), abx),
                                    _mm512_mul_pd(_mm512_sub_pd(py, ay), aby));
  const __m512d u = _mm512_div_pd(dot, len2);
  __m512d t = _mm512_mask_blend_pd(_mm512_cmp_pd_mask(one, u, _CMP_LT_OQ), u, one);
  t = _mm512_mask_blend_pd(_mm512_cmp_pd_mask(u, zero, _CMP_LT_OQ), t, zero);
  const __m512d dx = _mm512_sub_pd(_mm512_add_pd(ax, _mm512_mul_pd(t, abx)), px);
  const __m512d dy = _mm512_sub_pd(_mm512_add_pd(ay, _mm512_mul_pd(t, aby)), py);
  return _mm512_add_pd(_mm512_mul_pd(dx, dx), _mm512_mul_pd(dy, dy));
}

// Eight points a lane group, every segment in order; per lane exactly the reference: a segment
// is skipped when d² exceeds the best square, kept when √d² is below the best distance (the
// first of equal distances wins).
__attribute__((target("avx512f"))) void nearest_avx512(const std::vector<Vec2>& points,
                                                       const double* x, const double* y,
                                                       std::size_t n, NearestSegment* out) {
  const std::size_t segments = points.size() - 1;
  for (std::size_t i0 = 0; i0 < n; i0 += 8) {
    const std::size_t lanes = std::min<std::size_t>(8, n - i0);
    const __mmask8 live = static_cast<__mmask8>((1u << lanes) - 1u);
    const __m512d px = _mm512_maskz_loadu_pd(live, x + i0),
                  py = _mm512_maskz_loadu_pd(live, y + i0);
    __m512d best2 = _mm512_set1_pd(INFINITY), best_d = best2;
    __m512i best_seg = _mm512_setzero_si512();
    for (std::size_t s = 0; s < segments; ++s) {
      const double abx = points[s + 1].x() - points[s].x(), aby = points[s + 1].y() - points[s].y();
      const double len2 = abx * abx + aby * aby;
      if (len2 <= 0.0) continue;
      const __m512d d2 =
          lane_distance2(px, py, _mm512_set1_pd(points[s].x()), _mm512_set1_pd(points[s].y()),
                         _mm512_set1_pd(abx), _mm512_set1_pd(aby), _mm512_set1_pd(len2));
      const __m512d d = _mm512_sqrt_pd(d2);
      const __mmask8 keep = static_cast<__mmask8>(~_mm512_cmp_pd_mask(d2, best2, _CMP_GT_OQ) &
                                                  _mm512_cmp_pd_mask(d, best_d, _CMP_LT_OQ));
      best2 = _mm512_mask_blend_pd(keep, best2, d2);
      best_d = _mm512_mask_blend_pd(keep, best_d, d);
      best_seg =
          _mm512_mask_blend_epi64(keep, best_seg, _mm512_set1_epi64(static_cast<long long>(s)));
    }
    alignas(64) double b2[8];
    alignas(64) long long seg[8];
    _mm512_store_pd(b2, best2);
    _mm512_store_si512(reinterpret_cast<__m512i*>(seg), best_seg);
    for (std::size_t k = 0; k < lanes; ++k) out[i0 + k] = {static_cast<std::size_t>(seg[k]), b2[k]};
  }
}

// The least distance found so far along a range, and its segment (the first at that distance).
struct Best {
  double d{INFINITY};
  std::size_t segment{0};
  bool found{false};
};

// Segments [i0, i1) that end at the next point (not a closing or extended one), eight at a time:
// per lane the first least distance, then the least over the lanes at its lowest segment; it
// replaces `best` (the segments before i0) only when strictly less, as in the reference.
__attribute__((target("avx512f"))) std::size_t best_plain(const std::vector<Vec2>& points,
                                                          const Vec2& p, std::size_t i0,
                                                          std::size_t i1, Best& best) {
  const double* xy = points.front().data();  // x0, y0, x1, y1, ...
  const __m512i even = _mm512_setr_epi64(0, 2, 4, 6, 8, 10, 12, 14);
  const __m512i odd = _mm512_setr_epi64(1, 3, 5, 7, 9, 11, 13, 15);
  const __m512i lane = _mm512_setr_epi64(0, 1, 2, 3, 4, 5, 6, 7);
  const __m512d px = _mm512_set1_pd(p.x()), py = _mm512_set1_pd(p.y());
  __m512d lane_d = _mm512_set1_pd(INFINITY);
  __m512i lane_i = _mm512_setzero_si512();
  std::size_t i = i0;
  for (; i + 8 <= i1; i += 8) {
    const double* a = xy + 2 * i;
    const __m512d a0 = _mm512_loadu_pd(a), a1 = _mm512_loadu_pd(a + 8);
    const __m512d b0 = _mm512_loadu_pd(a + 2), b1 = _mm512_loadu_pd(a + 10);
    const __m512d ax = _mm512_permutex2var_pd(a0, even, a1),
                  ay = _mm512_permutex2var_pd(a0, odd, a1);
    const __m512d abx = _mm512_sub_pd(_mm512_permutex2var_pd(b0, even, b1), ax);
    const __m512d aby = _mm512_sub_pd(_mm512_permutex2var_pd(b0, odd, b1), ay);
    const __m512d len2 = _mm512_add_pd(_mm512_mul_pd(abx, abx), _mm512_mul_pd(aby, aby));
    const __mmask8 has_length = _mm512_cmp_pd_mask(len2, _mm512_setzero_pd(), _CMP_GT_OQ);
    const __m512d d = _mm512_sqrt_pd(lane_distance2(px, py, ax, ay, abx, aby, len2));
    const __mmask8 better = has_length & _mm512_cmp_pd_mask(d, lane_d, _CMP_LT_OQ);
    lane_d = _mm512_mask_blend_pd(better, lane_d, d);
    lane_i = _mm512_mask_blend_epi64(
        better, lane_i, _mm512_add_epi64(lane, _mm512_set1_epi64(static_cast<long long>(i))));
  }
  const double m = _mm512_reduce_min_pd(lane_d);
  if (m < best.d) {
    const __mmask8 at_m = _mm512_cmp_pd_mask(lane_d, _mm512_set1_pd(m), _CMP_EQ_OQ);
    const __m512i first = _mm512_mask_blend_epi64(at_m, _mm512_set1_epi64(INT64_MAX), lane_i);
    best = {m, static_cast<std::size_t>(_mm512_reduce_min_epi64(first)), true};
  }
  return i;  // the segments from here on are left to the caller
}

SegmentHit nearest_one_avx512(const std::vector<Vec2>& points, const Vec2& p,
                              const SegmentRange& range) {
  const std::size_t n = points.size();
  const std::size_t segments = range.closed ? n : n - 1;
  Best best;
  auto consider = [&](std::size_t i) {  // one segment, later in the range than those before
    const double d = std::sqrt(segment_nearest(points, i, p, range).distance2);
    if (d < best.d) best = {d, i, true};
  };
  // The range in at most two pieces of increasing index; the last segment (a closing or an
  // extended one, or the line's end) is tested alone.
  auto piece = [&](std::size_t b, std::size_t e) {
    const std::size_t plain_end = std::min(e, segments - 1);
    for (std::size_t i = b < plain_end ? best_plain(points, p, b, plain_end, best) : b;
         i < plain_end; ++i)
      consider(i);
    if (e == segments) consider(segments - 1);
  };
  const std::size_t count = std::min(range.count, segments), first = range.first % segments;
  const std::size_t end = std::min(first + count, segments);
  piece(first, end);
  if (first + count > end) piece(0, first + count - end);
  if (!best.found) return {range.first, 0.0, INFINITY, points.front()};
  return segment_nearest(points, best.segment, p, range);
}

}  // namespace

void nearest_segments(const std::vector<Vec2>& points, const double* x, const double* y,
                      std::size_t n, NearestSegment* out) {
  if (simd_segment_search())
    nearest_avx512(points, x, y, n, out);
  else
    nearest_portable(points, x, y, n, out);
}

SegmentHit nearest_on_segments_simd(const std::vector<Vec2>& points, const Vec2& p,
                                    const SegmentRange& range) {
  return nearest_one_avx512(points, p, range);
}

bool simd_segment_search() {
  return simd_at_least(SimdLevel::avx512);
}

}  // namespace tentacles
