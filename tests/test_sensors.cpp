// The grid sources: world rasterisation, the simulated LIDAR, and the real KITTI frame.
#include <cmath>
#include <numbers>
#include <random>

#include "tentacles/perception/point_cloud.hpp"
#include "tentacles/planner/classify.hpp"
#include "tentacles/planner/planner.hpp"
#include "tentacles/sim/lidar.hpp"
#include "tentacles/sim/rasterize.hpp"
#include "tentacles/sim/sensing.hpp"
#include "tentacles/sim/world.hpp"
#include "test_support.hpp"

using namespace tentacles;
using tentacles::testing::expect_input_error;

namespace {

const GridSpec kSpec = GridSpec::paper_simulation();

Cell cell_at(const OccupancyGrid& g, double x, double y) {
  return g.at(static_cast<int>(std::floor((x - g.spec.origin_x) / g.spec.resolution)),
              static_cast<int>(std::floor((y - g.spec.origin_y) / g.spec.resolution)));
}

World straight_road() {
  World w;
  w.has_road = true;
  w.road.centerline = {{-200, 0}, {0, 0}, {400, 0}};
  w.road.width_left = {3.5, 3.5, 3.5};
  w.road.width_right = {3.5, 3.5, 3.5};
  return w;
}

TEST(Rasterize, RoadAndObstaclesAtAVehiclePose) {
  World w = straight_road();
  Obstacle c;
  c.shape = Obstacle::Shape::circle;
  c.center = {60, 0.3};
  c.radius = 1.0;
  Obstacle r;
  r.shape = Obstacle::Shape::rectangle;
  r.center = {40, -1.5};
  r.length = 4.5;
  r.width = 1.8;
  r.heading = 0.3;
  w.obstacles = {c, r};
  const Pose2 pose{20, 1.0, 0.1};
  const OccupancyGrid g = rasterize(w, pose, kSpec);
  // Every cell centre agrees with the geometry, transformed into the vehicle frame.
  int mismatches = 0;
  for (int iy = 0; iy < kSpec.ny; iy += 3)
    for (int ix = 0; ix < kSpec.nx; ix += 3) {
      const Vec2 world = pose.to_world({kSpec.centre_x(ix), kSpec.centre_y(iy)});
      const bool on_road = std::abs(world.y()) <= 3.5;
      const bool in_obstacle = c.contains(world) || r.contains(world);
      const Cell expect = (!on_road || in_obstacle) ? Cell::occupied : Cell::free;
      // Cells cut by an edge may go either way; skip those within half a cell diagonal of one.
      const double edge = std::min({std::abs(std::abs(world.y()) - 3.5),
                                    c.distance(world) + (c.contains(world) ? 1.0 : 0.0),
                                    r.distance(world) + (r.contains(world) ? 1.0 : 0.0)});
      if (edge < 0.18 && !in_obstacle) continue;
      if (g.at(ix, iy) != expect) ++mismatches;
    }
  EXPECT_EQ(mismatches, 0);
  EXPECT_EQ(cell_at(g, pose.to_local({60, 0.3}).x(), pose.to_local({60, 0.3}).y()), Cell::occupied);
}

TEST(Rasterize, MovingObstacleMovesWithTime) {
  World w;
  Obstacle c;
  c.center = {10, 0};
  c.radius = 0.5;
  c.velocity = {0, 2};
  w.obstacles = {c};
  const OccupancyGrid g = rasterize(w.at(1.5), Pose2{}, kSpec);
  EXPECT_EQ(cell_at(g, 10, 3), Cell::occupied);
  EXPECT_EQ(cell_at(g, 10, 0), Cell::free);
}

TEST(Lidar, ShadowsAreUnknownFreeSpaceIsFreeNoGaps) {
  World w;
  Obstacle c;
  c.center = {30, 0};
  c.radius = 2.0;
  w.obstacles = {c};
  LidarParams p;
  p.mount_x = 0.0;
  const OccupancyGrid g = simulate_lidar(w, Pose2{}, kSpec, p, 1);
  EXPECT_EQ(cell_at(g, 15, 0), Cell::free);        // in front of it
  EXPECT_EQ(cell_at(g, 27.9, 0), Cell::occupied);  // its near face
  EXPECT_EQ(cell_at(g, 40, 0), Cell::unknown);     // hidden behind it
  EXPECT_EQ(cell_at(g, 60, 1.0), Cell::unknown);
  EXPECT_EQ(cell_at(g, 40, 10), Cell::free);  // beside the shadow
  // No gaps: every cell within range and outside the shadow cone is free.
  int gaps = 0;
  for (int iy = 0; iy < kSpec.ny; ++iy)
    for (int ix = 0; ix < kSpec.nx; ++ix) {
      const double x = kSpec.centre_x(ix), y = kSpec.centre_y(iy);
      const double r = std::hypot(x, y), bearing = std::atan2(y, x);
      const bool shadow = std::abs(bearing) < std::asin(2.0 / 30.0) + 0.01 && r > 27.5;
      if (r < 99.5 && !shadow && g.at(ix, iy) != Cell::free) ++gaps;
    }
  EXPECT_EQ(gaps, 0);
  // Out of range: unknown.
  EXPECT_EQ(cell_at(g, 99.8, 99.8), Cell::unknown);
}

TEST(Lidar, RoadEdgesAreHitAndNoiseIsSeeded) {
  World w = straight_road();
  LidarParams p;
  p.noise_std = 0.05;
  const OccupancyGrid a = simulate_lidar(w, Pose2{}, kSpec, p, 42);
  const OccupancyGrid b = simulate_lidar(w, Pose2{}, kSpec, p, 42);
  const OccupancyGrid c = simulate_lidar(w, Pose2{}, kSpec, p, 43);
  EXPECT_EQ(a.cells, b.cells);
  EXPECT_NE(a.cells, c.cells);
  EXPECT_EQ(cell_at(a, 10, 0), Cell::free);
  EXPECT_EQ(cell_at(a, 10, 10), Cell::unknown);  // behind the road edge
  const std::vector<double> beams = cast_beams(w, Pose2{}, LidarParams{});
  const double left = beams[beams.size() / 2 + 360];  // 90° to the left of the front axle
  EXPECT_NEAR(left, 3.5, 1e-9);
}

TEST(Lidar, LimitedFieldOfView) {
  LidarParams p;
  p.fov = M_PI / 2;
  p.mount_x = 0;
  const OccupancyGrid g = simulate_lidar(World{}, Pose2{}, kSpec, p, 1);
  EXPECT_EQ(cell_at(g, 20, 0), Cell::free);
  EXPECT_EQ(cell_at(g, 20, 19), Cell::free);
  EXPECT_EQ(cell_at(g, 20, 21), Cell::unknown);
  EXPECT_EQ(cell_at(g, -20, 0), Cell::unknown);
}

TEST(PointCloud, BadFiles) {
  const auto dir = tentacles::testing::temp_dir("clouds");
  auto write = [&](const std::string& name, const std::string& bytes) {
    std::ofstream(dir / name, std::ios::binary) << bytes;
    return dir / name;
  };
  expect_input_error(
      [&] { read_point_cloud(write("a.bin", std::string(17, '\0')), CloudFormat::kitti); },
      "not a whole number");
  expect_input_error([&] { read_point_cloud(write("e.bin", ""), CloudFormat::kitti); }, "empty");
  const float nan_point[4] = {1.0f, NAN, 0.0f, 0.0f};
  expect_input_error(
      [&] {
        read_point_cloud(write("n.bin", std::string(reinterpret_cast<const char*>(nan_point), 16)),
                         CloudFormat::kitti);
      },
      "point 0 coordinate y = nan");
  expect_input_error([&] { read_point_cloud(dir / "none.bin", CloudFormat::nuscenes); },
                     "file not found");
  expect_input_error([] { parse_cloud_format("velodyne"); }, "format = 'velodyne'");
}

// The real KITTI frame 000008: a residential street with parked cars on both sides.
TEST(PointCloud, KittiParkedCarsAreOccupiedAndThePlanStaysInTheStreet) {
  const auto path =
      std::filesystem::path(TENTACLES_TEST_DATA_ROOT) / "lidar/kitti/kitti_000008.bin";
  const PointCloud cloud = read_point_cloud(path, CloudFormat::kitti);
  ASSERT_EQ(cloud.x.size(), 17238u);
  const OccupancyGrid g = cloud_to_grid(cloud, kSpec, default_cloud_params(CloudFormat::kitti));
  auto count = [&](double x0, double x1, double y0, double y1, Cell c) {
    int n = 0;
    for (double x = x0; x < x1; x += 0.25)
      for (double y = y0; y < y1; y += 0.25) n += cell_at(g, x, y) == c;
    return n;
  };
  // Boxes inspected by hand against the camera image: the black car parked on the right, the
  // red and grey cars parked on the left, and the street between them.
  EXPECT_GE(count(5.0, 7.5, -4.5, -3.0, Cell::occupied), 15);  // black car, right
  EXPECT_GE(count(3.5, 6.0, 1.2, 3.0, Cell::occupied), 15);    // red car, left, nearest
  EXPECT_GE(count(6.5, 8.5, 1.5, 3.0, Cell::occupied), 10);    // grey car, left
  EXPECT_GE(count(10.0, 25.0, -3.0, -1.0, Cell::free), 400);   // the street ahead-right is free
  EXPECT_EQ(count(10.0, 25.0, -3.0, -1.0, Cell::unknown), 0);
  EXPECT_EQ(cell_at(g, -20, 0), Cell::unknown);  // behind: outside the camera-cropped view

  const Fan fan = make_fan(Family::clothoid, FanParams{}, 3.0, 0.0);
  const Decision d = plan_reference(fan, pack(g), ReferencePath::x_axis(), PlannerParams{});
  ASSERT_FALSE(d.fallback);
  const TentacleRecord& r = d.records[d.selected];
  EXPECT_TRUE(r.navigable);
  // Its zone is clear up to Lc and beyond: every sample until its first obstacle (or its end) lies
  // on a free cell between the parked cars.
  const double reach = r.obstacle_distance.value_or(fan.length);
  EXPECT_GE(reach, fan.collision_distance);
  const SampledPath sp = sample(fan.tentacles[d.selected].path, 0.25);
  for (std::size_t k = 0; k < sp.size() && sp.s[k] < reach; ++k) {
    EXPECT_EQ(cell_at(g, sp.x[k], sp.y[k]), Cell::free) << "s = " << sp.s[k];
    EXPECT_GT(sp.y[k], -3.0);
    EXPECT_LT(sp.y[k], 1.2);
  }
}

TEST(PointCloud, NuscenesFrameLoads) {
  const auto path =
      std::filesystem::path(TENTACLES_TEST_DATA_ROOT) / "lidar/nuscenes/n015_lidar_top.pcd.bin";
  const PointCloud cloud = read_point_cloud(path, CloudFormat::nuscenes);
  EXPECT_EQ(cloud.x.size(), 34688u);
  const OccupancyGrid g = cloud_to_grid(cloud, kSpec, default_cloud_params(CloudFormat::nuscenes));
  EXPECT_GT(g.count(Cell::occupied), 500u);
  EXPECT_GT(g.count(Cell::free), 20000u);
  EXPECT_EQ(cell_at(g, 0.5, 0.5), Cell::free);  // the blind zone around the sensor
}

}  // namespace

