// The nearest segment of a polyline to many points at once: nearest_on_segments (geometry.hpp)
// over every segment of an open polyline, a SIMD lane per point (AVX-512 where the CPU has it).
// Each lane performs the scalar function's operations in its order, so every result is the
// scalar one to the last bit (tests/test_nearest_batch.cpp); the trajectory critic asks this for
// a whole fan's criterion poses.
#pragma once

#include <cstddef>
#include <vector>

#include "tentacles/geometry.hpp"

namespace tentacles {

struct NearestSegment {
  std::size_t segment{0};  // as SegmentHit::segment
  double distance2{0.0};   // [m²] as SegmentHit::distance2: INFINITY when no segment has a length
};

// out[i] for the point (x[i], y[i]), i < n; `points` holds at least two points.
void nearest_segments(const std::vector<Vec2>& points, const double* x, const double* y,
                      std::size_t n, NearestSegment* out);

// Which kernel nearest_segments runs: "avx512" or "portable"; force_nearest_kernel("portable")
// makes it call nearest_on_segments point by point (tests), "auto" restores the choice.
const char* nearest_kernel_name();
void force_nearest_kernel(const char* name);

}  // namespace tentacles
