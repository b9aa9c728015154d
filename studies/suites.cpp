#include "suites.hpp"

#include <algorithm>
#include <cstdio>

#include "scenario_gen.hpp"
#include "study_compare.hpp"
#include "tentacles/data_root.hpp"
#include "tentacles/error.hpp"
#include "tentacles/io.hpp"

namespace tentacles::studies {

namespace {

constexpr int kTrackObstacles = 12;
constexpr double kTrackSpeed = 15.0;  // [m/s]
constexpr int kTrackSeeds = 4;        // obstacle seeds per track
constexpr int kRoads = 200;           // roads in the roads suite
constexpr std::uint64_t kRoadsSeed = 1;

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

Paths write_road_suite(const std::filesystem::path& dir, std::uint64_t seed, int count) {
  std::filesystem::create_directories(dir);
  Paths out;
  for (int i = 0; i < count; ++i) {
    const RoadDifficulty d = road_difficulty(seed, i);
    char name[64];
    std::snprintf(name, sizeof name, "road_s%llu_%04d", static_cast<unsigned long long>(seed), i);
    const std::filesystem::path f = dir / (std::string(name) + ".json");
    const nlohmann::json generator = {{"generator", "road_suite"},
                                      {"seed", seed},
                                      {"count", count},
                                      {"index", i},
                                      {"difficulty", to_json(d)}};
    write_file_atomic(
        f, generated_scenario_json(suite_road_scenario(d, name), generator).dump(1) + "\n");
    out.push_back(f);
  }
  return out;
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
  throw InputError("suite = '" + name + "': not a suite (paper, tracks, roads, commonroad)");
}

}  // namespace tentacles::studies