namespace tentacles {
namespace {

// The lane polygon rasterised: free exactly where point_in_polygon() has the cell centre inside.
::testing::AssertionResult fill_matches_point_test(const std::vector<Vec2>& poly,
                                                   const GridSpec& spec) {
  World w;
  w.lanes.push_back(poly);
  const OccupancyGrid g = rasterize(w, {0.0, 0.0, 0.0}, spec);
  for (int iy = 0; iy < spec.ny; ++iy)
    for (int ix = 0; ix < spec.nx; ++ix)
      if ((g.at(ix, iy) == Cell::free) !=
          point_in_polygon(poly, {spec.centre_x(ix), spec.centre_y(iy)}))
        return ::testing::AssertionFailure() << "cell " << ix << "," << iy;
  return ::testing::AssertionSuccess();
}

// The row-by-row polygon fill marks exactly the cells whose centres point_in_polygon() puts
// inside, on seeded random polygons (convex, concave, self-intersecting).
TEST(Rasterise, PolygonFillMatchesThePointTest) {
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(-12.0, 12.0);
  const GridSpec spec = GridSpec::ego_centred(96, 96, 0.25);
  for (int trial = 0; trial < 200; ++trial) {
    std::vector<Vec2> poly;
    const int n = 3 + trial % 7;
    for (int i = 0; i < n; ++i) poly.push_back({u(rng), u(rng)});
    ASSERT_TRUE(fill_matches_point_test(poly, spec)) << "trial " << trial;
  }
}

// The same on polygons whose vertices lie on the half-cell lattice, so that crossings fall exactly
// on cell centres and edges, where an estimate of the first or last cell is off by one; the grid's
// origin and resolution are not powers of two, so that products and quotients round.
TEST(Rasterise, PolygonFillMatchesThePointTestOnTheCellLattice) {
  std::mt19937_64 rng(12);
  std::uniform_int_distribution<int> u(-50, 50);
  GridSpec spec = GridSpec::ego_centred(60, 60, 0.3);
  spec.origin_x = -9.1;
  for (int trial = 0; trial < 300; ++trial) {
    std::vector<Vec2> poly;
    const int n = 3 + trial % 6;
    for (int i = 0; i < n; ++i)
      poly.push_back({spec.origin_x + 0.5 * spec.resolution * (u(rng) + 60),
                      spec.origin_y + 0.5 * spec.resolution * (u(rng) + 60)});
    ASSERT_TRUE(fill_matches_point_test(poly, spec)) << "trial " << trial;
  }
}

// Rasterising (or scanning) a region gives exactly the full grid's cells inside it and unknown
// outside, on seeded random worlds: a road, lanes, a map, obstacles of every shape, one far off.
TEST(Rasterise, RegionMatchesTheFullGridInsideAndIsUnknownOutside) {
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(-40.0, 40.0);
  const GridSpec spec = GridSpec::ego_centred(240, 200, 0.25);
  for (int trial = 0; trial < 60; ++trial) {
    World w;
    if (trial % 3 != 2) w = straight_road();
    if (trial % 3 == 1) w.lanes.push_back({{u(rng), u(rng)}, {u(rng), u(rng)}, {u(rng), u(rng)}});
    if (trial % 4 == 3) {
      const GridSpec map_spec{160, 160, 0.5, -40.0, -40.0};
      w.map = std::make_shared<const OccupancyGrid>(
          tentacles::testing::random_grid(map_spec, 70 + trial, 40));
    }
    for (int k = 0; k < 12; ++k) {
      Obstacle o;
      o.shape = static_cast<Obstacle::Shape>(k % 3);
      o.center = {u(rng), u(rng)};
      if (k == 11) o.center = {1e9, -1e9};  // far outside any grid
      o.radius = 0.05 + std::abs(u(rng)) / 20.0;
      o.length = 0.1 + std::abs(u(rng)) / 8.0;
      o.width = 0.1 + std::abs(u(rng)) / 10.0;
      o.heading = u(rng);
      for (int i = 0; i < 5; ++i) o.points.push_back(o.center + Vec2(u(rng), u(rng)) / 8.0);
      w.obstacles.push_back(o);
    }
    const Pose2 pose{u(rng) / 4.0, u(rng) / 10.0, u(rng) / 20.0};
    std::uniform_int_distribution<int> ix(-20, spec.nx + 20), iy(-20, spec.ny + 20);
    CellBox region;
    region.include(ix(rng), iy(rng));
    region.include(ix(rng), iy(rng));
    LidarParams lidar;
    lidar.noise_std = 0.05;
    lidar.range = 30.0;
    const std::pair<OccupancyGrid, OccupancyGrid> grids[] = {
        {rasterize(w, pose, spec), rasterize(w, pose, spec, region)},
        {simulate_lidar(w, pose, spec, lidar, 9), simulate_lidar(w, pose, spec, lidar, 9, region)}};
    for (const auto& [full, part] : grids)
      for (int y = 0; y < spec.ny; ++y)
        for (int x = 0; x < spec.nx; ++x)
          ASSERT_EQ(part.at(x, y), region.contains(x, y) ? full.at(x, y) : Cell::unknown)
              << "trial " << trial << " cell " << x << "," << y;
  }
}

}  // namespace
}  // namespace tentacles

