// The table engines against the reference engine: identical decisions on 10,000 seeded random
// grids from empty to dense clutter, at bin-centre states; table geometry and mirroring.
#include <cmath>

#include "tentacles/base/simd.hpp"
#include "tentacles/planner/planner.hpp"
#include "test_support.hpp"

using namespace tentacles;

namespace {

const FanParams kFan{};
const PlannerParams kPlanner{};

TEST(Tables, BinCentresSitOnTheLimitsAndMirror) {
  FanTables t(Family::clothoid, kFan, 0.25, GridSpec::paper_simulation(), BinSpec{});
  EXPECT_EQ(t.speed_bins(), 31);
  EXPECT_EQ(t.steer_bins(), 51);
  EXPECT_EQ(t.speed_at(30), 15.0);
  EXPECT_EQ(t.steer_at(25), 0.5);
  EXPECT_EQ(t.steer_at(-25), -0.5);
  for (int m = 0; m <= 25; ++m) EXPECT_EQ(t.steer_at(-m), -t.steer_at(m));
  EXPECT_TRUE(t.mirrored());
  EXPECT_EQ(t.nearest_speed(6.2), 12);
  EXPECT_EQ(t.nearest_steer(-0.031), -2);
  EXPECT_FALSE(
      FanTables(Family::clothoid, kFan, 0.25, GridSpec::ego_centred(100, 100, 0.2), BinSpec{})
          .mirrored());
}

TEST(Tables, MirroredFanIsBitExact) {
  for (const double v : {3.0, 10.0}) {
    const Fan a = make_fan(Family::clothoid, kFan, v, 0.24);
    const Fan b = make_fan(Family::clothoid, kFan, v, -0.24);
    for (std::size_t i = 0; i < a.tentacles.size(); ++i) {
      const SampledPath pa = sample(a.tentacles[i].path, 0.25);
      const SampledPath pb = sample(b.tentacles[40 - i].path, 0.25);
      ASSERT_EQ(pa.size(), pb.size());
      for (std::size_t k = 0; k < pa.size(); ++k) {
        ASSERT_EQ(pa.x[k], pb.x[k]);
        ASSERT_EQ(pa.y[k], -pb.y[k]);
      }
    }
  }
}

TEST(Tables, ZoneCellsAreExactlyTheReferenceZone) {
  // Every cell of the zone table, with its first sample, against a brute-force scan.
  const GridSpec spec = GridSpec::ego_centred(240, 240, 0.25);
  const Fan fan = make_fan(Family::clothoid, kFan, 4.0, 0.1);
  const ZoneTable zt = build_zone_table(fan, 0.25, spec);
  for (const std::size_t ti : {0u, 13u, 20u, 40u}) {
    const SampledPath sp = sample(fan.tentacles[ti].path, 0.25);
    std::vector<int> first(spec.cell_count(), -1);
    for (std::size_t j = 0; j < sp.size(); ++j)
      for (int iy = 0; iy < spec.ny; ++iy)
        for (int ix = 0; ix < spec.nx; ++ix)
          if (first[iy * spec.nx + ix] < 0 &&
              in_disk(spec, ix, iy, sp.x[j], sp.y[j], fan.dc * fan.dc))
            first[iy * spec.nx + ix] = static_cast<int>(j);
    std::vector<int> table(spec.cell_count(), -1);
    const TentacleZone& tz = zt.tentacles[ti];
    for (std::uint32_t c = tz.first_chunk; c < tz.first_chunk + tz.chunk_count; ++c) {
      const ZoneChunk& ch = zt.chunks[c];
      std::uint32_t cell = ch.first_cell;
      for (std::uint32_t r = ch.first_run; r < ch.first_run + ch.run_count; ++r)
        for (int b = 0; b < zt.runs[r].len; ++b, ++cell) {
          const int ix = zt.runs[r].word * 64 + zt.runs[r].bit + b;
          ASSERT_EQ(table[zt.runs[r].row * spec.nx + ix], -1) << "cell stored twice";
          table[zt.runs[r].row * spec.nx + ix] = ch.first_sample + zt.offset(cell);
        }
    }
    EXPECT_EQ(table, first) << "tentacle " << ti;
  }
}

TEST(Tables, EachRunKnowsHowItsOffsetsGo) {
  // The fast kernels take an ordered run's least hit offset from its first or last hit cell
  // alone, so the flag must be exactly the offsets' own order; every kind must occur.
  const GridSpec spec = GridSpec::ego_centred(240, 240, 0.25);
  int kinds[3] = {0, 0, 0};
  for (const auto& [v, steer] : {std::pair{4.0, 0.1}, {12.0, -0.3}, {8.0, 0.0}}) {
    const ZoneTable zt = build_zone_table(make_fan(Family::clothoid, kFan, v, steer), 0.25, spec);
    for (const ZoneChunk& ch : zt.chunks) {
      std::uint32_t cell = ch.first_cell;
      for (std::uint32_t r = ch.first_run; r < ch.first_run + ch.run_count; ++r) {
        const ZoneRun& run = zt.runs[r];
        bool rises = true, falls = true;
        for (std::uint32_t b = 1; b < run.len; ++b) {
          rises = rises && zt.offset(cell + b) >= zt.offset(cell + b - 1);
          falls = falls && zt.offset(cell + b) <= zt.offset(cell + b - 1);
        }
        const int expected = rises ? kAscending : falls ? kDescending : kUnordered;
        ASSERT_EQ(run.order, expected) << "run " << r;
        ++kinds[expected];
        cell += run.len;
      }
    }
  }
  for (const int k : kinds) EXPECT_GT(k, 0);
}

struct EngineSet {
  std::shared_ptr<FanTables> tables;
  Planner reference, scalar, fast1, fast2;
};

EngineSet make_engines(Family family, const GridSpec& spec) {
  auto tables = std::make_shared<FanTables>(family, kFan, kPlanner.sample_step, spec, BinSpec{});
  auto with = [&](Engine e, int threads) {
    EngineConfig c;
    c.engine = e;
    c.threads = threads;
    return Planner(family, kFan, kPlanner, spec, c, e == Engine::reference ? nullptr : tables);
  };
  return {tables, with(Engine::reference, 1), with(Engine::scalar, 1), with(Engine::fast, 1),
          with(Engine::fast, 2)};
}

void expect_same(const Decision& ref, const Decision& other, const char* name, double step) {
  SCOPED_TRACE(name);
  ASSERT_EQ(ref.records.size(), other.records.size());
  for (std::size_t i = 0; i < ref.records.size(); ++i) {
    const auto& a = ref.records[i];
    const auto& b = other.records[i];
    ASSERT_EQ(a.navigable, b.navigable) << "tentacle " << i;
    ASSERT_EQ(a.obstacle_distance.has_value(), b.obstacle_distance.has_value()) << "tentacle " << i;
    if (a.obstacle_distance) {
      ASSERT_NEAR(*a.obstacle_distance, *b.obstacle_distance, step) << "tentacle " << i;
    }
    ASSERT_EQ(a.leaves_grid, b.leaves_grid) << "tentacle " << i;
  }
  ASSERT_EQ(ref.selected, other.selected);
  ASSERT_EQ(ref.fallback, other.fallback);
}

// 10,000 grids: 2,500 per case, densities from empty to 600 blobs on a 50 m × 50 m grid.
class Agreement : public ::testing::TestWithParam<Family> {};

TEST_P(Agreement, IdenticalDecisionsOnSeededRandomGrids) {
  const GridSpec spec = GridSpec::ego_centred(200, 200, 0.25);
  EngineSet e = make_engines(GetParam(), spec);
  const int grids = 5000;
  int fallbacks = 0, empty = 0;
  for (int n = 0; n < grids; ++n) {
    const std::uint64_t seed =
        77000 + static_cast<std::uint64_t>(n) + (GetParam() == Family::circular ? 500000 : 0);
    std::mt19937_64 rng(seed);
    const int blobs = n % 10 == 0 ? 0 : static_cast<int>(rng() % 600);
    empty += blobs == 0;
    const OccupancyGrid g = tentacles::testing::random_grid(spec, seed, blobs);
    const BitGrid bits = pack(g);
    const int k = static_cast<int>(rng() % 31), m = static_cast<int>(rng() % 51) - 25;
    const double v = e.tables->speed_at(k), steer = e.tables->steer_at(m);
    SCOPED_TRACE(::testing::Message()
                 << "seed " << seed << " blobs " << blobs << " v " << v << " steer " << steer);
    const ReferencePath ref =
        n % 3 == 0 ? ReferencePath{{{-5, 2}, {20, -3}, {60, 4}}} : ReferencePath::x_axis();
    const Decision r = e.reference.plan(bits, v, steer, ref);
    expect_same(r, e.scalar.plan(bits, v, steer, ref), "scalar", kPlanner.sample_step);
    expect_same(r, e.fast1.plan(bits, v, steer, ref), "fast t1", kPlanner.sample_step);
    expect_same(r, e.fast2.plan(bits, v, steer, ref), "fast t2", kPlanner.sample_step);
    ASSERT_TRUE(e.fast1.last_on_bin());
    fallbacks += r.fallback;
    if (::testing::Test::HasFatalFailure()) return;
  }
  // The set spans both outcomes.
  EXPECT_GT(fallbacks, grids / 20);
  EXPECT_LT(fallbacks, grids - grids / 20);
  EXPECT_GE(empty, grids / 10);
}

INSTANTIATE_TEST_SUITE_P(Families, Agreement, ::testing::Values(Family::clothoid, Family::circular),
                         [](const ::testing::TestParamInfo<Family>& i) {
                           return to_string(i.param);
                         });

TEST(Agreement, OffBinExactMatchesReference) {
  const GridSpec spec = GridSpec::ego_centred(200, 200, 0.25);
  EngineSet e = make_engines(Family::clothoid, spec);
  for (int n = 0; n < 200; ++n) {
    std::mt19937_64 rng(900 + n);
    const OccupancyGrid g =
        tentacles::testing::random_grid(spec, 900 + n, static_cast<int>(rng() % 300));
    const double v = static_cast<double>(rng() % 1500) / 100.0;
    const double steer = (static_cast<double>(rng() % 1001) / 1000.0 - 0.5) * 0.9;
    SCOPED_TRACE(::testing::Message() << "v " << v << " steer " << steer);
    const BitGrid bits = pack(g);
    const Decision r = e.reference.plan(bits, v, steer, ReferencePath::x_axis());
    expect_same(r, e.fast1.plan(bits, v, steer, ReferencePath::x_axis()), "fast exact off-bin",
                0.25);
    if (::testing::Test::HasFatalFailure()) return;
  }
}

TEST(Agreement, FullSizeGridAtSpeed) {
  const GridSpec spec = GridSpec::paper_simulation();
  EngineSet e = make_engines(Family::clothoid, spec);
  for (int n = 0; n < 30; ++n) {
    std::mt19937_64 rng(5000 + n);
    const OccupancyGrid g =
        tentacles::testing::random_grid(spec, 5000 + n, static_cast<int>(rng() % 2000));
    const int k = 20 + static_cast<int>(rng() % 11), m = static_cast<int>(rng() % 51) - 25;
    const BitGrid bits = pack(g);
    const double v = e.tables->speed_at(k), steer = e.tables->steer_at(m);
    const Decision r = e.reference.plan(bits, v, steer, ReferencePath::x_axis());
    expect_same(r, e.fast2.plan(bits, v, steer, ReferencePath::x_axis()), "fast t2 800x800", 0.25);
    if (::testing::Test::HasFatalFailure()) return;
  }
}

TEST(Kernels, EveryAvailableSimdKernelAgrees) {
  const GridSpec spec = GridSpec::ego_centred(200, 200, 0.25);
  EngineSet e = make_engines(Family::clothoid, spec);
  for (const SimdLevel level : simd_levels()) {
    force_simd_level(level);
    const std::string kernel = to_string(level);
    for (int n = 0; n < 300; ++n) {
      std::mt19937_64 rng(31 + n);
      const OccupancyGrid g =
          tentacles::testing::random_grid(spec, 31 + n, static_cast<int>(rng() % 40));
      const BitGrid bits = pack(g);
      const double v = e.tables->speed_at(static_cast<int>(rng() % 31)),
                   steer = e.tables->steer_at(static_cast<int>(rng() % 51) - 25);
      SCOPED_TRACE(kernel);
      expect_same(e.reference.plan(bits, v, steer, ReferencePath::x_axis()),
                  e.fast1.plan(bits, v, steer, ReferencePath::x_axis()), kernel.c_str(), 0.25);
    }
  }
  reset_simd_level();
}

}  // namespace

