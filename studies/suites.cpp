#include "suites.hpp"

#include <algorithm>
#include <cstdio>

#include "scenario_gen.hpp"
#include "study_compare.hpp"
#include "tentacles/base/data_root.hpp"
#include "tentacles/base/error.hpp"
#include "tentacles/base/io.hpp"

namespace tentacles::studies {

namespace {

constexpr int kTrackObstacles = 12;
constexpr double kTrackSpeed = 15.0;  // [m/s]
constexpr int kTrackSeeds = 4;        // obstacle seeds per track

Paths files_with(const std::filesystem::path& root, const std::string& ext, bool recursive) {
  Paths out;
  if (!std::filesystem::is_directory(root)) throw InputError(root.string() + ": folder not found");
  auto take = [&](const std::filesystem::directory_entry& e) {
    if (e.path().extension() == ext) out.push_back(e.path());
  };
  if (recursive)
    for (const auto& e : std::filesystem::recursive_directory_iterator(root)) take(e);
  else
    for (const auto& e : std::filesystem::directory_iterator(root)) take(e);
  std::sort(out.begin(), out.end());
  return out;
}

}  // namespace

namespace {

// Writes files <prefix>_s<seed>_<index>.json, index 0 .. count−1, into dir (created): make(i, name)
// gives file i's scenario JSON, with `difficulty` of index i recorded in its provenance.
template <class Make>
Paths write_indexed(const std::filesystem::path& dir, const char* prefix, std::uint64_t seed,
                    int count, Make&& make) {
  std::filesystem::create_directories(dir);
  Paths out;
  for (int i = 0; i < count; ++i) {
    char name[64];
    std::snprintf(name, sizeof name, "%s_s%llu_%04d", prefix, static_cast<unsigned long long>(seed),
                  i);
    out.push_back(dir / (std::string(name) + ".json"));
    write_file_atomic(out.back(), make(i, std::string(name)).dump(1) + "\n");
  }
  return out;
}

nlohmann::json suite_generator(const char* generator, std::uint64_t seed, int count, int index,
                               nlohmann::json difficulty) {
  return {{"generator", generator},
          {"seed", seed},
          {"count", count},
          {"index", index},
          {"difficulty", std::move(difficulty)}};
}

}  // namespace

Paths write_road_suite(const std::filesystem::path& dir, std::uint64_t seed, int count) {
  return write_indexed(dir, "road", seed, count, [&](int i, const std::string& name) {
    const RoadDifficulty d = road_difficulty(seed, i);
    return generated_scenario_json(suite_road_scenario(d, name),
                                   suite_generator("road_suite", seed, count, i, to_json(d)));
  });
}

Paths write_gate_suite(const std::filesystem::path& dir, std::uint64_t seed, int count) {
  return write_indexed(dir, "narrow_gate", seed, count, [&](int i, const std::string& name) {
    const GateDifficulty g = gate_difficulty(seed, i);
    nlohmann::json j = generated_scenario_json(
        suite_gate_scenario(g, name), suite_generator("gate_suite", seed, count, i, to_json(g)));
    // The paper's gate runs: constant speed, its own reference, the tentacle along the body axis,
    // their vehicle (no longitudinal lag).
    j["speed_policy"] = {{"mode", "constant"}};
    j["reference_offset"] = {{"mode", "none"}};
    j["controller"] = {{"path_frame", "heading"}};
    j["vehicle"] = {{"accel_max", 2.0}, {"accel_time_constant", 0.0}};
    return j;
  });
}

Paths track_csvs(const std::string& data_root) {
  return files_with(dataset_path("racetracks/tracks", data_root), ".csv", false);
}

Paths commonroad_files(const std::string& data_root) {
  return files_with(dataset_path("commonroad", data_root), ".xml", true);
}

void write_track_lap(const std::filesystem::path& csv, std::uint64_t seed, const std::string& name,
                     const std::filesystem::path& file) {
  const std::string ref = "racetracks/tracks/" + csv.stem().string() + ".csv";
  const Scenario sc = track_scenario(csv, name, kTrackObstacles, seed, kTrackSpeed, 0.0);
  const nlohmann::json generator = {{"generator", "track"},         {"track", ref},
                                    {"obstacles", kTrackObstacles}, {"seed", seed},
                                    {"speed", kTrackSpeed},         {"duration", 0.0}};
  write_file_atomic(file, generated_scenario_json(sc, generator, ref).dump(1) + "\n");
}

Paths suite_files(const std::string& name, const std::string& data_root,
                  const std::filesystem::path& dir) {
  if (name == "paper")
    return scenario_list(std::string(TENTACLES_SOURCE_DIR) + "/datasets/scenarios");
  if (name == "commonroad") return commonroad_files(data_root);
  if (name == "roads") return write_road_suite(dir / "roads", kRoadsSeed, kRoads);
  if (name == "gates") return write_gate_suite(dir / "gates", kGatesSeed, kGates);
  if (name == "tracks") {
    Paths out;
    for (const auto& csv : track_csvs(data_root))
      for (int seed = 1; seed <= kTrackSeeds; ++seed) {
        const std::string lap = csv.stem().string() + "_seed" + std::to_string(seed);
        out.push_back(dir / "tracks" / (lap + ".json"));
        write_track_lap(csv, static_cast<std::uint64_t>(seed), csv.stem().string(), out.back());
      }
    return out;
  }
  throw InputError("suite = '" + name + "': not a suite (paper, tracks, roads, gates, commonroad)");
}

}  // namespace tentacles::studies
