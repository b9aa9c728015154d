// The critics' fast paths against their per-tentacle definitions, to the last bit: the batched
// nearest reference segment (every kernel) against nearest_on_segments, the clearance lookup
// against the function, and score() against the criteria computed one tentacle at a time.
#include <cmath>
#include <cstring>
#include <random>

#include "tentacles/base/simd.hpp"
#include "tentacles/geometry/nearest_batch.hpp"
#include "tentacles/planner/criteria.hpp"
#include "tentacles/planner/planner.hpp"
#include "test_support.hpp"

using namespace tentacles;

namespace {

bool same_bits(double a, double b) {
  return std::memcmp(&a, &b, sizeof a) == 0;
}

// A random polyline: steps of random length and turn, some of length zero, some points repeated
// so that vertices are shared by equally near segments.
std::vector<Vec2> random_line(std::mt19937_64& rng, int points) {
  std::uniform_real_distribution<double> step(0.0, 8.0), turn(-1.2, 1.2), u(0.0, 1.0);
  std::vector<Vec2> p{{u(rng) * 20 - 10, u(rng) * 20 - 10}};
  double heading = turn(rng);
  for (int i = 1; i < points; ++i) {
    heading += turn(rng);
    const double len = u(rng) < 0.1 ? 0.0 : step(rng);
    p.push_back(p.back() + len * Vec2(std::cos(heading), std::sin(heading)));
  }
  return p;
}

class NearestKernels : public ::testing::TestWithParam<const char*> {
 protected:
  void SetUp() override {
    const SimdLevel level = parse_simd_level(GetParam());
    if (level > simd_supported()) GTEST_SKIP() << GetParam() << " is not available on this CPU";
    force_simd_level(level);
  }
  void TearDown() override { reset_simd_level(); }
};

TEST_P(NearestKernels, EqualTheScalarSearchOnSeededLines) {
  std::mt19937_64 rng(4242);
  std::uniform_real_distribution<double> coord(-40.0, 80.0);
  for (int trial = 0; trial < 3000; ++trial) {
    const std::vector<Vec2> line = random_line(rng, 2 + static_cast<int>(rng() % 60));
    const std::size_t n = 1 + rng() % 45;  // full and partial lane groups
    std::vector<double> x(n), y(n);
    for (std::size_t i = 0; i < n; ++i) {
      // Some points sit exactly on vertices or on the bisector of two segments.
      const std::size_t v = rng() % line.size();
      x[i] = i % 5 == 0 ? line[v].x() : coord(rng);
      y[i] = i % 5 == 0 ? line[v].y() : coord(rng);
    }
    std::vector<NearestSegment> out(n);
    nearest_segments(line, x.data(), y.data(), n, out.data());
    for (std::size_t i = 0; i < n; ++i) {
      const SegmentHit h = nearest_on_segments(line, {x[i], y[i]}, {0, line.size() - 1});
      ASSERT_EQ(out[i].segment, h.segment) << "trial " << trial << " point " << i;
      ASSERT_TRUE(same_bits(out[i].distance2, h.distance2)) << "trial " << trial << " point " << i;
    }
  }
}

bool same_hit(const SegmentHit& a, const SegmentHit& b) {
  return a.segment == b.segment && same_bits(a.t, b.t) && same_bits(a.distance2, b.distance2) &&
         same_bits(a.point.x(), b.point.x()) && same_bits(a.point.y(), b.point.y());
}

// One point against ranges of segments: open and closed lines, extended ends, ranges that wrap
// or cover a closed line more than once, zero-length segments and points on vertices.
TEST_P(NearestKernels, OnePointEqualsTheReferenceOnSeededRanges) {
  std::mt19937_64 rng(777);
  std::uniform_real_distribution<double> coord(-40.0, 80.0);
  for (int trial = 0; trial < 20000; ++trial) {
    const std::vector<Vec2> line = random_line(rng, 2 + static_cast<int>(rng() % 90));
    SegmentRange r;
    r.closed = rng() % 3 == 0;
    r.extend_end = rng() % 2 == 0;
    const std::size_t segments = r.closed ? line.size() : line.size() - 1;
    r.first = rng() % 2 ? 0 : rng() % (2 * segments);
    r.count = rng() % 4 == 0 ? segments : 1 + rng() % (segments + 20);
    const std::size_t v = rng() % line.size();
    const Vec2 p = trial % 4 == 0 ? line[v] : Vec2(coord(rng), coord(rng));
    ASSERT_TRUE(
        same_hit(nearest_on_segments(line, p, r), nearest_on_segments_reference(line, p, r)))
        << "trial " << trial << " closed " << r.closed << " first " << r.first << " count "
        << r.count << " of " << segments;
  }
}

TEST_P(NearestKernels, ALineOfOnlyRepeatedPointsHasNoSegment) {
  const std::vector<Vec2> line{{1, 1}, {1, 1}, {1, 1}};
  const double x = 3, y = 4;
  NearestSegment out;
  nearest_segments(line, &x, &y, 1, &out);
  EXPECT_EQ(out.segment, 0u);
  EXPECT_TRUE(std::isinf(out.distance2));
  const std::vector<Vec2> many(40, Vec2(2, 2));
  const SegmentHit h = nearest_on_segments(many, {x, y}, {3, 39, false, false});
  EXPECT_EQ(h.segment, 3u);
  EXPECT_TRUE(std::isinf(h.distance2));
}

INSTANTIATE_TEST_SUITE_P(Kernels, NearestKernels,
                         ::testing::Values("portable", "avx2", "avx512", "vbmi"),
                         [](const ::testing::TestParamInfo<const char*>& i) {
                           return std::string(i.param);
                         });

TEST(Clearance, TheTableGivesTheFunctionsValues) {
  for (const double half : {5.0, 20.0, 33.3}) {
    for (const double step : {0.25, 0.1, 0.07}) {
      const ClearanceTable table(half, step, 60.0);
      for (int j = 0; j < 1000; ++j) {  // on samples, past the table, and between samples
        for (const double d : {j * step, j * step + 0.3 * step, 0.37 * j}) {
          ASSERT_TRUE(same_bits(table(d), clearance_criterion(d, half)))
              << "half " << half << " step " << step << " d " << d;
        }
      }
      EXPECT_EQ(table(std::nullopt), 0.0);
    }
  }
}

// score() of random classifications on random references, against each criterion's function.
TEST(Critics, ScoresEqualThePerTentacleCriteria) {
  std::mt19937_64 rng(99);
  const FanParams fp{};
  PlannerParams pp{};
  const ClearanceTable table(pp.clearance_half_distance, pp.sample_step,
                             tentacle_length(fp, fp.speed_max));
  for (int trial = 0; trial < 400; ++trial) {
    const double v = 0.5 * static_cast<double>(rng() % 31), steer = 0.02 * (int(rng() % 51) - 25);
    const Fan fan = make_fan(trial % 4 == 3 ? Family::circular : Family::clothoid, fp, v, steer);
    const std::vector<Pose> poses = criterion_poses(fan);
    std::vector<Classification> classes(fan.tentacles.size());
    for (Classification& c : classes) {
      if (rng() % 3 == 0) continue;  // clear
      const std::uint64_t j = rng() % 200;
      c.obstacle_distance = rng() % 5 == 0 ? 0.013 * static_cast<double>(j) : j * pp.sample_step;
      c.navigable = *c.obstacle_distance >= fan.collision_distance;
    }
    std::vector<Vec2> pts = random_line(rng, 2 + static_cast<int>(rng() % 40));
    if (trial % 5 == 0) pts = ReferencePath::x_axis().points;
    const ReferencePath ref{pts};
    pp.heading_weight = trial % 2 ? 1.0 : 0.0;
    for (const ClearanceTable* t : {&table, static_cast<const ClearanceTable*>(nullptr)}) {
      const std::vector<TentacleRecord> r = score(fan, classes, poses, ref, pp, t);
      std::vector<double> dist;
      for (const Pose& p : poses) dist.push_back(trajectory_distance(p, ref, pp.heading_weight));
      const double lo = *std::min_element(dist.begin(), dist.end());
      const double hi = *std::max_element(dist.begin(), dist.end());
      for (std::size_t i = 0; i < r.size(); ++i) {
        SCOPED_TRACE(::testing::Message() << "trial " << trial << " tentacle " << i);
        const double clearance =
            clearance_criterion(classes[i].obstacle_distance, pp.clearance_half_distance);
        const double curvature =
            curvature_criterion(fan.tentacles[i].sharpness, fan.kappa_max, fan.collision_distance);
        const double traj = hi > lo ? (dist[i] - lo) / (hi - lo) : 0.0;
        ASSERT_TRUE(same_bits(r[i].clearance, clearance));
        ASSERT_TRUE(same_bits(r[i].curvature, curvature));
        ASSERT_TRUE(same_bits(r[i].trajectory_distance, dist[i]));
        ASSERT_TRUE(same_bits(r[i].trajectory, traj));
        ASSERT_TRUE(same_bits(r[i].combined, pp.a0 * clearance + pp.a1 * curvature + pp.a2 * traj));
        ASSERT_EQ(r[i].navigable, classes[i].navigable);
        ASSERT_EQ(r[i].index, fan.tentacles[i].index);
      }
    }
  }
}

}  // namespace
