// The per-point judge of the ground models (studies/ground_eval.hpp): the label reader, the two
// protocols, the counts, the frame pairs of a folder, and the shared SemanticKITTI frame.
#include <gtest/gtest.h>

#include <cstring>
#include <fstream>

#include "ground_eval.hpp"
#include "tentacles/perception/point_cloud.hpp"
#include "test_support.hpp"

namespace tentacles::studies {
namespace {

using tentacles::testing::expect_input_error;
namespace fs = std::filesystem;

void write_labels(const fs::path& path, const std::vector<std::uint32_t>& labels) {
  std::ofstream f(path, std::ios::binary);
  f.write(reinterpret_cast<const char*>(labels.data()),
          static_cast<std::streamsize>(4 * labels.size()));
}

TEST(GroundEval, TheLabelReaderTakesTheLowerSixteenBitsAndRefusesAMismatch) {
  const fs::path dir = tentacles::testing::temp_dir("labels");
  write_labels(dir / "a.label", {40u | (7u << 16), 10u, 70u | (65535u << 16)});
  EXPECT_EQ(read_semantic_labels(dir / "a.label", 3), (std::vector<std::uint16_t>{40, 10, 70}));
  expect_input_error([&] { read_semantic_labels(dir / "a.label", 4); },
                     "a.label: 3 labels for 4 points");
  std::ofstream(dir / "b.label", std::ios::binary) << "abcde";
  expect_input_error([&] { read_semantic_labels(dir / "b.label", 1); },
                     "not a whole number of 4-byte labels");
  expect_input_error([&] { read_semantic_labels(dir / "none.label", 1); }, "none.label");
}

TEST(GroundEval, TheProtocolsDifferInTerrainAndLowVegetation) {
  using P = GroundProtocol;
  for (const P p : {P::patchwork, P::strict}) {
    for (const std::uint16_t c : std::vector<std::uint16_t>{40, 44, 48, 49, 60})
      EXPECT_EQ(ground_truth(c, 0.0f, p), GroundTruth::ground) << c;
    for (const std::uint16_t c : std::vector<std::uint16_t>{0, 1})
      EXPECT_EQ(ground_truth(c, -1.7f, p), GroundTruth::ignored);
    for (const std::uint16_t c : std::vector<std::uint16_t>{10, 50, 51, 71, 80, 252})
      EXPECT_EQ(ground_truth(c, -1.7f, p), GroundTruth::other) << c;
  }
  EXPECT_EQ(ground_truth(72, 0.0f, P::patchwork), GroundTruth::ground);
  EXPECT_EQ(ground_truth(72, -1.7f, P::strict), GroundTruth::other);
  EXPECT_EQ(ground_truth(70, -1.31f, P::patchwork), GroundTruth::ground);
  EXPECT_EQ(ground_truth(70, -1.29f, P::patchwork), GroundTruth::other);
  EXPECT_EQ(ground_truth(70, -1.7f, P::strict), GroundTruth::other);
  EXPECT_EQ(semantic_name(48), "sidewalk");
  EXPECT_EQ(semantic_name(3), "class 3");
}

TEST(GroundEval, TheCountsAreThoseOfEachPoint) {
  PointCloud c;
  c.x = c.y = std::vector<float>(6, 5.0f);
  c.z = {-1.7f, -1.7f, -1.0f, -1.7f, -1.5f, -1.7f};
  const std::vector<std::uint16_t> sem{40, 40, 10, 72, 70, 0};
  using PC = PointClass;
  const std::vector<PC> said{PC::ground, PC::obstacle, PC::ground, PC::ground, PC::low, PC::ground};
  const GroundScore s = score_ground(sem, label_truth(sem, c.z, GroundProtocol::patchwork), said);
  // road ground (tp), road not (fn), car ground (fp), terrain ground (tp), vegetation at -1.5 m
  // ground by the protocol but low (fn), unlabeled (ignored).
  EXPECT_EQ(s.tp, 2u);
  EXPECT_EQ(s.fn, 2u);
  EXPECT_EQ(s.fp, 1u);
  EXPECT_EQ(s.tn, 0u);
  EXPECT_EQ(s.ignored, 1u);
  EXPECT_DOUBLE_EQ(s.precision(), 200.0 / 3.0);
  EXPECT_DOUBLE_EQ(s.recall(), 50.0);
  EXPECT_DOUBLE_EQ(s.f1(), 100.0 * 4.0 / 7.0);
  EXPECT_EQ(s.classes.at(40).points, 2u);
  EXPECT_EQ(s.classes.at(40).as_ground, 1u);
  const GroundScore strict = score_ground(sem, label_truth(sem, c.z, GroundProtocol::strict), said);
  EXPECT_EQ(strict.tp, 1u);  // terrain and vegetation are not ground here
  EXPECT_EQ(strict.fp, 2u);
}

TEST(GroundEval, FramePairsComeFromAFolderOrSemanticKittisLayout) {
  const fs::path dir = tentacles::testing::temp_dir("pairs");
  fs::create_directories(dir / "seq" / "velodyne");
  fs::create_directories(dir / "seq" / "labels");
  for (const char* n : {"000001.bin", "000000.bin"}) std::ofstream(dir / "seq" / "velodyne" / n);
  const auto pairs = frame_pairs(dir / "seq" / "velodyne", "");
  ASSERT_EQ(pairs.size(), 2u);
  EXPECT_EQ(pairs[0].first.filename(), "000000.bin");
  EXPECT_EQ(pairs[0].second, dir / "seq" / "labels" / "000000.label");
  EXPECT_EQ(frame_pairs(dir / "seq" / "velodyne" / "000001.bin", "")[0].second,
            dir / "seq" / "velodyne" / "000001.label");
  expect_input_error([&] { frame_pairs(dir / "seq" / "labels", ""); }, "no .bin scans");
  expect_input_error([&] { frame_pairs(dir / "nothing", ""); }, "no such file or folder");
}

// The shared frame: the figures the issue measured for the old models, the default model above
// Patchwork++'s published F1, and the straight tentacle free where the labels leave it free.
TEST(GroundEval, TheSharedSemanticKittiFrame) {
  const fs::path frame =
      fs::path(TENTACLES_TEST_DATA_ROOT) / "lidar" / "semantickitti" / "seq00_000000";
  CloudParams p = default_cloud_params(CloudFormat::kitti);
  const FrameEval zones = evaluate_frame(frame.string() + ".bin", frame.string() + ".label", p,
                                         GroundProtocol::patchwork, 1);
  EXPECT_EQ(zones.points, 124668u);
  EXPECT_GE(zones.score.f1(), 96.5);
  EXPECT_TRUE(zones.corridor.labelled_free());
  EXPECT_TRUE(zones.corridor.navigable);
  p.ground_model = GroundModel::local;
  const FrameEval local = evaluate_frame(frame.string() + ".bin", frame.string() + ".label", p,
                                         GroundProtocol::patchwork, 1);
  // The measurements, given to one decimal: 95.3 (P 94.0, R 96.7), and 96.7 flat.
  EXPECT_NEAR(local.score.f1(), 95.3, 0.1);
  EXPECT_NEAR(local.score.precision(), 94.0, 0.1);
  EXPECT_NEAR(local.score.recall(), 96.7, 0.1);
  p.ground_model = GroundModel::flat;
  const FrameEval flat = evaluate_frame(frame.string() + ".bin", frame.string() + ".label", p,
                                        GroundProtocol::patchwork, 1);
  EXPECT_NEAR(flat.score.f1(), 96.7, 0.1);
}

}  // namespace
}  // namespace tentacles::studies
