// Ground segmentation and the point-cloud grid: synthetic scans of a modelled 64-ring scanner
// (written and read back in the KITTI format), the real frames, and the fast grid builder
// against the reference ray march.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <functional>
#include <numbers>
#include <random>

#include "tentacles/perception/azimuth.hpp"
#include "tentacles/perception/ground.hpp"
#include "tentacles/perception/point_cloud.hpp"
#include "tentacles/planner/planner.hpp"
#include "test_support.hpp"

using namespace tentacles;

namespace {

const GridSpec kSpec = GridSpec::paper_simulation();
constexpr double kDeg = std::numbers::pi / 180.0;

// The world under the scanner: ground planes z = a + b·x + c·y, each where its predicate holds,
// and boxes standing on them [m, world frame, the sensor at (0, 0, 1.73)].
struct Plane {
  double a, b, c;
  std::function<bool(double, double)> where = [](double, double) { return true; };
};
struct Box {
  double x0, x1, y0, y1, z0, z1;
};
struct Scene {
  std::vector<Plane> ground{{0, 0, 0}};
  std::vector<Box> boxes;
  double pitch{0.0};  // [rad] the sensor's nose up
};

// Distance along the ray o + t·d to the box, or INFINITY (slab method).
double ray_box(const double o[3], const double d[3], const Box& b) {
  const double lo[3] = {b.x0, b.y0, b.z0}, hi[3] = {b.x1, b.y1, b.z1};
  double t0 = 0.0, t1 = INFINITY;
  for (int k = 0; k < 3; ++k) {
    if (std::abs(d[k]) < 1e-12) {
      if (o[k] < lo[k] || o[k] > hi[k]) return INFINITY;
      continue;
    }
    double a = (lo[k] - o[k]) / d[k], c = (hi[k] - o[k]) / d[k];
    if (a > c) std::swap(a, c);
    t0 = std::max(t0, a);
    t1 = std::min(t1, c);
  }
  return t0 <= t1 ? t0 : INFINITY;
}

// A modelled HDL-64E: 64 rings from +2° to −24.8°, 0.2° apart in azimuth, 120 m, 1 cm noise.
PointCloud scan(const Scene& s, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> noise(0.0, 0.01);
  PointCloud c;
  const double o[3] = {0.0, 0.0, 1.73};
  for (int ring = 0; ring < 64; ++ring) {
    const double el = (2.0 - ring * 26.8 / 63) * kDeg;
    for (int k = 0; k < 1800; ++k) {
      const double az = k * 0.2 * kDeg;
      const double ds[3] = {std::cos(el) * std::cos(az), std::cos(el) * std::sin(az), std::sin(el)};
      const double d[3] = {ds[0] * std::cos(s.pitch) - ds[2] * std::sin(s.pitch), ds[1],
                           ds[0] * std::sin(s.pitch) + ds[2] * std::cos(s.pitch)};
      double t = INFINITY;
      for (const Plane& p : s.ground) {
        const double den = d[2] - p.b * d[0] - p.c * d[1];
        if (std::abs(den) < 1e-12) continue;
        const double tp = (p.a + p.b * o[0] + p.c * o[1] - o[2]) / den;
        if (tp > 0 && tp < t && p.where(o[0] + tp * d[0], o[1] + tp * d[1])) t = tp;
      }
      for (const Box& b : s.boxes) t = std::min(t, ray_box(o, d, b));
      if (!(t * std::cos(el) <= 120.0)) continue;  // no return
      t += noise(rng);
      c.x.push_back(static_cast<float>(t * ds[0]));
      c.y.push_back(static_cast<float>(t * ds[1]));
      c.z.push_back(static_cast<float>(t * ds[2]));
    }
  }
  return c;
}

// The scan written as a KITTI .bin and read back, as a user's file would be.
PointCloud through_kitti_file(const PointCloud& c, const std::string& name) {
  const auto path = std::filesystem::temp_directory_path() / ("tentacles_ground_" + name + ".bin");
  write_kitti_cloud(path, c);
  PointCloud back = read_point_cloud(path, CloudFormat::kitti);
  std::filesystem::remove(path);
  return back;
}

Scene flat() {
  return {};
}
Scene uphill() {  // 6 % up from the car's axle on
  return {{{0, 0, 0, [](double x, double) { return x < 0; }},
           {0, 0.06, 0, [](double x, double) { return x >= 0; }}}};
}
Scene crowned() {  // 3 % down to each side of the crown the car drives on
  return {{{0, 0, -0.03, [](double, double y) { return y >= 0; }},
           {0, 0, 0.03, [](double, double y) { return y < 0; }}}};
}
Scene curbed() {  // a road 8 m wide between 15 cm curbs and sidewalks
  Scene s;
  s.boxes = {{-60, 120, 4, 20, 0, 0.15}, {-60, 120, -20, -4, 0, 0.15}};
  return s;
}
Scene boxed() {  // a car-sized box 5 m ahead, parked half in the lane on the left
  Scene s;
  s.boxes = {{5.0, 9.5, 1.5, 3.3, 0.0, 1.5}};
  return s;
}
Scene pitched() {  // flat, the sensor pitched 1.5° nose up
  Scene s;
  s.pitch = 1.5 * kDeg;
  return s;
}

int count(const OccupancyGrid& g, double x0, double x1, double y0, double y1, Cell c) {
  int n = 0;
  for (int iy = 0; iy < g.spec.ny; ++iy)
    for (int ix = 0; ix < g.spec.nx; ++ix) {
      const double x = g.spec.centre_x(ix), y = g.spec.centre_y(iy);
      n += x >= x0 && x <= x1 && y >= y0 && y <= y1 && g.at(ix, iy) == c;
    }
  return n;
}

Decision plan_at_3mps(const OccupancyGrid& g) {
  const Fan fan = make_fan(Family::clothoid, FanParams{}, 3.0, 0.0);
  return plan_reference(fan, pack(g), ReferencePath::x_axis(), PlannerParams{});
}

struct Case {
  const char* name;
  Scene (*scene)();
};
const Case kCases[] = {{"flat", flat},        {"uphill_6pct", uphill}, {"crowned_3pct", crowned},
                       {"curb_15cm", curbed}, {"box", boxed},          {"pitched_1.5deg", pitched}};

TEST(Ground, OnEverySyntheticRoadTheRoadAheadIsFreeAndNavigable) {
  for (const Case& c : kCases) {
    SCOPED_TRACE(c.name);
    const PointCloud cloud = through_kitti_file(scan(c.scene(), 7), c.name);
    const CloudParams p = default_cloud_params(CloudFormat::kitti);
    const OccupancyGrid g = cloud_to_grid(cloud, kSpec, p);

    const Decision d = plan_at_3mps(g);
    ASSERT_FALSE(d.fallback);
    EXPECT_TRUE(d.records[d.selected].navigable);
    if (std::string(c.name) == "box") {
      EXPECT_GE(count(g, 5.0, 5.5, 1.6, 3.2, Cell::occupied), 5);     // its face
      EXPECT_FALSE(d.records[20].navigable);                          // straight ahead
      EXPECT_EQ(count(g, 4.0, 20.0, -3.0, -1.5, Cell::occupied), 0);  // the road beside it
    } else {
      EXPECT_EQ(count(g, 4.0, 25.0, -2.0, 2.0, Cell::occupied), 0);
      EXPECT_EQ(count(g, 4.0, 25.0, -2.0, 2.0, Cell::unknown), 0);
      EXPECT_TRUE(d.records[20].navigable);
    }
  }
}

// The fast builder against the reference ray march: the same occupied cells, and a free cell only
// one of them frees has a ray within one azimuth bin of its square that reaches the square: the
// ray's bin reaches a little beyond the square, the march's steps skip a corner the ray clips, or
// the ray ends inside the square, short of its centre.
void expect_agreement(const PointCloud& cloud, const GridSpec& spec, const CloudParams& p,
                      const char* name) {
  const OccupancyGrid fast = cloud_to_grid(cloud, spec, p);
  const OccupancyGrid ref = cloud_to_grid_reference(cloud, spec, p);
  const GroundSegmentation seg = segment_ground(cloud, p);
  const double bin = 2.0 * std::numbers::pi / p.free_space_bins, two_pi = 2.0 * std::numbers::pi;
  int fast_only = 0, unexplained = 0, ref_only = 0, occupied_differ = 0;
  for (int iy = 0; iy < spec.ny; ++iy)
    for (int ix = 0; ix < spec.nx; ++ix) {
      const Cell a = fast.at(ix, iy), b = ref.at(ix, iy);
      occupied_differ += (a == Cell::occupied) != (b == Cell::occupied);
      ref_only += b == Cell::free && a != Cell::free;
      if (a == b || (a != Cell::free && b != Cell::free)) continue;
      fast_only += a == Cell::free;
      const double x = spec.centre_x(ix) - p.mount_x, y = spec.centre_y(iy) - p.mount_y;
      const double r = std::hypot(x, y), centre = std::atan2(y, x), h = 0.5 * spec.resolution;
      double lo = 0, hi = 0;
      for (const double dx : {-h, h})
        for (const double dy : {-h, h}) {
          double d = std::atan2(y + dy, x + dx) - centre;
          d -= two_pi * std::round(d / two_pi);
          lo = std::min(lo, d);
          hi = std::max(hi, d);
        }
      bool explained = false;
      for (std::size_t i = 0; i < cloud.x.size() && !explained; ++i) {
        const PointClass l = seg.label[i];  // the returns that cast a ray
        if (l != PointClass::ground && l != PointClass::low && l != PointClass::obstacle) continue;
        double d = std::atan2(cloud.y[i], cloud.x[i]) - centre;
        d -= two_pi * std::round(d / two_pi);
        explained = d >= lo - bin && d <= hi + bin && seg.range[i] > r - h * std::numbers::sqrt2;
      }
      unexplained += !explained;
    }
  std::printf("%-16s fast and reference differ in %d of %zu free cells (%.2f %%)\n", name,
              fast_only + ref_only, ref.count(Cell::free),
              100.0 * (fast_only + ref_only) / static_cast<double>(ref.count(Cell::free)));
  EXPECT_EQ(occupied_differ, 0);
  EXPECT_EQ(unexplained, 0);
  // And they are few: within 4 % of the free cells (measured: 0 on the synthetic scans at 400²,
  // 1.5 % on KITTI and 3.0 % on nuScenes at 800², where its 32 rings leave wide gaps).
  EXPECT_LE(fast_only + ref_only, 0.04 * static_cast<double>(ref.count(Cell::free)));
}

TEST(Ground, TheFastGridAgreesWithTheReferenceRayMarch) {
  const GridSpec small = GridSpec::paper_experiment();  // 400²: the march is slow
  for (const Case& c : kCases) {
    SCOPED_TRACE(c.name);
    expect_agreement(scan(c.scene(), 11), small, default_cloud_params(CloudFormat::kitti), c.name);
  }
  const auto root = std::filesystem::path(TENTACLES_TEST_DATA_ROOT) / "lidar";
  expect_agreement(read_point_cloud(root / "kitti/kitti_000008.bin", CloudFormat::kitti), kSpec,
                   default_cloud_params(CloudFormat::kitti), "kitti");
  expect_agreement(
      read_point_cloud(root / "nuscenes/n015_lidar_top.pcd.bin", CloudFormat::nuscenes), kSpec,
      default_cloud_params(CloudFormat::nuscenes), "nuscenes");
}

// The flat band this model replaced sees a wall where the 6 % road rises past it; the local model
// sees road.
TEST(Ground, AFlatBandBlocksTheUphillRoadTheLocalModelKeeps) {
  const PointCloud cloud = scan(uphill(), 3);
  CloudParams p = default_cloud_params(CloudFormat::kitti);
  EXPECT_EQ(count(cloud_to_grid(cloud, kSpec, p), 4.0, 25.0, -2.0, 2.0, Cell::occupied), 0);
  p.ground_model = GroundModel::flat;
  const OccupancyGrid flat_grid = cloud_to_grid(cloud, kSpec, p);
  EXPECT_GT(count(flat_grid, 4.0, 25.0, -2.0, 2.0, Cell::occupied), 100);
  EXPECT_FALSE(plan_at_3mps(flat_grid).records[20].navigable);
}

// The local model: a 15 cm curb is ground by default (0.3 m) and an obstacle once the threshold is
// below it; the road between the curbs stays free either way.
TEST(Ground, ACurbCountsWhenConfigured) {
  const PointCloud cloud = scan(curbed(), 5);
  CloudParams p = default_cloud_params(CloudFormat::kitti);
  p.ground_model = GroundModel::local;
  EXPECT_EQ(count(cloud_to_grid(cloud, kSpec, p), 5.0, 15.0, 4.1, 6.0, Cell::occupied), 0);
  p.obstacle_min_height = 0.1;
  const OccupancyGrid g = cloud_to_grid(cloud, kSpec, p);
  const int sidewalk = count(g, 5.0, 15.0, 4.1, 6.0, Cell::occupied) +
                       count(g, 5.0, 15.0, -6.0, -4.1, Cell::occupied);
  EXPECT_GT(sidewalk, 300);  // of 2 × 40 × 7 cells
  EXPECT_EQ(count(g, 4.0, 25.0, -3.5, 3.5, Cell::occupied), 0);
  const Decision d = plan_at_3mps(g);
  ASSERT_FALSE(d.fallback);
  EXPECT_TRUE(d.records[20].navigable);
}

// The zones model fits the raised sidewalk a plane of its own, as SemanticKITTI counts sidewalks
// ground: it stays ground and free, even with the obstacle threshold below the curb, and so does
// the road.
TEST(Ground, TheZonesModelKeepsARaisedSidewalkGround) {
  const PointCloud cloud = scan(curbed(), 5);
  CloudParams p = default_cloud_params(CloudFormat::kitti);
  ASSERT_EQ(p.ground_model, GroundModel::zones);
  for (const double threshold : {0.3, 0.1}) {
    p.obstacle_min_height = threshold;
    const OccupancyGrid g = cloud_to_grid(cloud, kSpec, p);
    EXPECT_LE(count(g, 5.0, 15.0, 4.5, 6.0, Cell::occupied) +
                  count(g, 5.0, 15.0, -6.0, -4.5, Cell::occupied),
              10);  // of 2 × 40 × 6 cells
    EXPECT_EQ(count(g, 4.0, 25.0, -3.5, 3.5, Cell::occupied), 0);
    EXPECT_TRUE(plan_at_3mps(g).records[20].navigable);
  }
}

// The real nuScenes frame: the lane ahead and the one beside it, between the truck parked on the
// left and the barriers on the right (drawn by hand from the camera image), hold the ground rings
// the flat band made obstacles; the local model frees them.
TEST(Ground, TheNuscenesRoadAheadIsFree) {
  const PointCloud cloud = read_point_cloud(
      std::filesystem::path(TENTACLES_TEST_DATA_ROOT) / "lidar/nuscenes/n015_lidar_top.pcd.bin",
      CloudFormat::nuscenes);
  CloudParams p = default_cloud_params(CloudFormat::nuscenes);
  const int after = count(cloud_to_grid(cloud, kSpec, p), 4.0, 20.0, -6.0, 2.5, Cell::occupied);
  p.ground_model = GroundModel::flat;
  const int before = count(cloud_to_grid(cloud, kSpec, p), 4.0, 20.0, -6.0, 2.5, Cell::occupied);
  std::printf("nuScenes drivable area, occupied cells: flat %d, local %d\n", before, after);
  EXPECT_GT(before, 100);
  EXPECT_LE(after, 5);
  p.ground_model = GroundModel::local;
  const Decision d = plan_at_3mps(cloud_to_grid(cloud, kSpec, p));
  ASSERT_FALSE(d.fallback);
  EXPECT_TRUE(d.records[20].navigable);
}

TEST(Ground, AzimuthIsWithinItsBoundOfAtan2) {
  std::mt19937_64 rng(17);
  std::uniform_real_distribution<float> u(-200.0f, 200.0f);
  for (int k = 0; k < 100000; ++k) {
    const float x = u(rng), y = u(rng);
    double want = std::atan2(double(y), double(x));
    if (want < 0) want += 2.0 * std::numbers::pi;
    const float got = azimuth(x, y);
    ASSERT_GE(got, 0.0f);
    ASSERT_LE(got, 2.0f * std::numbers::pi_v<float>);
    double d = std::abs(got - want);
    d = std::min(d, 2.0 * std::numbers::pi - d);
    ASSERT_LT(d, 1e-6) << x << ", " << y;
  }
  EXPECT_EQ(azimuth(1, 0), 0.0f);
  EXPECT_EQ(azimuth(0, 0), 0.0f);
}

TEST(Ground, BadParametersAreRefused) {
  using tentacles::testing::expect_input_error;
  const PointCloud cloud = scan(flat(), 1);
  CloudParams p;
  // A model's name is refused where one can enter: a params file (and the flags, from the table).
  expect_input_error(
      [&] {
        apply_json(cloud_fields(), {{"ground_model", "plane"}}, "", "params.json", p);
      },
      "ground_model");
  p = CloudParams{};
  p.ground_bin = 0.0;
  expect_input_error([&] { segment_ground(cloud, p); }, "ground_bin");
  p = CloudParams{};
  p.free_space_bins = 0;
  expect_input_error([&] { cloud_to_grid(cloud, kSpec, p); }, "free_space_bins");
  p = CloudParams{};
  p.ground_tolerance = NAN;
  expect_input_error([&] { cloud_to_grid(cloud, kSpec, p); }, "ground_tolerance");
  p = CloudParams{};
  p.ground_sectors = 36000;
  p.ground_bin = 0.05;
  expect_input_error([&] { segment_ground(cloud, p); }, "polar cells");
}

// Returns far beyond any scanner's range (a fuzzer's 7e12 m) share the ground model's last bin:
// no overflow, and the grid is the scan's without them.
TEST(Ground, FarReturnsShareTheLastBin) {
  PointCloud cloud = scan(flat(), 2);
  const OccupancyGrid before = cloud_to_grid(cloud, kSpec, CloudParams{});
  for (const float far : {7.26e12f, -3e30f, 1e38f}) {
    cloud.x.push_back(far);
    cloud.y.push_back(0.5f * far);
    cloud.z.push_back(0.0f);
  }
  const GroundSegmentation seg = segment_ground(cloud, CloudParams{});
  EXPECT_EQ(seg.label.size(), cloud.x.size());
  const OccupancyGrid after = cloud_to_grid(cloud, kSpec, CloudParams{});
  EXPECT_EQ(after.count(Cell::occupied), before.count(Cell::occupied));
}

}  // namespace
