// tentacles ground-eval: the ground model judged per point on SemanticKITTI-labelled scans
// (ground_eval.hpp): precision, recall and F1 of ground, counts per class, time per frame, and
// the straight tentacle's navigability on the grid it gives.
#include <cmath>
#include <cstdio>
#include <iostream>
#include <memory>

#include "commands.hpp"
#include "field_flags.hpp"
#include "ground_eval.hpp"
#include "tentacles/base/error.hpp"
#include "tentacles/perception/point_cloud.hpp"

namespace tentacles::cli {

namespace {

struct GroundEvalOptions {
  std::string cloud, labels, protocol{"patchwork"};
  int repeats{20};
  double pitch{0.0};
  bool json{false};
  CloudParams params = default_cloud_params(CloudFormat::kitti);
};

void print_table(const nlohmann::json& j) {
  std::printf("ground model %s, %s protocol\n", j["ground_model"].get<std::string>().c_str(),
              j["protocol"].get<std::string>().c_str());
  std::printf("%-40s %8s %7s %7s %7s %9s %9s %s\n", "frame", "points", "P [%]", "R [%]", "F1 [%]",
              "p50 [us]", "p99 [us]", "straight at 3 m/s");
  auto row = [](const std::string& name, const nlohmann::json& s, const nlohmann::json& t,
                std::size_t points, const std::string& corridor) {
    std::printf("%-40s %8zu %7.2f %7.2f %7.2f %9.1f %9.1f %s\n", name.c_str(), points,
                s["precision"].get<double>(), s["recall"].get<double>(), s["f1"].get<double>(),
                t["p50_us"].get<double>(), t["p99_us"].get<double>(), corridor.c_str());
  };
  std::size_t points = 0;
  for (const auto& f : j["frames"]) {
    const auto& k = f["corridor"];
    const std::string corridor = std::string(k["navigable"] ? "navigable" : "blocked") + ", " +
                                 (k["labelled_free"] ? "labels free" : "labels obstacle");
    row(std::filesystem::path(f["cloud"].get<std::string>()).filename().string(), f["score"],
        f["time"], f["points"], corridor);
    points += f["points"].get<std::size_t>();
  }
  row("total", j["total"], j["time"], points,
      std::to_string(j["corridor_agrees"].get<std::size_t>()) + " of " +
          std::to_string(j["frames"].size()) + " agree");
}

int run_ground_eval(const GroundEvalOptions& o) {
  const auto protocol = parse_enum<studies::GroundProtocol>(o.protocol, "protocol");
  if (o.repeats < 1 || o.repeats > 10000) fail_value("repeats", o.repeats, "must be in [1, 10000]");
  validate(o.params);
  if (!(std::abs(o.pitch) <= 30.0)) fail_value("pitch", o.pitch, "must be in [-30, 30] degrees");
  const auto pairs = studies::frame_pairs(o.cloud, o.labels);
  // A bad frame is reported and the rest go on; only when every frame fails is it an error.
  std::vector<studies::FrameEval> frames;
  std::vector<std::string> errors;
  for (const auto& [cloud, labels] : pairs) {
    try {
      frames.push_back(
          studies::evaluate_frame(cloud, labels, o.params, protocol, o.repeats, o.pitch));
    } catch (const InputError& e) {
      errors.push_back(e.what());
      std::cerr << "tentacles: error: " << e.what() << "\n";
    }
  }
  if (frames.empty()) return 2;
  const nlohmann::json j = studies::ground_eval_json(frames, o.params, protocol, o.pitch, errors);
  if (o.json)
    std::cout << j.dump(2) << "\n";
  else
    print_table(j);
  return 0;
}

}  // namespace

Subcommand add_ground_eval(CLI::App& app) {
  auto o = std::make_shared<GroundEvalOptions>();
  CLI::App* cmd = app.add_subcommand(
      "ground-eval",
      "Judge the ground model per point on SemanticKITTI-labelled KITTI scans: precision, recall "
      "and F1 of ground, counts per class, time per frame");
  cmd->add_option("--cloud", o->cloud,
                  "a KITTI .bin scan, or a folder of them (SemanticKITTI's velodyne/ or scans "
                  "beside their labels)")
      ->required();
  cmd->add_option("--labels", o->labels,
                  "its .label file, or the folder of them; default: beside the scan, or "
                  "SemanticKITTI's labels/ beside velodyne/");
  cmd->add_option("--protocol", o->protocol,
                  "which classes are ground, " + enum_help<studies::GroundProtocol>() +
                      ": Patchwork's (road, parking, sidewalk, other-ground, lane-marking, "
                      "terrain, vegetation below z = -1.3 m) or the road surface only")
      ->capture_default_str();
  cmd->add_option("--repeats", o->repeats, "timed segmentations per frame, on this thread")
      ->capture_default_str();
  cmd->add_option("--pitch", o->pitch,
                  "turn each scan by this many degrees about the sensor's y axis before the model "
                  "sees it (positive: the ground ahead rises); the labels stay the scan's")
      ->capture_default_str();
  cmd->add_flag("--json", o->json, "print one JSON object");
  add_field_flags(*cmd, cloud_fields(), o->params);
  return {cmd, [o] { return run_ground_eval(*o); }};
}

}  // namespace tentacles::cli