namespace tentacles {
namespace {

// Planner::reach() is every cell a plan reads: flipping all cells outside it (to occupied, or to
// free) leaves the decision bit-identical, for each family, engine and off-bin mode, on seeded
// random grids and states on and between bins. The closed loop rasterises only the reach.
TEST(Reach, CellsOutsideTheReachDoNotChangeTheDecision) {
  const GridSpec spec = GridSpec::ego_centred(400, 400, 0.25);
  for (const Family family : {Family::clothoid, Family::circular, Family::vh2008}) {
    auto tables = std::make_shared<FanTables>(family, kFan, kPlanner.sample_step, spec, BinSpec{});
    std::vector<std::pair<std::string, Planner>> planners;
    for (const Engine engine : {Engine::reference, Engine::scalar, Engine::fast})
      for (const OffBin off : {OffBin::exact, OffBin::nearest}) {
        if (engine == Engine::reference && off == OffBin::nearest) continue;
        EngineConfig c;
        c.engine = engine;
        c.off_bin = off;
        c.threads = engine == Engine::fast ? 2 : 1;
        planners.emplace_back(to_string(engine) + "/" + to_string(off),
                              Planner(family, kFan, kPlanner, spec, c,
                                      engine == Engine::reference ? nullptr : tables));
      }
    double reach_share = 0.0;
    int plans = 0;
    for (int n = 0; n < 60; ++n) {
      const std::uint64_t seed = 31000 + static_cast<std::uint64_t>(n);
      std::mt19937_64 rng(seed);
      const OccupancyGrid g =
          tentacles::testing::random_grid(spec, seed, static_cast<int>(rng() % 400));
      // Half the states on bin centres, half anywhere in [0, 15] m/s × [−0.45, 0.45] rad.
      const bool on_bin = n % 2 == 0;
      const double v = on_bin ? tables->speed_at(static_cast<int>(rng() % 31))
                              : static_cast<double>(rng() % 1500) / 100.0;
      const double steer = on_bin ? tables->steer_at(static_cast<int>(rng() % 51) - 25)
                                  : (static_cast<double>(rng() % 1001) / 1000.0 - 0.5) * 0.9;
      const ReferencePath ref =
          n % 3 == 0 ? ReferencePath{{{-5, 2}, {20, -3}, {60, 4}}} : ReferencePath::x_axis();
      for (auto& [name, planner] : planners) {
        SCOPED_TRACE(::testing::Message() << to_string(family) << " " << name << " seed " << seed
                                          << " v " << v << " steer " << steer);
        const CellBox box = planner.reach(v, steer);
        ASSERT_FALSE(box.empty());
        ASSERT_EQ(box.ix0, box.clipped(spec).ix0);
        ASSERT_EQ(box.iy1, box.clipped(spec).iy1);
        reach_share += static_cast<double>(box.ix1 - box.ix0 + 1) * (box.iy1 - box.iy0 + 1) /
                       static_cast<double>(spec.cell_count());
        ++plans;
        const Decision d = planner.plan(pack(g), v, steer, ref);
        for (const Cell outside : {Cell::occupied, Cell::free}) {
          OccupancyGrid h = g;
          for (int iy = 0; iy < spec.ny; ++iy)
            for (int ix = 0; ix < spec.nx; ++ix)
              if (!box.contains(ix, iy)) h.at(ix, iy) = outside;
          expect_same(d, planner.plan(pack(h), v, steer, ref), "outside flipped", 0.0);
        }
        if (::testing::Test::HasFatalFailure()) return;
      }
    }
    // The reach is a real saving: on average well under half of this 100 m × 100 m grid.
    EXPECT_LT(reach_share / plans, 0.5) << to_string(family);
  }
}

}  // namespace
}  // namespace tentacles
