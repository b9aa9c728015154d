// Keeping the reference current (stage 2 and 5 of the loop, simulation.hpp): where the vehicle is
// along the world-frame reference, searched from the last projection, and the piece of the
// reference around it, in the vehicle frame, that the planner's trajectory critic reads.
#pragma once

#include <cstddef>

#include "tentacles/geometry/geometry.hpp"
#include "tentacles/geometry/reference_path.hpp"

namespace tentacles {

class ReferenceTracker {
 public:
  ReferenceTracker(const ReferencePath& reference, bool closed);

  double length() const { return line_.length(); }  // [m], with the closing segment
  // The projection of p, searched within kWindow segments of the last one (everywhere the first
  // time); it becomes the new hint.
  Polyline::Projection project(const Vec2& p);
  // The reference from `behind` metres before the last projection's segment start to the first
  // vertex more than `ahead` metres after it, in the frame of `pose`, wrapping on a closed
  // reference.
  ReferencePath local_window(const Pose2& pose, double behind, double ahead) const;

  static constexpr std::size_t kWindow = 60;  // segments searched on either side of the hint

 private:
  Polyline line_;
  std::size_t index_{0};  // segment of the last projection
  bool initialised_{false};
};

}  // namespace tentacles
