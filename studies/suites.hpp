// Named scenario sets (--suite NAME), so that a comparison, a sweep or a default study speaks of
// "the tracks" or "the CommonRoad corpus" rather than of a list of files:
//   paper       the shipped scenarios (datasets/scenarios/);
//   tracks      the 25 TUMFTM tracks × 4 obstacle seeds, one lap each, target 15 m/s;
//   roads       200 generated roads spread over difficulty (generate --count);
//   gates       40 generated narrow gates at 6-15 m/s, the paper's gate claim at scale;
//   commonroad  every CommonRoad .xml under the data root's commonroad/.
// Generated suites are written into a folder; each file records its generator arguments.
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

namespace tentacles::studies {

using Paths = std::vector<std::filesystem::path>;

inline constexpr int kRoads = 200;  // roads in the roads suite
inline constexpr std::uint64_t kRoadsSeed = 1;
inline constexpr int kGates = 40;  // gates in the gates suite
inline constexpr std::uint64_t kGatesSeed = 1;

// The suite's scenario files, sorted; generated ones are written under `dir`/NAME/. Throws
// InputError for an unknown name or a missing dataset.
Paths suite_files(const std::string& name, const std::string& data_root,
                  const std::filesystem::path& dir);

// One lap of a TUMFTM track with 12 seeded obstacles at 15 m/s, written to `file` (the tracks
// suite and the default study's closed loop).
void write_track_lap(const std::filesystem::path& csv, std::uint64_t seed, const std::string& name,
                     const std::filesystem::path& file);

// The TUMFTM track CSVs of the data root, sorted.
Paths track_csvs(const std::string& data_root);
// Writes roads road_s<seed>_<index>.json, index 0 .. count−1, into dir (created): each road's
// difficulty drawn from the seed and its index and recorded, with the arguments, in the file's
// provenance. Returns the files in index order.
Paths write_road_suite(const std::filesystem::path& dir, std::uint64_t seed, int count);
// Writes gates narrow_gate_s<seed>_<index>.json the same way (the paper's gate conditions: constant
// speed, path_frame heading, accel_max 2).
Paths write_gate_suite(const std::filesystem::path& dir, std::uint64_t seed, int count);
// Every CommonRoad .xml under the data root's commonroad/, sorted.
Paths commonroad_files(const std::string& data_root);

}  // namespace tentacles::studies
