#include "study_engine.hpp"

#include <cstdio>

#include "tentacles/base/io.hpp"
#include "tentacles/base/provenance.hpp"
#include "tentacles/base/simd.hpp"
#include "tentacles/formats/json_io.hpp"
#include "tentacles/geometry/reference_path.hpp"
#include "tentacles/planner/classify.hpp"
#include "tentacles/planner/fan_tables.hpp"
#include "tentacles/planner/planner_params.hpp"

namespace tentacles::studies {

double binned_fan_error(const FanParams& params, double speed, double steer, double bin_speed,
                        double bin_steer) {
  const Fan exact = make_fan(Family::clothoid, params, speed, steer);
  const Fan binned = make_fan(Family::clothoid, params, bin_speed, bin_steer);
  double worst = 0.0;
  for (std::size_t i = 0; i < exact.tentacles.size(); ++i) {
    const SampledPath e = sample(exact.tentacles[i].path, 0.25);
    const SampledPath b = sample(binned.tentacles[i].path, 0.25);
    ReferencePath poly;
    for (std::size_t k = 0; k < b.size(); ++k) poly.points.push_back({b.x[k], b.y[k]});
    for (std::size_t k = 0; k < e.size(); ++k)
      worst = std::max(worst, poly.nearest({e.x[k], e.y[k]}).distance);
  }
  return worst;
}

std::string run_engine_study(const std::filesystem::path& dir, const FanParams& params) {
  const PlannerParams planner;
  const BinSpec bins;
  FanTables tables(Family::clothoid, params, planner.sample_step, GridSpec::paper_simulation(),
                   bins);
  const double build_s = tables.build_all(2);
  const FanTables::Memory mem = tables.memory();

  // Off-bin states halfway between bin centres, where the nearest bin is farthest.
  nlohmann::json errors = nlohmann::json::array();
  std::string md =
      "| v [m/s] | δ0 [rad] | nearest bin (v, δ0) | largest lateral deviation [m] "
      "|\n|---:|---:|---|---:|\n";
  double worst = 0.0;
  for (const double v : {1.25, 3.25, 6.25, 10.25, 14.75})
    for (const double steer : {0.01, 0.21, 0.49}) {
      const int k = tables.nearest_speed(v), m = tables.nearest_steer(steer);
      const double err = binned_fan_error(params, v, steer, tables.speed_at(k), tables.steer_at(m));
      worst = std::max(worst, err);
      errors.push_back({{"speed", v},
                        {"steer", steer},
                        {"bin_speed", tables.speed_at(k)},
                        {"bin_steer", tables.steer_at(m)},
                        {"max_lateral_deviation", err}});
      char line[200];
      std::snprintf(line, sizeof line, "| %.2f | %.3f | (%.2f, %.3f) | %.3f |\n", v, steer,
                    tables.speed_at(k), tables.steer_at(m), err);
      md += line;
    }
  const nlohmann::json config = {{"fan", fan_params_json(params)},
                                 {"planner", planner_params_json(planner)},
                                 {"bins",
                                  {{"speed_step", bins.speed_step},
                                   {"speed_max", bins.speed_max},
                                   {"steer_step", bins.steer_step}}},
                                 {"grid", {{"nx", 800}, {"ny", 800}, {"resolution", 0.25}}}};
  nlohmann::json out = {{"provenance", provenance(2, 0, config)},
                        {"tables",
                         {{"bins", tables.built_tables()},
                          {"speed_bins", tables.speed_bins()},
                          {"steer_bins", tables.steer_bins()},
                          {"mirrored", tables.mirrored()},
                          {"bytes", tables.bytes()},
                          {"bytes_runs", mem.runs},
                          {"bytes_offsets", mem.offsets},
                          {"bytes_chunks", mem.chunks},
                          {"bytes_unions", mem.unions},
                          {"bytes_fans", mem.fans},
                          {"build_seconds", build_s},
                          {"simd_level", to_string(simd_level())}}},
                        {"off_bin_policy_default", "exact"},
                        {"nearest_bin_errors", errors},
                        {"nearest_bin_worst", worst}};
  write_file_atomic(dir / "tables.json", out.dump(1) + "\n");
  char head[1024];
  std::snprintf(head, sizeof head,
                "Tables for the default bins (%d speed x %d steering bins, 800 x 800 grid): %.1f "
                "MB, built in %.2f s "
                "on 2 threads (timing varies run to run).\n\nThe default off-bin policy is `exact` "
                "(zero geometric "
                "error: an off-bin state gets its exact fan, classified as the reference engine "
                "does). With `--off-bin nearest` "
                "the planner uses the nearest bin's fan; its largest lateral deviation from the "
                "exact fan:\n\n",
                tables.speed_bins(), tables.steer_bins(), static_cast<double>(tables.bytes()) / 1e6,
                build_s);
  return std::string(head) + md;
}

}  // namespace tentacles::studies
