// The one SIMD switch (simd.hpp): every kernel family gives the portable level's results, to the
// bit, at every level this machine runs; and provenance records the level in effect. The zone
// scans and the nearest-point kernels are checked per level in test_engines.cpp and
// test_critics.cpp; the rest here.
#include <gtest/gtest.h>

#include <filesystem>
#include <random>

#include "tentacles/base/error.hpp"
#include "tentacles/base/provenance.hpp"
#include "tentacles/base/simd.hpp"
#include "tentacles/perception/ground.hpp"
#include "tentacles/perception/point_cloud.hpp"
#include "tentacles/planner/planner.hpp"
#include "tentacles/sim/lidar.hpp"
#include "test_support.hpp"

using namespace tentacles;

namespace {

// f() at every level, each result against the portable one's.
template <class F>
void at_every_level(F&& f) {
  force_simd_level(SimdLevel::portable);
  const auto portable = f();
  for (const SimdLevel level : simd_levels()) {
    force_simd_level(level);
    SCOPED_TRACE(to_string(level));
    EXPECT_TRUE(f() == portable);
  }
  reset_simd_level();
}

PointCloud kitti_frame() {
  return read_point_cloud(
      std::filesystem::path(TENTACLES_TEST_DATA_ROOT) / "lidar/kitti/kitti_000008.bin",
      CloudFormat::kitti);
}

// A seeded cloud: a ground plane with a slope, boxes and noise, over every bearing.
PointCloud seeded_cloud(std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<float> r(1.0f, 60.0f), a(-3.14159f, 3.14159f), h(-0.05f, 1.8f);
  PointCloud c;
  for (int i = 0; i < 40000; ++i) {
    const float range = r(rng), bearing = a(rng);
    c.x.push_back(range * std::cos(bearing));
    c.y.push_back(range * std::sin(bearing));
    c.z.push_back(-1.73f + 0.02f * c.x.back() + (i % 7 == 0 ? h(rng) : 0.0f));
  }
  return c;
}

}  // namespace

TEST(Simd, TheLevelsAreOrderedAndForcedForEveryKernel) {
  EXPECT_EQ(simd_levels().front(), SimdLevel::portable);
  EXPECT_EQ(simd_levels().back(), simd_supported());
  EXPECT_EQ(simd_level(), simd_supported());
  force_simd_level(SimdLevel::portable);
  EXPECT_EQ(simd_level(), SimdLevel::portable);
  EXPECT_FALSE(simd_at_least(SimdLevel::avx2));
  reset_simd_level();
  EXPECT_EQ(parse_simd_level("vbmi"), SimdLevel::vbmi);
  tentacles::testing::expect_input_error([] { parse_simd_level("sse"); }, "simd level = 'sse'");
  if (simd_supported() < SimdLevel::vbmi)
    tentacles::testing::expect_input_error([] { force_simd_level(SimdLevel::vbmi); },
                                           "above what this CPU runs");
}

TEST(Simd, ProvenanceRecordsTheLevelInEffect) {
  EXPECT_EQ(provenance(1, 0, {})["simd_level"], to_string(simd_supported()));
  force_simd_level(SimdLevel::portable);
  EXPECT_EQ(provenance(1, 0, {})["simd_level"], "portable");
  reset_simd_level();
}

TEST(Simd, GridPackingIsTheSameAtEveryLevel) {
  for (const int n : {64, 200, 333}) {
    const OccupancyGrid g =
        tentacles::testing::random_grid(GridSpec::ego_centred(n, n + 7, 0.25), 5 + n, 30);
    at_every_level([&] { return pack(g).words; });
    EXPECT_EQ(pack(g).words, pack_portable(g).words);
  }
}

TEST(Simd, TheCriticsRootsAreTheSameAtEveryLevel) {
  // The reference engine's records: the trajectory critic's roots, the rest scalar.
  const GridSpec spec = GridSpec::ego_centred(200, 200, 0.25);
  for (int trial = 0; trial < 20; ++trial) {
    const BitGrid bits = pack(tentacles::testing::random_grid(spec, 70 + trial, trial));
    const ReferencePath ref{{{-10.0, 0.3 * trial - 3.0}, {20.0, 1.0}, {60.0, -2.0}}};
    at_every_level([&] {
      Planner p(Family::clothoid, FanParams{}, PlannerParams{}, spec, EngineConfig{});
      std::vector<double> combined;
      for (const TentacleRecord& r : p.plan(bits, 2.0 + trial % 9, 0.0, ref).records)
        combined.push_back(r.combined);
      return combined;
    });
  }
}

TEST(Simd, TheGroundModelAndTheCloudsGridAreTheSameAtEveryLevel) {
  const GridSpec spec = GridSpec::ego_centred(400, 400, 0.25);
  for (const PointCloud& cloud : {kitti_frame(), seeded_cloud(3), seeded_cloud(4), seeded_cloud(5)})
    for (const GroundModel model : {GroundModel::zones, GroundModel::local, GroundModel::flat}) {
      CloudParams p = default_cloud_params(CloudFormat::kitti);
      p.ground_model = model;
      at_every_level([&] {
        const GroundSegmentation g = segment_ground(cloud, p);
        return std::make_pair(g.label,
                              std::make_pair(g.height, std::make_pair(g.range, g.bearing)));
      });
      at_every_level([&] { return cloud_to_grid(cloud, spec, p).cells; });
    }
}

TEST(Simd, TheLidarScanIsTheSameAtEveryLevel) {
  World w;
  for (int k = 0; k < 12; ++k) {
    Obstacle o;
    o.shape = k % 2 ? Obstacle::Shape::circle : Obstacle::Shape::rectangle;
    o.center = {10.0 + 4.0 * k, (k % 3 - 1) * 6.0};
    o.radius = 1.0;
    o.length = 4.0;
    o.width = 1.8;
    o.heading = 0.2 * k;
    w.obstacles.push_back(o);
  }
  const GridSpec spec = GridSpec::ego_centred(400, 400, 0.25);
  LidarParams p;
  p.noise_std = 0.03;
  at_every_level([&] { return simulate_lidar(w, Pose2{1.0, -2.0, 0.3}, spec, p, 9).cells; });
}
