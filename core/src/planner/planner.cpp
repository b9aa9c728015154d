#include "tentacles/planner/planner.hpp"

#include "tentacles/base/error.hpp"

namespace tentacles {

namespace {

// The reference engine on a fan already sampled every params.sample_step.
Decision plan_sampled(const Fan& fan, const std::vector<SampledPath>& samples, const BitGrid& grid,
                      const ReferencePath& reference, const PlannerParams& params,
                      const ClearanceTable* clearance = nullptr) {
  const std::vector<Classification> classes =
      classify_reference(samples, fan.dc, fan.collision_distance, grid);
  return score_and_select(fan, classes, criterion_poses(fan), reference, params, clearance);
}

// The planner's clearance lookup, its parameters validated first.
ClearanceTable clearance_table(const FanParams& fan, const PlannerParams& params) {
  validate(fan);
  validate(params);
  return {params.clearance_half_distance, params.sample_step, tentacle_length(fan, fan.speed_max)};
}

}  // namespace

Decision plan_reference(const Fan& fan, const BitGrid& grid, const ReferencePath& reference,
                        const PlannerParams& params) {
  return plan_sampled(fan, sample_fan(fan, params.sample_step), grid, reference, params);
}

Planner::Planner(Family family, const FanParams& fan, const PlannerParams& params,
                 const GridSpec& grid, const EngineConfig& engine,
                 std::shared_ptr<FanTables> tables)
    : family_(family),
      fan_params_(fan),
      params_(params),
      grid_(grid),
      engine_(engine),
      tables_(std::move(tables)),
      clearance_(clearance_table(fan, params)) {
  validate(grid);
  if (engine.threads < 1 || engine.threads > 64)
    fail_value("threads", engine.threads, "must be in [1, 64]");
  if (tables_) {  // tables of another grid would classify the wrong cells
    const GridSpec& t = tables_->grid();
    if (t.nx != grid.nx || t.ny != grid.ny || t.resolution != grid.resolution ||
        t.origin_x != grid.origin_x || t.origin_y != grid.origin_y)
      throw std::invalid_argument("Planner: the zone tables are of another grid");
  }
  if (engine_.engine != Engine::reference && !tables_)
    tables_ = std::make_shared<FanTables>(family, fan, params.sample_step, grid, engine.bins);
}

std::optional<std::pair<int, int>> Planner::table_bin(double speed, double steer) const {
  if (engine_.engine == Engine::reference) return std::nullopt;
  validate_state(fan_params_, speed, steer);
  const int k = tables_->nearest_speed(speed), m = tables_->nearest_steer(steer);
  const bool on_bin = tables_->speed_at(k) == speed && tables_->steer_at(m) == steer;
  // Off-bin, exact: the state's own fan, classified directly (a zone table of its own would cost
  // more to build than the reference classification does to run).
  if (!on_bin && engine_.off_bin == OffBin::exact) return std::nullopt;
  return std::pair{k, m};
}

const Fan& Planner::exact_fan(double speed, double steer) {
  if (!exact_valid_ || exact_speed_ != speed || exact_steer_ != steer) {
    exact_fan_ = make_fan(family_, fan_params_, speed, steer);
    exact_samples_ = sample_fan(exact_fan_, params_.sample_step);
    exact_valid_ = true;
    exact_speed_ = speed;
    exact_steer_ = steer;
  }
  return exact_fan_;
}

CellBox Planner::reach(double speed, double steer) {
  if (const auto km = table_bin(speed, steer))
    return tables_->bin(km->first, km->second).view.reach(grid_);
  const double dc = exact_fan(speed, steer).dc;  // builds and samples the fan when new
  return sampled_reach(exact_samples_, dc, grid_);
}

Decision Planner::plan(const BitGrid& grid, double speed, double steer,
                       const ReferencePath& reference) {
  if (engine_.engine != Engine::reference &&
      (grid.spec.nx != grid_.nx || grid.spec.ny != grid_.ny ||
       grid.spec.resolution != grid_.resolution || grid.spec.origin_x != grid_.origin_x ||
       grid.spec.origin_y != grid_.origin_y))
    throw InputError("grid geometry differs from the one the planner's tables were built for");
  const auto km = table_bin(speed, steer);
  if (!km) {
    fan_ = &exact_fan(speed, steer);
    on_bin_ = false;  // the reference engine, or a state between bins
    return plan_sampled(*fan_, exact_samples_, grid, reference, params_, &clearance_);
  }
  const auto [k, m] = *km;
  on_bin_ = tables_->speed_at(k) == speed && tables_->steer_at(m) == steer;
  const FanTables::Bin b = tables_->bin(k, m);
  fan_ = b.fan;
  const std::vector<Classification> classes =
      engine_.engine == Engine::scalar ? classify_table_scalar(b.view, *b.fan, grid)
                                       : classify_table_fast(b.view, *b.fan, grid, engine_.threads);
  return score_and_select(*b.fan, classes, *b.poses, reference, params_, &clearance_);
}

}  // namespace tentacles
