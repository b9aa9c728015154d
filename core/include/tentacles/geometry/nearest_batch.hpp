// Nearest-segment searches in SIMD (AVX-512 where the CPU has it), each lane performing
// nearest_on_segments_reference's operations in its order, so that every result is the
// reference's to the last bit (tests/test_critics.cpp):
// - many points against every segment of an open polyline, a lane per point (the trajectory
//   critic's criterion poses of a whole fan);
// - one point against a long range of segments, eight segments at a time (nearest_on_segments:
//   the tracked tentacle, the reference window).
#pragma once

#include <cstddef>
#include <vector>

#include "tentacles/geometry/geometry.hpp"

namespace tentacles {

struct NearestSegment {
  std::size_t segment{0};  // as SegmentHit::segment
  double distance2{0.0};   // [m²] as SegmentHit::distance2: INFINITY when no segment has a length
};

// out[i] for the point (x[i], y[i]), i < n; `points` holds at least two points.
void nearest_segments(const std::vector<Vec2>& points, const double* x, const double* y,
                      std::size_t n, NearestSegment* out);

// One point: the first segment of the range at the least distance, as the reference finds it.
SegmentHit nearest_on_segments_simd(const std::vector<Vec2>& points, const Vec2& p,
                                    const SegmentRange& range);
// Whether nearest_segments and nearest_on_segments use it: at the avx512 level and above
// (simd.hpp); below it both run nearest_on_segments_reference.
bool simd_segment_search();

}  // namespace tentacles