namespace {

// The world rasterised with no index and no culling: the background, every road quad and lane,
// then the obstacles, inside `region`.
OccupancyGrid rasterise_everything(const World& w, const Pose2& pose, const GridSpec& spec,
                                   const CellBox& region) {
  OccupancyGrid g(spec, Cell::unknown);
  const CellBox roi = region.clipped(spec);
  for (int iy = roi.iy0; iy <= roi.iy1; ++iy)
    for (int ix = roi.ix0; ix <= roi.ix1; ++ix)
      g.at(ix, iy) = w.bounded() ? Cell::occupied : Cell::free;
  if (roi.empty()) return g;
  for (const auto& poly : w.free_area()) {
    std::vector<Vec2> local;
    for (const Vec2& q : poly) local.push_back(pose.to_local(q));
    fill_polygon(g, local, Cell::free, roi);
  }
  for (const Obstacle& o : w.obstacles) add_obstacle(g, o, pose, roi);
  return g;
}

// A closed winding road of 300 m radius, lanelet quads scattered along it, one disc on it.
World winding_loop(std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  World w;
  w.has_road = true;
  w.road.closed = true;
  for (int i = 0; i < 360; ++i) {
    const double a = 2.0 * std::numbers::pi * i / 360.0;
    const double r = 300.0 + 20.0 * std::sin(7.0 * a);
    w.road.centerline.push_back({r * std::cos(a), r * std::sin(a)});
    w.road.width_left.push_back(3.0 + 2.0 * u(rng));
    w.road.width_right.push_back(3.0 + 2.0 * u(rng));
  }
  for (int k = 0; k < 200; ++k) {  // 8 m × 4 m quads beside the road, some far out
    const double a = 2.0 * std::numbers::pi * u(rng), r = 280.0 + 80.0 * u(rng);
    const Vec2 c(r * std::cos(a), r * std::sin(a)), t(-std::sin(a), std::cos(a));
    const Vec2 n(std::cos(a), std::sin(a));
    w.lanes.push_back({c - 4.0 * t - 2.0 * n, c + 4.0 * t - 2.0 * n, c + 4.0 * t + 2.0 * n,
                       c - 4.0 * t + 2.0 * n});
  }
  Obstacle o;
  o.radius = 1.5;
  o.center = {300.0, 5.0};
  w.obstacles = {o};
  return w;
}

}  // namespace

