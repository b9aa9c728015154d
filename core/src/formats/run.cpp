#include "tentacles/formats/run.hpp"

#include "tentacles/formats/commonroad.hpp"
#include "tentacles/formats/commonroad_check.hpp"
#include "tentacles/formats/commonroad_costs.hpp"
#include "tentacles/formats/commonroad_vehicle.hpp"

namespace tentacles {

namespace {

// CommonRoad's verdict on the run's solution file, for a run of a CommonRoad vehicle.
void add_official_verdict(const Scenario& sc, const VehicleParams& v, RunMetrics& m,
                          const std::vector<TrajectoryRow>& rows) {
  if (!is_commonroad_vehicle(v)) return;
  record_verdict(check_states(sc, solution_states(rows, sc.commonroad->dt), v), m);
}

}  // namespace

void add_format_measures(const Scenario& sc, const SimConfig& cfg, RunResult& r) {
  if (!sc.commonroad) return;
  r.metrics.costs = commonroad_costs(sc, r.rows, cfg.vehicle);
  add_official_verdict(sc, cfg.vehicle, r.metrics, r.rows);
}

RunResult run_scenario(const Scenario& sc, const SimConfig& cfg,
                       std::shared_ptr<FanTables> tables) {
  RunResult r = simulate(sc, cfg, std::move(tables));
  add_format_measures(sc, cfg, r);
  return r;
}

}  // namespace tentacles
