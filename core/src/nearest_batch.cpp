#include "tentacles/nearest_batch.hpp"

#include <immintrin.h>

#include <cmath>
#include <string>

#include "tentacles/error.hpp"

namespace tentacles {
namespace {

void nearest_portable(const std::vector<Vec2>& points, const double* x, const double* y,
                      std::size_t n, NearestSegment* out) {
  const SegmentRange all{0, points.size() - 1, false, false};
  for (std::size_t i = 0; i < n; ++i) {
    const SegmentHit h = nearest_on_segments(points, {x[i], y[i]}, all);
    out[i] = {h.segment, h.distance2};
  }
}

// Eight points a lane group, every segment in order; per lane exactly nearest_on_segments:
// u = (p − a)·ab / |ab|², t = clamp(u, 0, 1), d² = |a + t·ab − p|², skipped when d² exceeds the
// best square, kept when √d² is below the best distance (the first of equal distances wins).
__attribute__((target("avx512f"))) void nearest_avx512(const std::vector<Vec2>& points,
                                                       const double* x, const double* y,
                                                       std::size_t n, NearestSegment* out) {
  const std::size_t segments = points.size() - 1;
  const __m512d zero = _mm512_setzero_pd(), one = _mm512_set1_pd(1.0);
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
      const __m512d ax = _mm512_set1_pd(points[s].x()), ay = _mm512_set1_pd(points[s].y());
      const __m512d vabx = _mm512_set1_pd(abx), vaby = _mm512_set1_pd(aby);
      const __m512d dot = _mm512_add_pd(_mm512_mul_pd(_mm512_sub_pd(px, ax), vabx),
                                        _mm512_mul_pd(_mm512_sub_pd(py, ay), vaby));
      const __m512d u = _mm512_div_pd(dot, _mm512_set1_pd(len2));
      // std::clamp(u, 0, 1): u < 0 → 0, else 1 < u → 1, else u.
      __m512d t = _mm512_mask_blend_pd(_mm512_cmp_pd_mask(one, u, _CMP_LT_OQ), u, one);
      t = _mm512_mask_blend_pd(_mm512_cmp_pd_mask(u, zero, _CMP_LT_OQ), t, zero);
      const __m512d dx = _mm512_sub_pd(_mm512_add_pd(ax, _mm512_mul_pd(t, vabx)), px);
      const __m512d dy = _mm512_sub_pd(_mm512_add_pd(ay, _mm512_mul_pd(t, vaby)), py);
      const __m512d d2 = _mm512_add_pd(_mm512_mul_pd(dx, dx), _mm512_mul_pd(dy, dy));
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

using Kernel = void (*)(const std::vector<Vec2>&, const double*, const double*, std::size_t,
                        NearestSegment*);

Kernel detect() {
  __builtin_cpu_init();
  return __builtin_cpu_supports("avx512f") ? nearest_avx512 : nearest_portable;
}

Kernel& active() {
  static Kernel k = detect();
  return k;
}

}  // namespace

void nearest_segments(const std::vector<Vec2>& points, const double* x, const double* y,
                      std::size_t n, NearestSegment* out) {
  active()(points, x, y, n, out);
}

const char* nearest_kernel_name() {
  return active() == nearest_avx512 ? "avx512" : "portable";
}

void force_nearest_kernel(const char* name) {
  const std::string k = name;
  if (k == "auto")
    active() = detect();
  else if (k == "portable")
    active() = nearest_portable;
  else if (k == "avx512" && __builtin_cpu_supports("avx512f"))
    active() = nearest_avx512;
  else
    throw InputError("nearest kernel = '" + k + "' is not available (avx512, portable, auto)");
}

}  // namespace tentacles