// The map sensor indexes the road's quads and the lanes by their boxes and keeps its grid from
// call to call, refilling only the last region and the new one: at seeded poses, with regions of
// every size (empty, partial, beyond the grid), its grid equals the world rasterised with no index.
TEST(Rasterise, TheMapSensorMatchesTheWorldRasterisedWithoutAnIndex) {
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const World w = winding_loop(rng);
  SensorParams p;
  p.grid_size = 200;
  Sensor sensor(w, p, "loop");
  std::uniform_int_distribution<int> cell(-30, 230);
  for (int trial = 0; trial < 40; ++trial) {
    const double a = 2.0 * std::numbers::pi * u(rng);
    const Pose2 pose{300.0 * std::cos(a), 300.0 * std::sin(a), a + 1.5 + u(rng)};
    CellBox region = CellBox::all(sensor.spec());
    if (trial % 4 == 1) region = {};  // empty
    if (trial % 4 >= 2) {
      region = {};
      region.include(cell(rng), cell(rng));
      region.include(cell(rng), cell(rng));
    }
    const OccupancyGrid& got = sensor.sense(w, 0.0, pose, region, 1);
    const OccupancyGrid want = rasterise_everything(w, pose, sensor.spec(), region);
    ASSERT_EQ(got.cells, want.cells) << "trial " << trial;
    ASSERT_EQ(rasterize(w, pose, sensor.spec(), region).cells, want.cells) << "trial " << trial;
  }
}

