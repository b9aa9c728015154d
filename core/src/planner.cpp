#include "tentacles/planner.hpp"

#include "tentacles/error.hpp"

namespace tentacles {

Engine parse_engine(const std::string& name) {
  if (name == "reference") return Engine::reference;
  if (name == "scalar") return Engine::scalar;
  if (name == "fast") return Engine::fast;
  throw InputError("engine = '" + name + "' is not one of reference, scalar, fast");
}

std::string to_string(Engine engine) {
  switch (engine) {
    case Engine::reference:
      return "reference";
    case Engine::scalar:
      return "scalar";
    case Engine::fast:
      return "fast";
  }
  return "?";
}

OffBin parse_off_bin(const std::string& name) {
  if (name == "exact") return OffBin::exact;
  if (name == "nearest") return OffBin::nearest;
  throw InputError("off-bin = '" + name + "' is not one of exact, nearest");
}

std::string to_string(OffBin off_bin) {
  return off_bin == OffBin::exact ? "exact" : "nearest";
}

Decision plan_reference(const Fan& fan, const BitGrid& grid, const ReferencePath& reference,
                        const PlannerParams& params) {
  const std::vector<SampledPath> samples = sample_fan(fan, params.sample_step);
  const std::vector<Classification> classes =
      classify_reference(samples, fan.dc, fan.collision_distance, grid);
  return score_and_select(fan, classes, criterion_poses(fan), reference, params);
}

Planner::Planner(Family family, const FanParams& fan, const PlannerParams& params,
                 const GridSpec& grid, const EngineConfig& engine,
                 std::shared_ptr<FanTables> tables)
    : family_(family),
      fan_params_(fan),
      params_(params),
      grid_(grid),
      engine_(engine),
      tables_(std::move(tables)) {
  validate(fan);
  validate(params);
  validate(grid);
  if (engine.threads < 1 || engine.threads > 64)
    fail_value("threads", engine.threads, "must be in [1, 64]");
  if (engine_.engine != Engine::reference && !tables_)
    tables_ = std::make_shared<FanTables>(family, fan, params.sample_step, grid, engine.bins);
}

Decision Planner::plan(const BitGrid& grid, double speed, double steer,
                       const ReferencePath& reference) {
  if (engine_.engine == Engine::reference) {
    exact_fan_ = make_fan(family_, fan_params_, speed, steer);
    fan_ = &exact_fan_;
    on_bin_ = false;
    return plan_reference(exact_fan_, grid, reference, params_);
  }
  if (grid.spec.nx != grid_.nx || grid.spec.ny != grid_.ny ||
      grid.spec.resolution != grid_.resolution || grid.spec.origin_x != grid_.origin_x ||
      grid.spec.origin_y != grid_.origin_y)
    throw InputError("grid geometry differs from the one the planner's tables were built for");
  validate_state(fan_params_, speed, steer);
  const int k = tables_->nearest_speed(speed), m = tables_->nearest_steer(steer);
  on_bin_ = tables_->speed_at(k) == speed && tables_->steer_at(m) == steer;
  if (!on_bin_ && engine_.off_bin == OffBin::exact) {
    // Off-bin, exact: the state's own fan, classified directly (a zone table of its own would
    // cost more to build than the reference classification does to run).
    exact_fan_ = make_fan(family_, fan_params_, speed, steer);
    fan_ = &exact_fan_;
    return plan_reference(exact_fan_, grid, reference, params_);
  }
  const FanTables::Bin b = tables_->bin(k, m);
  fan_ = b.fan;
  const std::vector<Classification> classes =
      engine_.engine == Engine::scalar ? classify_table_scalar(b.view, *b.fan, grid)
                                       : classify_table_fast(b.view, *b.fan, grid, engine_.threads);
  return score_and_select(*b.fan, classes, *b.poses, reference, params_);
}

}  // namespace tentacles
