#include "tentacles/formats/run.hpp"

#include "tentacles/formats/commonroad_costs.hpp"

namespace tentacles {

void add_format_measures(const Scenario& sc, const SimConfig& cfg, RunResult& r) {
  if (sc.commonroad) r.metrics.costs = commonroad_costs(sc, r.rows, cfg.vehicle);
}

RunResult run_scenario(const Scenario& sc, const SimConfig& cfg,
                       std::shared_ptr<FanTables> tables) {
  RunResult r = simulate(sc, cfg, std::move(tables));
  add_format_measures(sc, cfg, r);
  return r;
}

}  // namespace tentacles
