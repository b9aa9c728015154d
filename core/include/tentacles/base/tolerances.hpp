// Named tolerances, shared by the code and its tests.
#pragma once

namespace tentacles {

// A sample that falls within this of a tentacle's end is the end itself [m].
inline constexpr double kArcLengthEps = 1e-9;
// Largest change of heading a single Gauss-Legendre panel integrates [rad]; with 10 nodes the
// quadrature error at 0.5 rad is far below double precision.
inline constexpr double kPanelMaxTurn = 0.5;
// Combined scores closer than this are a tie (broken by |sharpness|, then index).
inline constexpr double kScoreTieEps = 1e-12;
// Sharpnesses closer than this are equal for tie-breaking [1/m²]: mirrored tentacles i and
// count−1−i differ by rounding only.
inline constexpr double kSharpnessTieEps = 1e-12;
// Clothoid positions agree with the high-precision reference to this [m] over 100 m.
inline constexpr double kClothoidPositionTol = 1e-9;

}  // namespace tentacles
