#include "ground_eval.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstring>
#include <numbers>

#include "tentacles/base/data_root.hpp"
#include "tentacles/base/error.hpp"
#include "tentacles/base/io.hpp"
#include "tentacles/base/provenance.hpp"
#include "tentacles/base/stage_timer.hpp"
#include "tentacles/formats/json_io.hpp"
#include "tentacles/geometry/reference_path.hpp"
#include "tentacles/perception/point_cloud.hpp"
#include "tentacles/planner/planner.hpp"
#include "tentacles/sim/run_metrics.hpp"

namespace tentacles::studies {

namespace fs = std::filesystem;

std::vector<std::uint16_t> read_semantic_labels(const fs::path& path, std::size_t points) {
  const std::string data = read_file(path, std::size_t(1) << 30);
  if (data.size() % 4 != 0)
    throw InputError(path.string() + ": size " + std::to_string(data.size()) +
                     " bytes is not a whole number of 4-byte labels");
  if (data.size() / 4 != points)
    throw InputError(path.string() + ": " + std::to_string(data.size() / 4) + " labels for " +
                     std::to_string(points) + " points of the scan");
  std::vector<std::uint16_t> semantic(points);
  for (std::size_t i = 0; i < points; ++i) {
    std::uint32_t v;
    std::memcpy(&v, data.data() + 4 * i, 4);  // little-endian, as the machine
    semantic[i] = static_cast<std::uint16_t>(v & 0xffffu);
  }
  return semantic;
}

std::string semantic_name(std::uint16_t semantic) {
  // semantic-kitti.yaml's labels (github.com/PRBonn/semantic-kitti-api, config/).
  static const std::map<std::uint16_t, const char*> names{{0, "unlabeled"},
                                                          {1, "outlier"},
                                                          {10, "car"},
                                                          {11, "bicycle"},
                                                          {13, "bus"},
                                                          {15, "motorcycle"},
                                                          {16, "on-rails"},
                                                          {18, "truck"},
                                                          {20, "other-vehicle"},
                                                          {30, "person"},
                                                          {31, "bicyclist"},
                                                          {32, "motorcyclist"},
                                                          {40, "road"},
                                                          {44, "parking"},
                                                          {48, "sidewalk"},
                                                          {49, "other-ground"},
                                                          {50, "building"},
                                                          {51, "fence"},
                                                          {52, "other-structure"},
                                                          {60, "lane-marking"},
                                                          {70, "vegetation"},
                                                          {71, "trunk"},
                                                          {72, "terrain"},
                                                          {80, "pole"},
                                                          {81, "traffic-sign"},
                                                          {99, "other-object"},
                                                          {252, "moving-car"},
                                                          {253, "moving-bicyclist"},
                                                          {254, "moving-person"},
                                                          {255, "moving-motorcyclist"},
                                                          {256, "moving-on-rails"},
                                                          {257, "moving-bus"},
                                                          {258, "moving-truck"},
                                                          {259, "moving-other-vehicle"}};
  const auto it = names.find(semantic);
  return it != names.end() ? it->second : "class " + std::to_string(semantic);
}

GroundTruth ground_truth(std::uint16_t semantic, float z, GroundProtocol protocol) {
  switch (semantic) {
    case 0:
    case 1:
      return GroundTruth::ignored;
    case 40:
    case 44:
    case 48:
    case 49:
    case 60:
      return GroundTruth::ground;
    case 72:
      return protocol == GroundProtocol::patchwork ? GroundTruth::ground : GroundTruth::other;
    case 70:
      return protocol == GroundProtocol::patchwork && z < kVegetationGroundZ ? GroundTruth::ground
                                                                             : GroundTruth::other;
    default:
      return GroundTruth::other;
  }
}

double GroundScore::precision() const {
  return tp + fp == 0 ? 0.0 : 100.0 * double(tp) / double(tp + fp);
}
double GroundScore::recall() const {
  return tp + fn == 0 ? 0.0 : 100.0 * double(tp) / double(tp + fn);
}
double GroundScore::f1() const {
  return 2 * tp + fp + fn == 0 ? 0.0 : 100.0 * 2.0 * double(tp) / double(2 * tp + fp + fn);
}

void GroundScore::add(const GroundScore& o) {
  tp += o.tp;
  fp += o.fp;
  fn += o.fn;
  tn += o.tn;
  ignored += o.ignored;
  for (const auto& [c, n] : o.classes) {
    classes[c].points += n.points;
    classes[c].as_ground += n.as_ground;
  }
}

std::vector<GroundTruth> label_truth(const std::vector<std::uint16_t>& semantic,
                                     const std::vector<float>& z, GroundProtocol protocol) {
  std::vector<GroundTruth> truth(semantic.size());
  for (std::size_t i = 0; i < semantic.size(); ++i)
    truth[i] = ground_truth(semantic[i], z[i], protocol);
  return truth;
}

GroundScore score_ground(const std::vector<std::uint16_t>& semantic,
                         const std::vector<GroundTruth>& truth,
                         const std::vector<PointClass>& segmented) {
  GroundScore s;
  for (std::size_t i = 0; i < semantic.size(); ++i) {
    const bool as_ground = segmented[i] == PointClass::ground;
    ClassCount& c = s.classes[semantic[i]];
    ++c.points;
    c.as_ground += as_ground;
    switch (truth[i]) {
      case GroundTruth::ignored:
        ++s.ignored;
        break;
      case GroundTruth::ground:
        ++(as_ground ? s.tp : s.fn);
        break;
      case GroundTruth::other:
        ++(as_ground ? s.fp : s.tn);
        break;
    }
  }
  return s;
}

namespace {

// The labelled ground's height under each metre of the corridor ahead: the mean z of the points
// labelled ground within `reach` of the x axis in that metre, or the metre before's where none
// (the flat ground sensor_height down before the first).
std::vector<double> labelled_ground(const PointCloud& c, const std::vector<GroundTruth>& truth,
                                    const CloudParams& p, double length, double reach) {
  const int slices = static_cast<int>(std::ceil(length + reach)) + 1;
  std::vector<double> sum(slices, 0.0), count(slices, 0.0);
  for (std::size_t i = 0; i < truth.size(); ++i) {
    const double x = c.x[i] + p.mount_x, y = c.y[i] + p.mount_y;
    if (x < 0 || x >= slices || std::abs(y) > reach) continue;
    if (truth[i] != GroundTruth::ground) continue;
    sum[static_cast<int>(x)] += c.z[i];
    ++count[static_cast<int>(x)];
  }
  std::vector<double> z(slices);
  double last = -p.sensor_height;
  for (int k = 0; k < slices; ++k) z[k] = last = count[k] > 0 ? sum[k] / count[k] : last;
  return z;
}

// The straight tentacle's navigability on the model's grid.
bool straight_navigable(const Fan& fan, const OccupancyGrid& grid) {
  const Decision d = plan_reference(fan, pack(grid), ReferencePath::x_axis(), PlannerParams{});
  for (const TentacleRecord& r : d.records)
    if (fan.tentacles[r.index].kappa0 == 0.0 && fan.tentacles[r.index].sharpness == 0.0)
      return r.navigable;
  throw std::logic_error("the fan at steer 0 has no straight tentacle");
}

}  // namespace

CorridorCheck check_corridor(const PointCloud& cloud, const std::vector<GroundTruth>& truth,
                             const CloudParams& p) {
  CorridorCheck k;
  const Fan fan = make_fan(Family::clothoid, FanParams{}, k.speed, 0.0);
  const GridSpec spec = GridSpec::ego_centred(800, 800, 0.25);
  k.length = fan.collision_distance;
  k.half_width = fan.dc;
  // The grid tests cell centres: a return half a cell's diagonal outside dc can block a cell
  // inside it, so the labels are read that much wider.
  const double reach = k.half_width + spec.resolution * std::sqrt(0.5);
  const std::vector<double> ground = labelled_ground(cloud, truth, p, k.length, reach);
  for (std::size_t i = 0; i < truth.size(); ++i) {
    if (truth[i] != GroundTruth::other) continue;
    const double x = cloud.x[i] + p.mount_x, y = cloud.y[i] + p.mount_y;
    const double along = std::clamp(x, 0.0, k.length);
    if (std::hypot(x - along, y) > reach || x < 0) continue;
    const double h = cloud.z[i] - ground[static_cast<std::size_t>(along)];
    k.labelled_obstacles += h >= p.obstacle_min_height && h <= p.obstacle_max_height;
  }
  k.navigable = straight_navigable(fan, cloud_to_grid(cloud, spec, p));
  return k;
}

PointCloud pitched(PointCloud c, double degrees) {
  const double a = degrees * std::numbers::pi / 180.0, cs = std::cos(a), sn = std::sin(a);
  for (std::size_t i = 0; i < c.x.size(); ++i) {
    const double x = c.x[i], z = c.z[i];
    c.x[i] = static_cast<float>(cs * x - sn * z);
    c.z[i] = static_cast<float>(sn * x + cs * z);
  }
  return c;
}

FrameEval evaluate_frame(const fs::path& cloud_path, const fs::path& label_path,
                         const CloudParams& p, GroundProtocol protocol, int repeats, double pitch) {
  FrameEval f;
  f.cloud = cloud_path;
  f.labels = label_path;
  const PointCloud recorded = read_point_cloud(cloud_path, CloudFormat::kitti);
  const std::vector<std::uint16_t> semantic = read_semantic_labels(label_path, recorded.x.size());
  const std::vector<GroundTruth> truth = label_truth(semantic, recorded.z, protocol);
  const PointCloud cloud = pitch == 0.0 ? recorded : pitched(recorded, pitch);
  f.points = cloud.x.size();
  GroundSegmentation seg;
  segment_ground(cloud, p, seg);  // warm: the timed repeats reuse its storage, as the grid does
  for (int r = 0; r < repeats; ++r) {
    const auto t0 = std::chrono::steady_clock::now();
    segment_ground(cloud, p, seg);
    f.micros.push_back(microseconds_since(t0));
  }
  f.score = score_ground(semantic, truth, seg.label);
  f.corridor = check_corridor(cloud, truth, p);
  return f;
}

std::vector<std::pair<fs::path, fs::path>> frame_pairs(const fs::path& cloud,
                                                       const fs::path& labels) {
  if (!fs::exists(cloud)) throw InputError(cloud.string() + ": no such file or folder");
  if (!fs::is_directory(cloud)) {
    const fs::path l = labels.empty() ? fs::path(cloud).replace_extension(".label") : labels;
    return {{cloud, l}};
  }
  fs::path dir = labels;
  if (dir.empty())
    dir = cloud.filename() == "velodyne" && fs::is_directory(cloud.parent_path() / "labels")
              ? cloud.parent_path() / "labels"
              : cloud;
  if (!fs::is_directory(dir)) throw InputError(dir.string() + ": not a folder of .label files");
  std::vector<std::pair<fs::path, fs::path>> pairs;
  for (const auto& e : fs::directory_iterator(cloud))
    if (e.path().extension() == ".bin")
      pairs.emplace_back(e.path(), dir / e.path().filename().replace_extension(".label"));
  std::sort(pairs.begin(), pairs.end());
  if (pairs.empty()) throw InputError(cloud.string() + ": no .bin scans in this folder");
  return pairs;
}

namespace {

nlohmann::json score_json(const GroundScore& s) {
  nlohmann::json classes = nlohmann::json::array();
  for (const auto& [c, n] : s.classes)
    classes.push_back({{"class", c},
                       {"name", semantic_name(c)},
                       {"points", n.points},
                       {"as_ground", n.as_ground}});
  return {{"precision", s.precision()},
          {"recall", s.recall()},
          {"f1", s.f1()},
          {"tp", s.tp},
          {"fp", s.fp},
          {"fn", s.fn},
          {"tn", s.tn},
          {"ignored", s.ignored},
          {"classes", classes}};
}

nlohmann::json time_json(std::vector<double> micros) {
  std::sort(micros.begin(), micros.end());
  return {{"p50_us", percentile(micros, 0.5)},
          {"p99_us", percentile(micros, 0.99)},
          {"repeats", micros.size()}};
}

nlohmann::json corridor_json(const CorridorCheck& k) {
  return {{"speed", k.speed},
          {"Lc", k.length},
          {"dc", k.half_width},
          {"labelled_obstacles", k.labelled_obstacles},
          {"labelled_free", k.labelled_free()},
          {"navigable", k.navigable},
          {"agrees", k.agrees()}};
}

}  // namespace

nlohmann::json ground_eval_json(const std::vector<FrameEval>& frames, const CloudParams& p,
                                GroundProtocol protocol, double pitch,
                                const std::vector<std::string>& errors) {
  GroundScore total;
  std::vector<double> micros;
  nlohmann::json per = nlohmann::json::array();
  std::size_t agree = 0;
  for (const FrameEval& f : frames) {
    total.add(f.score);
    micros.insert(micros.end(), f.micros.begin(), f.micros.end());
    agree += f.corridor.agrees();
    per.push_back({{"cloud", recorded_path(f.cloud.string())},
                   {"labels", recorded_path(f.labels.string())},
                   {"points", f.points},
                   {"score", score_json(f.score)},
                   {"time", time_json(f.micros)},
                   {"corridor", corridor_json(f.corridor)}});
  }
  nlohmann::json config = cloud_params_json(p);
  config["protocol"] = to_string(protocol);
  config["pitch_deg"] = pitch;
  return {{"protocol", to_string(protocol)},
          {"pitch_deg", pitch},
          {"ground_model", to_string(p.ground_model)},
          {"frames", per},
          {"total", score_json(total)},
          {"time", time_json(micros)},
          {"corridor_agrees", agree},
          {"errors", errors},
          {"provenance", provenance(1, 0, config)}};
}

}  // namespace tentacles::studies
