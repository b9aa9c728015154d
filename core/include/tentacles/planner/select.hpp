// The selector (§II-D): weights the critics' raw scores, picks the navigable tentacle with the
// smallest combined score, or falls back to braking along the tentacle whose first obstacle is
// farthest. Every tentacle's record keeps the raw and weighted scores (like nav2 DWB's critics).
#pragma once

#include <vector>

#include "tentacles/geometry/reference_path.hpp"
#include "tentacles/planner/classify.hpp"
#include "tentacles/planner/criteria.hpp"
#include "tentacles/planner/fan.hpp"
#include "tentacles/planner/planner_params.hpp"

namespace tentacles {

struct TentacleRecord {
  TentacleRecord() = default;
  // Every field, in order (score() builds its records in place with it).
  TentacleRecord(int index_, double sharpness_, bool navigable_,
                 std::optional<double> obstacle_distance_, bool leaves_grid_, double clearance_,
                 double curvature_, double trajectory_distance_, double trajectory_,
                 double weighted_clearance_, double weighted_curvature_,
                 double weighted_trajectory_, double combined_)
      : index(index_),
        sharpness(sharpness_),
        navigable(navigable_),
        obstacle_distance(obstacle_distance_),
        leaves_grid(leaves_grid_),
        clearance(clearance_),
        curvature(curvature_),
        trajectory_distance(trajectory_distance_),
        trajectory(trajectory_),
        weighted_clearance(weighted_clearance_),
        weighted_curvature(weighted_curvature_),
        weighted_trajectory(weighted_trajectory_),
        combined(combined_) {}

  int index{0};
  double sharpness{0.0};
  bool navigable{true};
  std::optional<double> obstacle_distance;
  bool leaves_grid{false};
  // Raw criteria.
  double clearance{0.0};
  double curvature{0.0};
  double trajectory_distance{0.0};  // V_dist [m], before normalisation
  double trajectory{0.0};           // V_trajectory, min–max normalised over the fan
  // Weighted terms and their sum.
  double weighted_clearance{0.0};
  double weighted_curvature{0.0};
  double weighted_trajectory{0.0};
  double combined{0.0};
};

struct Decision {
  int selected{-1};
  bool fallback{false};
  double deceleration{0.0};  // [m/s²] commanded when fallback, else 0
  bool deceleration_capped{false};
  std::vector<TentacleRecord> records;
  // The chosen tentacle's arc length to its first obstacle; none: free over its length.
  const std::optional<double>& chosen_free() const {
    return records[static_cast<std::size_t>(selected)].obstacle_distance;
  }
};

// The pose at which each tentacle meets the trajectory criterion: arc length min(Lc, length).
std::vector<Pose> criterion_poses(const Fan& fan);

// The critics' raw and weighted scores for every tentacle. `clearance`, when given, is a table of
// params.clearance_half_distance at the planner's sample step (the same values, looked up).
std::vector<TentacleRecord> score(const Fan& fan, const std::vector<Classification>& classes,
                                  const std::vector<Pose>& criterion_poses,
                                  const ReferencePath& reference, const PlannerParams& params,
                                  const ClearanceTable* clearance = nullptr);
// The navigable tentacle with the smallest combined score, or the fallback.
Decision select(std::vector<TentacleRecord> records, double speed, const PlannerParams& params);

Decision score_and_select(const Fan& fan, const std::vector<Classification>& classes,
                          const std::vector<Pose>& criterion_poses, const ReferencePath& reference,
                          const PlannerParams& params, const ClearanceTable* clearance = nullptr);

}  // namespace tentacles
