// The grid, its bit-packed copy, and the ROS map reader.
#include <fstream>
#include <random>

#include "tentacles/perception/grid.hpp"
#include "tentacles/perception/ros_map.hpp"
#include "test_support.hpp"

using namespace tentacles;
using tentacles::testing::expect_input_error;
using tentacles::testing::temp_dir;

namespace {

void write(const std::filesystem::path& p, const std::string& content) {
  std::ofstream(p, std::ios::binary) << content;
}

TEST(Grid, PresetsAreEgoCentred) {
  const GridSpec sim = GridSpec::paper_simulation();
  EXPECT_EQ(sim.nx, 800);
  EXPECT_EQ(sim.ny, 800);
  EXPECT_DOUBLE_EQ(sim.resolution, 0.25);
  EXPECT_DOUBLE_EQ(sim.origin_x, -100.0);
  EXPECT_DOUBLE_EQ(sim.centre_x(400), 0.125);  // the centre of gravity sits on a cell corner
  const GridSpec exp = GridSpec::paper_experiment();
  EXPECT_EQ(exp.nx, 400);
  EXPECT_DOUBLE_EQ(exp.origin_y, -50.0);
}

TEST(Grid, PackSetsOccupiedAndUnknown) {
  OccupancyGrid g(GridSpec::ego_centred(130, 3, 1.0), Cell::free);
  g.at(0, 0) = Cell::occupied;
  g.at(63, 1) = Cell::unknown;
  g.at(64, 1) = Cell::occupied;
  g.at(129, 2) = Cell::occupied;
  const BitGrid b = pack(g);
  EXPECT_EQ(b.words_per_row, 3);
  for (int iy = 0; iy < 3; ++iy)
    for (int ix = 0; ix < 130; ++ix)
      EXPECT_EQ(b.blocked(ix, iy), g.at(ix, iy) != Cell::free) << ix << "," << iy;
  EXPECT_EQ(b.words[0], 1u);
  EXPECT_EQ(b.words[3], std::uint64_t(1) << 63);
  EXPECT_EQ(b.words[4], 1u);
  EXPECT_EQ(b.words[8], std::uint64_t(1) << 1);  // 129 = 2·64 + 1; padding bits stay 0
}

TEST(Grid, SimdPackMatchesThePlainLoop) {
  for (const int n : {1, 63, 64, 65, 130, 400, 801}) {
    const OccupancyGrid g =
        tentacles::testing::random_grid(GridSpec::ego_centred(n, 7, 0.25), 100 + n, n / 4);
    EXPECT_EQ(pack(g).words, pack_portable(g).words) << n;
  }
}

TEST(Grid, RefusesBadSizes) {
  expect_input_error([] { OccupancyGrid g(GridSpec::ego_centred(0, 10, 0.25), Cell::free); },
                     "grid nx = 0");
  expect_input_error([] { OccupancyGrid g(GridSpec::ego_centred(20000, 20000, 0.25), Cell::free); },
                     "exceeds the limit");
  expect_input_error([] { OccupancyGrid g(GridSpec::ego_centred(10, 10, -1), Cell::free); },
                     "grid resolution = -1");
}

TEST(RosMap, TrinaryInterpretationAndRowOrder) {
  const auto dir = temp_dir("rosmap");
  // 3 × 2 image, top row first: 0 (occupied), 254 (free), 205 (unknown) / 255, 100, 10.
  std::string pgm = "P5\n# comment\n3 2\n255\n";
  for (const int v : {0, 254, 205, 255, 100, 10}) pgm.push_back(static_cast<char>(v));
  write(dir / "m.pgm", pgm);
  write(dir / "m.yaml",
        "image: m.pgm\nresolution: 0.5\norigin: [-1.0, -2.0, 0.0]\nnegate: 0\noccupied_thresh: "
        "0.65\nfree_thresh: 0.196\n");
  const OccupancyGrid g = load_ros_map(dir / "m.yaml");
  EXPECT_EQ(g.spec.nx, 3);
  EXPECT_EQ(g.spec.ny, 2);
  EXPECT_DOUBLE_EQ(g.spec.origin_x, -1.0);
  EXPECT_DOUBLE_EQ(g.spec.centre_y(0), -1.75);
  // Image row 0 is the top: iy = 1.
  EXPECT_EQ(g.at(0, 1), Cell::occupied);
  EXPECT_EQ(g.at(1, 1), Cell::free);
  EXPECT_EQ(g.at(2, 1), Cell::unknown);
  EXPECT_EQ(g.at(0, 0), Cell::free);      // p = 0
  EXPECT_EQ(g.at(1, 0), Cell::unknown);   // p = 0.608
  EXPECT_EQ(g.at(2, 0), Cell::occupied);  // p = 0.96
  // negate: p = pixel / 255.
  write(dir / "n.yaml",
        "image: m.pgm\nresolution: 0.5\norigin: [0, 0, 0]\nnegate: 1\noccupied_thresh: "
        "0.65\nfree_thresh: 0.196\n");
  const OccupancyGrid n = load_ros_map(dir / "n.yaml");
  EXPECT_EQ(n.at(0, 1), Cell::free);
  EXPECT_EQ(n.at(1, 1), Cell::occupied);
}

// A 16-bit PGM (maxval 1000): every value 0..1000 in one row, each cell by the trinary rule on
// its pixel v · 255/maxval, with the thresholds falling between values.
TEST(RosMap, SixteenBitValuesFollowTheTrinaryRule) {
  const auto dir = temp_dir("rosmap16");
  std::string pgm = "P5\n1001 1\n1000\n";
  for (int v = 0; v <= 1000; ++v) {
    pgm.push_back(static_cast<char>(v >> 8));
    pgm.push_back(static_cast<char>(v & 0xFF));
  }
  write(dir / "m.pgm", pgm);
  write(dir / "m.yaml", "image: m.pgm\nresolution: 0.1\norigin: [0, 0, 0]\n");
  const OccupancyGrid g = load_ros_map(dir / "m.yaml");
  std::size_t counts[3] = {0, 0, 0};
  for (int v = 0; v <= 1000; ++v) {
    const double p = (255.0 - v * (255.0 / 1000)) / 255.0;
    const Cell want = p > 0.65 ? Cell::occupied : (p < 0.196 ? Cell::free : Cell::unknown);
    ASSERT_EQ(g.at(v, 0), want) << "value " << v;
    ++counts[want == Cell::occupied ? 0 : want == Cell::free ? 1 : 2];
  }
  EXPECT_EQ(counts[0], 350u);  // p > 0.65: v < 350
  EXPECT_GT(counts[1], 190u);
  EXPECT_GT(counts[2], 400u);
}

TEST(RosMap, WriteThenReadIsIdentity) {
  const auto dir = temp_dir("roundtrip");
  OccupancyGrid g = tentacles::testing::random_grid(GridSpec::ego_centred(70, 50, 0.2), 7, 20);
  g.at(3, 4) = Cell::unknown;
  write_ros_map(g, dir / "g.yaml");
  const OccupancyGrid r = load_ros_map(dir / "g.yaml");
  EXPECT_EQ(r.spec.nx, 70);
  EXPECT_NEAR(r.spec.origin_x, g.spec.origin_x, 1e-12);
  EXPECT_EQ(r.cells, g.cells);
}

TEST(RosMap, RealMapsLoad) {
  const auto root = std::filesystem::path(TENTACLES_TEST_DATA_ROOT);
  const OccupancyGrid t = load_ros_map(root / "maps/orne_tsudanuma2-3/tsudanuma2-3.yaml");
  EXPECT_GT(t.count(Cell::occupied), 1000u);
  EXPECT_GT(t.count(Cell::free), 10000u);
  const OccupancyGrid w = load_pgm_map(root / "maps/willow_garage/willow-full.pgm", 0.1, 0.0, 0.0);
  EXPECT_EQ(w.spec.nx, 584);
  EXPECT_EQ(w.spec.ny, 526);
  EXPECT_GT(w.count(Cell::occupied), 1000u);
}

TEST(RosMap, BadFilesGetClearErrors) {
  const auto dir = temp_dir("badmaps");
  write(dir / "ok.pgm", "P5\n2 2\n255\n\xfe\xfe\xfe\xfe");
  const std::string good = "image: ok.pgm\nresolution: 0.5\norigin: [0, 0, 0]\n";
  auto check = [&](const std::string& yaml, const std::string& fragment) {
    write(dir / "t.yaml", yaml);
    expect_input_error([&] { load_ros_map(dir / "t.yaml"); }, fragment);
  };
  check("image: ok.pgm\nresolution: 0.5\n", "missing key 'origin'");
  check(good + "resolution: 0.1\n", "duplicate key 'resolution'");
  check(good + "colour: red\n", "unknown key 'colour'");
  // Found by the fuzzer: a complex (null or list) key, and a mode that is not text.
  check("? :", "a key must be a plain text value");
  check(good + "? [a, b]\n: 1\n", "a key must be a plain text value");
  check(good + "mode: {a: 1}\n", "mode must be a plain text value");
  check("image: ok.pgm\nresolution: -1\norigin: [0, 0, 0]\n", "resolution = -1");
  check("image: ok.pgm\nresolution: .nan\norigin: [0, 0, 0]\n", "resolution");
  check("image: ok.pgm\nresolution: abc\norigin: [0, 0, 0]\n",
        "resolution = 'abc' is not a number");
  check("image: ok.pgm\nresolution: 0.5\norigin: [0, 0]\n", "origin must be a list");
  check("image: ok.pgm\nresolution: 0.5\norigin: [0, 0, 0.5]\n", "origin yaw");
  check("image: missing.pgm\nresolution: 0.5\norigin: [0, 0, 0]\n", "missing.pgm: file not found");
  check("image: [ok.pgm\nresolution", "malformed YAML");
  check(good + "free_thresh: 0.9\noccupied_thresh: 0.5\n", "free_thresh = 0.9");
  write(dir / "trunc.pgm", "P5\n10 10\n255\n\x01\x02");
  check("image: trunc.pgm\nresolution: 0.5\norigin: [0, 0, 0]\n", "truncated");
  write(dir / "huge.pgm", "P5\n100000 100000\n255\n");
  check("image: huge.pgm\nresolution: 0.5\norigin: [0, 0, 0]\n", "exceeds");
  write(dir / "junk.png", "\x89PNG\r\n\x1a\nnot really");
  check("image: junk.png\nresolution: 0.5\norigin: [0, 0, 0]\n", "PNG");
  write(dir / "empty.pgm", "");
  check("image: empty.pgm\nresolution: 0.5\norigin: [0, 0, 0]\n", "empty file");
  expect_input_error([&] { load_ros_map(dir / "nope.yaml"); }, "nope.yaml: file not found");
}

}  // namespace

