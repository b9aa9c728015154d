// Ground segmentation judged per point against SemanticKITTI's labels (Behley et al., ICCV 2019),
// as the Patchwork papers judge theirs (Lim et al., RA-L 2021; Lee et al., RA-L 2022), or by a
// stricter protocol that counts only the road surface as ground. The protocol changes the score,
// so every result names it.
#pragma once

#include <cstdint>
#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "tentacles/base/enum_table.hpp"
#include "tentacles/perception/ground.hpp"

namespace tentacles::studies {

// patchwork: road 40, parking 44, sidewalk 48, other-ground 49, lane-marking 60, terrain 72, and
// vegetation 70 below z = -1.3 m in the sensor frame; strict: the first five only.
enum class GroundProtocol { patchwork, strict };
}  // namespace tentacles::studies
namespace tentacles {
template <>
struct EnumNames<studies::GroundProtocol> {
  static constexpr std::array<const char*, 2> names{"patchwork", "strict"};
};
}  // namespace tentacles
namespace tentacles::studies {

inline constexpr float kVegetationGroundZ = -1.3f;  // [m] the Patchwork protocol's vegetation cut

// SemanticKITTI's semantic class of each point: the lower 16 bits of each little-endian uint32 of
// a .label file (the upper 16 are the instance), which must hold exactly `points` of them.
std::vector<std::uint16_t> read_semantic_labels(const std::filesystem::path& path,
                                                std::size_t points);
// SemanticKITTI's name of a class ("road"), or "class N" for one its table does not name.
std::string semantic_name(std::uint16_t semantic);

// What a label says of a point: ground, not ground, or nothing (0 unlabeled, 1 outlier).
enum class GroundTruth : std::uint8_t { ground, other, ignored };
GroundTruth ground_truth(std::uint16_t semantic, float z, GroundProtocol protocol);

struct ClassCount {
  std::size_t points{0}, as_ground{0};  // labelled so; of them, segmented as ground
};

// Ground is the positive class: a point segmented ground and labelled ground is a true positive.
struct GroundScore {
  std::size_t tp{0}, fp{0}, fn{0}, tn{0}, ignored{0};
  std::map<std::uint16_t, ClassCount> classes;  // by SemanticKITTI class, ignored ones too
  double precision() const;                     // [%]
  double recall() const;                        // [%]
  double f1() const;                            // [%]
  void add(const GroundScore& other);
};

// Each point's ground truth by `protocol`, from its label and its z as recorded.
std::vector<GroundTruth> label_truth(const std::vector<std::uint16_t>& semantic,
                                     const std::vector<float>& z, GroundProtocol protocol);
GroundScore score_ground(const std::vector<std::uint16_t>& semantic,
                         const std::vector<GroundTruth>& truth,
                         const std::vector<PointClass>& segmented);

// The planner's view of the same frame: the straight tentacle of the clothoid fan at 3 m/s on the
// grid the model gives, and whether the labels leave its zone free (no point labelled other than
// ground between obstacle_min_height and obstacle_max_height above the labelled ground, within
// dc of the tentacle before Lc). Where they do, the grid must leave the tentacle navigable.
struct CorridorCheck {
  double speed{3.0};                  // [m/s]
  double length{0}, half_width{0};    // [m] Lc and dc of the straight tentacle
  std::size_t labelled_obstacles{0};  // points the labels put in its zone as obstacles
  bool navigable{false};              // on the model's grid
  bool labelled_free() const { return labelled_obstacles == 0; }
  bool agrees() const { return navigable || !labelled_free(); }
};
CorridorCheck check_corridor(const PointCloud& cloud, const std::vector<GroundTruth>& truth,
                             const CloudParams& p);

struct FrameEval {
  std::filesystem::path cloud, labels;
  std::size_t points{0};
  GroundScore score;
  std::vector<double> micros;  // segment_ground's time, one per repeat [µs]
  CorridorCheck corridor;
};
// One frame: its score, `repeats` timed segmentations on this thread, and the corridor check. With
// `pitch` [deg], the model sees the scan turned about the sensor's y axis (positive: the ground
// ahead rises, as before an uphill road), a test of how a model holds on slopes; the labels, and
// the Patchwork protocol's vegetation cut, stay those of the scan as recorded.
FrameEval evaluate_frame(const std::filesystem::path& cloud, const std::filesystem::path& labels,
                         const CloudParams& p, GroundProtocol protocol, int repeats,
                         double pitch = 0.0);
// The scan turned by `degrees` about the sensor's y axis.
PointCloud pitched(PointCloud cloud, double degrees);

// The frame pairs (scan, labels) of a --cloud and a --labels argument: two files, or two folders
// whose .bin and .label files pair by name (labels defaults to the cloud folder itself, or, in
// SemanticKITTI's layout, its velodyne/ folder's sibling labels/).
std::vector<std::pair<std::filesystem::path, std::filesystem::path>> frame_pairs(
    const std::filesystem::path& cloud, const std::filesystem::path& labels);

// The whole evaluation: per frame, in total, and time per frame as p50 and p99 over every repeat
// of every frame; `errors` lists the frames that could not be read.
nlohmann::json ground_eval_json(const std::vector<FrameEval>& frames, const CloudParams& p,
                                GroundProtocol protocol, double pitch,
                                const std::vector<std::string>& errors);

}  // namespace tentacles::studies
