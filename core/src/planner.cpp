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

Decision plan_reference(const Fan& fan, const BitGrid& grid, const ReferencePath& reference,
                        const PlannerParams& params) {
  validate(params);
  const std::vector<SampledPath> samples = sample_fan(fan, params.sample_step);
  const std::vector<Classification> classes =
      classify_reference(samples, fan.dc, fan.collision_distance, grid);
  return score_and_select(fan, classes, reference, params);
}

}  // namespace tentacles
