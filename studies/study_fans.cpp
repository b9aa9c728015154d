#include "study_fans.hpp"

#include <cstdio>

#include "tentacles/base/io.hpp"
#include "tentacles/base/provenance.hpp"
#include "tentacles/formats/json_io.hpp"

namespace tentacles::studies {

std::string run_fan_study(const std::filesystem::path& dir, const FanParams& params) {
  const nlohmann::json config = {{"fan", fan_params_json(params)}};

  // Fig. 3 of the paper: v = 6 and 10 m/s, δ0 = 0.1 and 0.3 rad.
  nlohmann::json panels = nlohmann::json::array();
  for (const double v : {6.0, 10.0})
    for (const double steer : {0.1, 0.3})
      for (const Family family : {Family::clothoid, Family::circular})
        panels.push_back(fan_json(make_fan(family, params, v, steer), params, 1.0));
  nlohmann::json fans = {{"provenance", provenance(1, 0, config)}, {"panels", panels}};
  write_file_atomic(dir / "fans.json", fans.dump() + "\n");

  nlohmann::json rows = nlohmann::json::array();
  std::string md =
      "| v [m/s] | L [m] | Lc [m] | κmax [1/m] | dc clothoid [m] | dc circular [m] |\n"
      "|---:|---:|---:|---:|---:|---:|\n";
  for (int v = 0; v <= 15; ++v) {
    const Fan c = make_fan(Family::clothoid, params, v, 0.0);
    const Fan r = make_fan(Family::circular, params, v, 0.0);
    rows.push_back({{"speed", v},
                    {"length", c.length},
                    {"collision_distance", c.collision_distance},
                    {"kappa_max", c.kappa_max},
                    {"dc_clothoid", c.dc},
                    {"dc_circular", r.dc}});
    char line[160];
    std::snprintf(line, sizeof line, "| %d | %.2f | %.2f | %.4f | %.3f | %.3f |\n", v, c.length,
                  c.collision_distance, c.kappa_max, c.dc, r.dc);
    md += line;
  }
  write_file_atomic(
      dir / "fan_table.json",
      nlohmann::json{{"provenance", provenance(1, 0, config)}, {"rows", rows}}.dump(1) + "\n");
  const BuildInfo b = build_info();
  write_file_atomic(dir / "fan_table.md", "# Fan quantities at 0-15 m/s\n\ngit " + b.git_sha +
                                              ", " + b.build_type + ", " + b.compiler + ", " +
                                              b.cpu + "\n\n" + md);
  return md;
}

}  // namespace tentacles::studies
