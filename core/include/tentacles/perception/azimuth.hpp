// The bearing of a point in [0, 2π), from a polynomial arctangent: the sensor stages bin tens of
// thousands of points and every grid cell by bearing, where std::atan2 would cost more than the
// binning. One function serves points and cells, so a point and a cell at the same bearing fall
// in the same bin.
#pragma once

#include <numbers>

namespace tentacles {

// |error| < 3e-7 rad against std::atan2: atan(t) = t·P(t²) on [0, 1], least-squares fitted on
// Chebyshev nodes, then unfolded to the other octants. Branch-free, so loops over it vectorise.
inline float azimuth(float x, float y) {
  const float ax = x < 0 ? -x : x, ay = y < 0 ? -y : y;
  const float hi = ax > ay ? ax : ay, lo = ax > ay ? ay : ax;
  // At the origin lo = 0: dividing by 1 gives 0 without a branch (a guarded division is one).
  const float t = lo / (hi > 0 ? hi : 1.0f), s = t * t;
  float a = 0.006658075f;
  for (const float c :
       {-0.033104607f, 0.078999096f, -0.131958620f, 0.197968814f, -0.333160008f, 0.999995623f})
    a = a * s + c;
  a *= t;  // atan(lo / hi) in [0, π/4]
  constexpr float pi = std::numbers::pi_v<float>;
  a = ay > ax ? 0.5f * pi - a : a;                    // first quadrant
  a = x < 0 ? pi - a : a;                             // upper half plane
  return y < 0 ? (a > 0 ? 2.0f * pi - a : 0.0f) : a;  // [0, 2π)
}

}  // namespace tentacles
