// What a simulation run writes: metrics.json, trajectory.csv, snapshots.json and the plots.
#pragma once

#include <filesystem>
#include <nlohmann/json.hpp>

#include "tentacles/perception/grid.hpp"
#include "tentacles/sim/simulation.hpp"

namespace tentacles::studies {

nlohmann::json metrics_json(const RunMetrics& m);
// The metrics with the scenario, the resolved configuration and the provenance.
nlohmann::json run_json(const Scenario& s, const SimConfig& c, const RunResult& r);
// The run's world as its plots and viewer draw it (road edges, reference, lanes, map crop).
nlohmann::json world_json(const Scenario& s, const RunResult& r);
// Writes DIR/metrics.json, DIR/trajectory.csv, DIR/snapshots.json; with `plots`, also the PNGs.
void write_run(const std::filesystem::path& dir, const Scenario& s, const SimConfig& c,
               const RunResult& r, bool plots);
// A run's CommonRoad solution file, its provenance and configuration in a comment.
std::string solution_xml(const Scenario& s, const SimConfig& c, const RunResult& r,
                         const std::string& cost);
// Draws one plan like Fig. 10 (grid, fan, chosen tentacle and its zone, optional camera image);
// `returns`, where the grid came from a point cloud, holds its ground model and its returns
// {"ground_model", "points": [[x, y, class], ...]} in the vehicle frame (class: PointClass),
// drawn beside the grid.
void write_plan_figure(const std::filesystem::path& png, const OccupancyGrid& grid, const Fan& fan,
                       const Decision& d, const std::string& source, const std::string& camera,
                       const nlohmann::json& returns = nlohmann::json());

// Runs a plotting script of studies/plots with /usr/bin/python3; throws on failure.
void run_plot_script(const std::string& script, const std::vector<std::string>& args);

}  // namespace tentacles::studies