// any_blocked over word boundaries, single cells and whole rows, against the cell-by-cell test.
TEST(BitGrid, AnyBlockedEqualsTheCellByCellTest) {
  std::mt19937_64 rng(31);
  for (int trial = 0; trial < 300; ++trial) {
    const GridSpec spec = GridSpec::ego_centred(1 + static_cast<int>(rng() % 300), 3, 0.25);
    const OccupancyGrid g =
        tentacles::testing::random_grid(spec, 500 + trial, static_cast<int>(rng() % 4));
    const BitGrid bits = pack(g);
    for (int q = 0; q < 200; ++q) {
      const int iy = static_cast<int>(rng() % 3);
      const int a = static_cast<int>(rng() % spec.nx), b = static_cast<int>(rng() % spec.nx);
      const int ix0 = q % 7 == 0 ? a : std::min(a, b), ix1 = q % 7 == 0 ? a : std::max(a, b);
      bool any = false;
      for (int ix = ix0; ix <= ix1; ++ix) any = any || bits.blocked(ix, iy);
      ASSERT_EQ(bits.any_blocked(iy, ix0, ix1), any)
          << "trial " << trial << " " << ix0 << ".." << ix1;
    }
    EXPECT_FALSE(bits.any_blocked(0, 2, 1));
  }
}
