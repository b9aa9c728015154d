#include "tentacles/formats/run.hpp"

#include "tentacles/formats/commonroad.hpp"
#include "tentacles/formats/commonroad_check.hpp"
#include "tentacles/formats/commonroad_costs.hpp"
#include "tentacles/formats/commonroad_vehicle.hpp"

namespace tentacles {

namespace {

// CommonRoad's verdict on the run's solution file, for a run of a CommonRoad vehicle: against
// the recorded obstacles, or with reactive traffic against the obstacles as they drove (as
// CommonRoad's interactive benchmarks judge a run against its SUMO traffic).
void add_official_verdict(const Scenario& sc, const VehicleParams& v, const RunResult& r,
                          RunMetrics& m) {
  if (!is_commonroad_vehicle(v)) return;
  const std::vector<KsSolutionState> states = solution_states(r.rows, sc.commonroad->dt);
  if (r.traffic.empty()) return record_verdict(check_states(sc, states, v), m);
  Scenario driven = sc;
  driven.world.obstacles = r.traffic;
  record_verdict(check_states(driven, states, v), m);
}

}  // namespace

void add_format_measures(const Scenario& sc, const SimConfig& cfg, RunResult& r) {
  if (!sc.commonroad) return;
  r.metrics.costs = commonroad_costs(sc, r.rows, cfg.vehicle);
  add_official_verdict(sc, cfg.vehicle, r, r.metrics);
}

RunResult run_scenario(const Scenario& sc, const SimConfig& cfg,
                       std::shared_ptr<FanTables> tables) {
  RunResult r = simulate(sc, cfg, std::move(tables));
  add_format_measures(sc, cfg, r);
  return r;
}

}  // namespace tentacles
