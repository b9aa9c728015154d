// Stage 2a of the loop (simulation.hpp): the reference moved sideways around what blocks it, a
// behaviour the closed loop adds around the paper's planner and shares between every family.
//
// The paper's planner leaves the reference only once an obstacle lies within Lc of its
// tentacles. At speed Lc is shorter than what one clothoid needs to pass a car-sized block, so
// the car brakes into it. With mode "avoid", an obstacle ahead on the reference that stands or
// comes toward the car, within a tentacle length (oncoming traffic: from where it will be
// `horizon` s later), moves the reference by the least offset whose corridor (the zone's
// half-width dc either side) is free in the grid from 3 m ahead to a tentacle length; the
// reference criterion then leads the fan around it early. The offset is held while the
// reference stays blocked and the corridor free. Every family runs it with its own dc.
#pragma once

#include <string>

#include "tentacles/agent/observation.hpp"
#include "tentacles/base/field_table.hpp"
#include "tentacles/geometry/reference_path.hpp"
#include "tentacles/perception/grid.hpp"

namespace tentacles {

// The reference as given (the paper's), or moved around what blocks it.
enum class OffsetMode { none, avoid };
template <>
struct EnumNames<OffsetMode> {
  static constexpr std::array<const char*, 2> names{"none", "avoid"};
};

struct OffsetParams {
  OffsetMode mode{OffsetMode::avoid};  // "avoid" (the default); "none": the reference as given, the
                                       // paper's (its reproduction scenarios state it)
  double max_offset{4.0};              // [m] on either side
  double offset_step{0.25};            // [m] between the offsets tried
  double sample_step{0.5};             // [m] along a corridor
  double closing_speed{0.5};  // [m/s] an obstacle slower than this along the reference blocks it
  double horizon{6.0};        // [s] oncoming traffic blocks from where it will be by then
};

const FieldTable<OffsetParams>& offset_fields();  // field_table.hpp
void validate(const OffsetParams& p);

class ReferenceOffset {
 public:
  explicit ReferenceOffset(const OffsetParams& p) : p_(p), avoid_(p.mode == OffsetMode::avoid) {}

  // The local reference (car frame) shifted by the offset chosen now: the objects observed
  // tell whether something blocks the reference ahead, the packed grid (filled inside
  // `region`) where the car fits. dc [m] is the zone's half-width, look_ahead [m] the tentacle
  // length.
  ReferencePath apply(const ReferencePath& local, const BitGrid& grid, const CellBox& region,
                      const std::vector<ObservedObject>& objects, const Pose2& pose, double dc,
                      double look_ahead);
  double offset() const { return offset_; }  // [m] positive to the left; 0: none

 private:
  OffsetParams p_;
  bool avoid_;
  double offset_{0.0};
};

}  // namespace tentacles