// The LIDAR sensor computes each cell's beam and range once for the whole grid; its scans of
// changing regions equal scans that compute them afresh for the region.
TEST(Lidar, TheSensorsPrecomputedCellsGiveTheSameScans) {
  World w = straight_road();
  Obstacle o;
  o.radius = 1.0;
  o.center = {12.0, 1.0};
  w.obstacles = {o};
  SensorParams p;
  p.mode = SensorMode::lidar;
  p.grid_size = 240;
  p.lidar.noise_std = 0.05;
  p.lidar.range = 25.0;
  Sensor sensor(w, p, "road");
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::uniform_int_distribution<int> cell(-20, 260);
  for (int trial = 0; trial < 12; ++trial) {
    const Pose2 pose{10.0 * u(rng), u(rng), 0.2 * u(rng)};
    CellBox region;
    region.include(cell(rng), cell(rng));
    region.include(cell(rng), cell(rng));
    const OccupancyGrid& got = sensor.sense(w, 0.0, pose, region, 3 + trial);
    const OccupancyGrid want = simulate_lidar(w, pose, sensor.spec(), p.lidar, 3 + trial, region);
    ASSERT_EQ(got.cells, want.cells) << "trial " << trial;
  }
}

// Repacking the rows that changed gives the grid packed whole.
TEST(GridPack, RepackedRowsEqualAFreshPack) {
  const GridSpec spec{130, 70, 0.25, -16.25, -8.75};  // rows of 2 words and a part
  OccupancyGrid g = tentacles::testing::random_grid(spec, 3, 30);
  BitGrid bits = pack(g);
  std::mt19937_64 rng(8);
  std::uniform_int_distribution<int> row(0, spec.ny - 1), col(0, spec.nx - 1), value(0, 2);
  for (int trial = 0; trial < 30; ++trial) {
    const int a = row(rng), b = row(rng);
    const int y0 = std::min(a, b), y1 = std::max(a, b);
    for (int k = 0; k < 200; ++k)
      g.at(col(rng), y0 + (k % (y1 - y0 + 1))) = static_cast<Cell>(value(rng));
    repack_rows(g, y0, y1, bits);
    ASSERT_EQ(bits.words, pack(g).words) << "trial " << trial;
    ASSERT_EQ(bits.words, pack_portable(g).words) << "trial " << trial;
  }
}
