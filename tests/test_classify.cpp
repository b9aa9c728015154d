// Classification of the reference engine (classify.cpp): hand-built grids with obstacles at known
// places, and seeded property tests of the whole decision.
#include <algorithm>
#include <cmath>
#include <random>

#include "tentacles/planner/classify.hpp"
#include "tentacles/planner/criteria.hpp"
#include "tentacles/planner/planner.hpp"
#include "test_support.hpp"

using namespace tentacles;
using tentacles::testing::plan_reference_on;
using tentacles::testing::random_grid;
using tentacles::testing::set_cell;

namespace {

const FanParams kFan{};
const PlannerParams kPlanner{};
const GridSpec kSpec = GridSpec::paper_simulation();

TEST(Classify, ObstacleOnTheStraightTentacle) {
  OccupancyGrid g(kSpec, Cell::free);
  set_cell(g, 20.1, 0.1, Cell::occupied);  // centre (20.125, 0.125)
  const Decision d = plan_reference_on(g, 6.0, 0.0);
  // dc(6) = 1.72: first s on the 0.25 m grid with (s − 20.125)² + 0.125² ≤ 1.72² is 18.5.
  ASSERT_TRUE(d.records[20].obstacle_distance);
  EXPECT_DOUBLE_EQ(*d.records[20].obstacle_distance, 18.5);
  EXPECT_FALSE(d.records[20].navigable);  // 18.5 < Lc = 24
  EXPECT_NEAR(d.records[20].clearance, 2 - 2 / (1 + std::exp(-std::log(3.0) / 20 * 18.5)), 1e-12);
  // The outermost tentacles swerve clear of it.
  EXPECT_FALSE(d.records[0].obstacle_distance);
  EXPECT_TRUE(d.records[0].navigable);
  EXPECT_NE(d.selected, 20);
  EXPECT_TRUE(d.records[d.selected].navigable);
  EXPECT_FALSE(d.fallback);
}

TEST(Classify, NavigabilityOnBothSidesOfLc) {
  // v = 3: Lc = 6, dc = 1.6. An obstacle cell centred at (x, 0.125) is first seen at
  // s = x − sqrt(1.6² − 0.125²) = x − 1.59511, rounded up to the 0.25 m grid.
  for (const auto& [x, expect_s, navigable] :
       {std::tuple{7.625, 6.25, true}, std::tuple{7.375, 6.0, true},
        std::tuple{7.125, 5.75, false}}) {
    OccupancyGrid g(kSpec, Cell::free);
    set_cell(g, x, 0.1, Cell::occupied);
    const Decision d = plan_reference_on(g, 3.0, 0.0);
    SCOPED_TRACE(x);
    ASSERT_TRUE(d.records[20].obstacle_distance);
    EXPECT_DOUBLE_EQ(*d.records[20].obstacle_distance, expect_s);
    EXPECT_EQ(d.records[20].navigable, navigable);
  }
}

TEST(Classify, UnknownCountsAsOccupied) {
  OccupancyGrid g(kSpec, Cell::free);
  set_cell(g, 10.1, 0.1, Cell::unknown);
  EXPECT_DOUBLE_EQ(*plan_reference_on(g, 6.0, 0.0).records[20].obstacle_distance, 8.5);
}

TEST(Classify, CellsOutsideTheGridAreSkippedAndReported) {
  // A 40 m grid: the 15 m/s fan (100 m long) leaves it, and nothing outside counts.
  OccupancyGrid g(GridSpec::ego_centred(160, 160, 0.25), Cell::free);
  const Decision d = plan_reference_on(g, 15.0, 0.0);
  for (const auto& r : d.records) {
    EXPECT_TRUE(r.leaves_grid);
    EXPECT_TRUE(r.navigable);
  }
  const Decision small = plan_reference_on(OccupancyGrid(kSpec, Cell::free), 3.0, 0.0);
  EXPECT_FALSE(small.records[20].leaves_grid);
}

// Seeded random grids from empty to dense.
class RandomGrids : public ::testing::TestWithParam<int> {};

TEST_P(RandomGrids, OneMoreOccupiedCellNeverIncreasesAnyDistance) {
  const std::uint64_t seed = 1000 + GetParam();
  std::mt19937_64 rng(seed);
  const GridSpec spec = GridSpec::ego_centred(320, 320, 0.25);
  OccupancyGrid g = random_grid(spec, seed, GetParam() * 3);
  const double v = 1.0 + static_cast<double>(rng() % 90) / 10.0;
  const double steer = (static_cast<double>(rng() % 101) / 100.0 - 0.5) * 0.8;
  const Fan fan = make_fan(Family::clothoid, kFan, v, steer);
  const auto samples = sample_fan(fan, 0.25);
  const auto before = classify_reference(samples, fan.dc, fan.collision_distance, pack(g));
  for (int k = 0; k < 20; ++k) {
    g.at(static_cast<int>(rng() % 320), static_cast<int>(rng() % 320)) = Cell::occupied;
    const auto after = classify_reference(samples, fan.dc, fan.collision_distance, pack(g));
    for (std::size_t i = 0; i < after.size(); ++i) {
      SCOPED_TRACE(::testing::Message() << "seed " << seed << " tentacle " << i);
      if (before[i].obstacle_distance) {
        ASSERT_TRUE(after[i].obstacle_distance);
        EXPECT_LE(*after[i].obstacle_distance, *before[i].obstacle_distance);
      }
      if (!before[i].navigable) {
        EXPECT_FALSE(after[i].navigable);
      }
    }
  }
}

TEST_P(RandomGrids, MirroringGridAndSteeringMirrorsTheDecision) {
  const std::uint64_t seed = 2000 + GetParam();
  std::mt19937_64 rng(seed);
  const GridSpec spec = GridSpec::ego_centred(320, 320, 0.25);
  const OccupancyGrid g = random_grid(spec, seed, GetParam() * 2);
  OccupancyGrid m(spec, Cell::free);
  for (int iy = 0; iy < spec.ny; ++iy)
    for (int ix = 0; ix < spec.nx; ++ix) m.at(ix, spec.ny - 1 - iy) = g.at(ix, iy);  // y → −y
  const double v = 1.0 + static_cast<double>(rng() % 140) / 10.0;
  const double steer = (static_cast<double>(rng() % 101) / 100.0 - 0.5) * 0.9;
  for (const Family family : {Family::clothoid, Family::circular}) {
    const Decision a = plan_reference_on(g, v, steer, family);
    const Decision b = plan_reference_on(m, v, -steer, family);
    SCOPED_TRACE(::testing::Message() << "seed " << seed << " v " << v << " steer " << steer);
    const int n = static_cast<int>(a.records.size());
    for (int i = 0; i < n; ++i) {
      EXPECT_EQ(a.records[i].navigable, b.records[n - 1 - i].navigable);
      EXPECT_EQ(a.records[i].obstacle_distance.has_value(),
                b.records[n - 1 - i].obstacle_distance.has_value());
      if (a.records[i].obstacle_distance && b.records[n - 1 - i].obstacle_distance) {
        EXPECT_DOUBLE_EQ(*a.records[i].obstacle_distance, *b.records[n - 1 - i].obstacle_distance);
      }
    }
    EXPECT_EQ(a.fallback, b.fallback);
    if (a.fallback) {
      EXPECT_EQ(a.records[a.selected].obstacle_distance, b.records[b.selected].obstacle_distance);
      continue;
    }
    // Equal scores of a mirrored pair break the same way (lower index) on both sides, so compare
    // only a unique winner.
    const int partner = n - 1 - a.selected;
    if (partner == a.selected ||
        std::abs(a.records[a.selected].combined - a.records[partner].combined) > 1e-9) {
      EXPECT_EQ(a.selected, n - 1 - b.selected);
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Seeds, RandomGrids, ::testing::Range(0, 40));

}  // namespace

namespace {

// Degenerate planning states never produce NaN: v = 0, steering at its limits, every cell
// occupied or none, a reference wholly behind the vehicle or with repeated points, an obstacle
// exactly at Lc; every family and engine.
TEST(Degenerate, NoNaNInAnyDecision) {
  const GridSpec spec = GridSpec::ego_centred(200, 200, 0.25);
  FanParams fp;
  PlannerParams pp;
  ReferencePath behind;
  behind.points = {{-30.0, 5.0}, {-20.0, 5.0}};
  ReferencePath repeated;
  repeated.points = {{0.0, 0.0}, {0.0, 0.0}, {40.0, 0.0}, {40.0, 0.0}};
  const std::vector<ReferencePath> refs = {ReferencePath::x_axis(), behind, repeated};
  for (const Family fam : {Family::clothoid, Family::circular, Family::vh2008})
    for (const Engine eng : {Engine::reference, Engine::scalar, Engine::fast}) {
      EngineConfig ec;
      ec.engine = eng;
      Planner planner(fam, fp, pp, spec, ec);
      for (const double v : {0.0, 6.0, 15.0})
        for (const double steer : {-fp.steer_max, 0.0, fp.steer_max}) {
          const Fan fan = make_fan(fam, fp, v, steer);
          OccupancyGrid at_lc(spec, Cell::free);
          // An obstacle exactly at Lc straight ahead (the cell holding x = Lc).
          set_cell(at_lc, fan.collision_distance, 0.0, Cell::occupied);
          for (const OccupancyGrid& g :
               {OccupancyGrid(spec, Cell::free), OccupancyGrid(spec, Cell::occupied), at_lc})
            for (const ReferencePath& ref : refs) {
              const Decision d = planner.plan(pack(g), v, steer, ref);
              SCOPED_TRACE(to_string(fam) + " " + to_string(eng) + " v " + std::to_string(v) +
                           " steer " + std::to_string(steer));
              ASSERT_GE(d.selected, 0);
              ASSERT_LT(d.selected, static_cast<int>(d.records.size()));
              ASSERT_TRUE(std::isfinite(d.deceleration));
              for (const TentacleRecord& r : d.records) {
                ASSERT_TRUE(std::isfinite(r.combined));
                ASSERT_TRUE(std::isfinite(r.clearance));
                ASSERT_TRUE(std::isfinite(r.trajectory));
                ASSERT_TRUE(std::isfinite(r.trajectory_distance));
              }
            }
        }
    }
}

}  // namespace

namespace {

// disk_blocked() cell by cell: every cell of the region (clipped) in the disk, tested alone.
bool disk_blocked_by_cell(const BitGrid& g, const CellBox& region, double px, double py, double r) {
  const CellBox in = region.clipped(g.spec);
  for (int iy = in.iy0; iy <= in.iy1; ++iy)
    for (int ix = in.ix0; ix <= in.ix1; ++ix)
      if (in_disk(g.spec, ix, iy, px, py, r * r) && g.blocked(ix, iy)) return true;
  return false;
}

}  // namespace

// The disk test the reference offset runs (its rows refined only where the estimate's row, two
// cells wider, holds a blocked cell) finds exactly what the cell-by-cell test finds: on seeded
// sparse grids, points on and off the half-cell lattice, radii that put a blocked cell's centre
// on the circle, regions that cut the disk, and disks beyond the grid's edges.
TEST(Classify, DiskBlockedMatchesTheCellByCellTest) {
  std::mt19937_64 rng(21);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  GridSpec spec = GridSpec::ego_centred(90, 70, 0.3);
  spec.origin_x = -7.7;
  int hits = 0;
  for (int trial = 0; trial < 60; ++trial) {
    OccupancyGrid grid(spec, Cell::free);
    const double density = std::pow(10.0, -3.0 + 2.5 * u(rng));
    for (Cell& c : grid.cells)
      if (u(rng) < density) c = Cell::occupied;
    grid.at(trial % spec.nx, trial % spec.ny) = Cell::occupied;  // at least one
    const BitGrid bits = pack(grid);
    for (int q = 0; q < 300; ++q) {
      double px = spec.origin_x + (u(rng) * 1.2 - 0.1) * spec.nx * spec.resolution;
      double py = spec.origin_y + (u(rng) * 1.2 - 0.1) * spec.ny * spec.resolution;
      if (q % 3 == 1) {  // on the half-cell lattice
        px = spec.origin_x +
             0.5 * spec.resolution * std::round(2.0 * (px - spec.origin_x) / spec.resolution);
        py = spec.origin_y +
             0.5 * spec.resolution * std::round(2.0 * (py - spec.origin_y) / spec.resolution);
      }
      double r = 0.05 + 3.0 * u(rng);
      if (q % 3 == 2) {  // a blocked cell's centre exactly on the circle, or just inside it
        int ix = 0, iy = 0;
        do {
          ix = static_cast<int>(u(rng) * spec.nx);
          iy = static_cast<int>(u(rng) * spec.ny);
        } while (grid.at(ix, iy) == Cell::free);
        r = std::hypot(spec.centre_x(ix) - px, spec.centre_y(iy) - py);
        if (q % 2) r = std::nextafter(r, 0.0);
      }
      CellBox region = CellBox::all(spec);
      if (q % 2) {  // a box that may cut the disk
        const int x0 = static_cast<int>(u(rng) * spec.nx), x1 = static_cast<int>(u(rng) * spec.nx);
        const int y0 = static_cast<int>(u(rng) * spec.ny), y1 = static_cast<int>(u(rng) * spec.ny);
        region = {std::min(x0, x1) - 5, std::min(y0, y1) - 5, std::max(x0, x1) + 5,
                  std::max(y0, y1) + 5};
      }
      const CellBox in = region.clipped(spec);
      const bool expected = disk_blocked_by_cell(bits, in, px, py, r);
      hits += expected;
      ASSERT_EQ(disk_blocked(bits, in, px, py, r), expected)
          << "trial " << trial << " query " << q << " p " << px << "," << py << " r " << r;
    }
  }
  EXPECT_GT(hits, 2000);  // both answers are well represented
  EXPECT_LT(hits, 16000);
}
