// The fan formulas of §II-B/§II-C, checked against hand-derived values at the speeds and steering
// angles of the issue, mirror symmetry, and every bad-input case.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "tentacles/base/error.hpp"
#include "tentacles/planner/fan.hpp"

using namespace tentacles;

namespace {

const FanParams kDefault{};

struct State {
  double v, steer;
};

void PrintTo(const State& s, std::ostream* os) {
  *os << "v=" << s.v << " steer=" << s.steer;
}

class FanFormulas : public ::testing::TestWithParam<State> {};

TEST_P(FanFormulas, ClothoidFanMatchesTheFormulas) {
  const auto [v, steer] = GetParam();
  const Fan fan = make_fan(Family::clothoid, kDefault, v, steer);
  const double length = v > 1 ? 7.0 * v - 5.0 : 2.0;
  const double lc = std::max(v * v / 1.5, 2.0);
  const double klim = std::tan(0.5) / 2.61;
  const double kmax = v > 0 ? std::min(3.0 / (v * v), klim) : klim;
  const double k0 = std::tan(steer) / 2.61;
  const double dc = v < 3 ? 1.4 + 0.2 * v / 3 : 1.6 + 0.6 * (v - 3) / 15;
  EXPECT_DOUBLE_EQ(fan.length, length);
  EXPECT_DOUBLE_EQ(fan.collision_distance, lc);
  EXPECT_DOUBLE_EQ(fan.kappa_limit, klim);
  EXPECT_DOUBLE_EQ(fan.kappa_max, kmax);
  EXPECT_DOUBLE_EQ(fan.kappa0, k0);
  EXPECT_DOUBLE_EQ(fan.dc, dc);
  ASSERT_EQ(fan.tentacles.size(), 41u);
  for (int i = 0; i < 41; ++i) {
    const Tentacle& t = fan.tentacles[i];
    EXPECT_EQ(t.index, i);
    EXPECT_NEAR(t.sharpness, (-kmax - k0) / lc + i * (2 * kmax / lc) / 40, 1e-15);
    EXPECT_DOUBLE_EQ(t.length, length);
    EXPECT_NEAR(t.path.length(), length, 1e-12);
    // The curvature profile is the saturated one everywhere.
    for (double s = 0; s <= length; s += length / 7) {
      const double expect = std::clamp(k0 + t.sharpness * s, -klim, klim);
      EXPECT_NEAR(t.path.eval(s).kappa, expect, 1e-12) << "s = " << s;
    }
  }
  // Tentacles 0 and 40 reach ∓κmax at Lc (unless the limit or the length cuts in first).
  if (lc <= length) {
    EXPECT_NEAR(k0 + fan.tentacles[0].sharpness * lc, -kmax, 1e-12);
    EXPECT_NEAR(k0 + fan.tentacles[40].sharpness * lc, kmax, 1e-12);
  }
}

TEST_P(FanFormulas, CircularFanIgnoresSteering) {
  const auto [v, steer] = GetParam();
  const Fan fan = make_fan(Family::circular, kDefault, v, steer);
  const Fan straight = make_fan(Family::circular, kDefault, v, 0.0);
  EXPECT_DOUBLE_EQ(fan.dc, 3.6);
  ASSERT_EQ(fan.tentacles.size(), 41u);
  for (int i = 0; i < 41; ++i) {
    EXPECT_NEAR(fan.tentacles[i].kappa0, -fan.kappa_max + i * 2 * fan.kappa_max / 40, 1e-15);
    EXPECT_EQ(fan.tentacles[i].sharpness, 0.0);
    EXPECT_EQ(fan.tentacles[i].kappa0, straight.tentacles[i].kappa0);
  }
}

TEST_P(FanFormulas, MirrorSymmetry) {
  const auto [v, steer] = GetParam();
  for (const Family family : {Family::clothoid, Family::circular, Family::vh2008}) {
    const Fan a = make_fan(family, kDefault, v, steer);
    const Fan b = make_fan(family, kDefault, v, -steer);
    const std::size_t n = a.tentacles.size();
    for (std::size_t i = 0; i < n; ++i) {
      const Tentacle& ta = a.tentacles[i];
      const Tentacle& tb = b.tentacles[n - 1 - i];
      EXPECT_NEAR(ta.sharpness, -tb.sharpness, 1e-15);
      for (double s = 0; s <= ta.length; s += ta.length / 5) {
        const Pose pa = ta.path.eval(s), pb = tb.path.eval(s);
        EXPECT_NEAR(pa.x, pb.x, 1e-9);
        EXPECT_NEAR(pa.y, -pb.y, 1e-9);
        EXPECT_NEAR(pa.theta, -pb.theta, 1e-12);
      }
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Grid, FanFormulas,
                         ::testing::Values(State{0, 0}, State{0, 0.3}, State{0, -0.5}, State{1, 0},
                                           State{1, -0.3}, State{3, 0.5}, State{3, 0},
                                           State{6, 0.3}, State{6, -0.3}, State{6, 0}, State{15, 0},
                                           State{15, 0.5}, State{15, -0.5}, State{10, 0.1}));

// The speed up to which a tentacle free for d stays navigable inverts Lc(v) = v²/acmax (eq. 6),
// its scale included; below Lc's floor no speed is.
TEST(FanFormulas, NavigableSpeedInvertsTheCollisionDistance) {
  FanParams p = kDefault;
  EXPECT_DOUBLE_EQ(navigable_speed(p, 24.0), 6.0);  // Lc(6) = 36/1.5
  for (const double lc_scale : {1.0, 0.7, 1.4})
    for (const double v : {2.5, 4.0, 9.5, 15.0}) {
      p.lc_scale = lc_scale;
      EXPECT_NEAR(navigable_speed(p, collision_distance(p, v)), v, 1e-12);
    }
  EXPECT_EQ(navigable_speed(p, p.collision_distance_min - 0.01), 0.0);
  EXPECT_DOUBLE_EQ(collision_distance(p, navigable_speed(p, p.collision_distance_min)),
                   p.collision_distance_min);
}

TEST(FanFormulas, PaperExampleAt6mps) {
  const Fan fan = make_fan(Family::clothoid, kDefault, 6.0, 0.1);
  EXPECT_DOUBLE_EQ(fan.length, 37.0);
  EXPECT_DOUBLE_EQ(fan.collision_distance, 24.0);
  EXPECT_NEAR(fan.kappa0, 0.0384, 5e-5);
  EXPECT_NEAR(fan.kappa_max, 0.0833, 5e-5);
  EXPECT_NEAR(fan.kappa_limit, 0.2093, 5e-5);
  EXPECT_NEAR(fan.dc, 1.72, 1e-12);
  EXPECT_NEAR(fan.tentacles[0].sharpness, -0.00507, 5e-6);
}

TEST(FanFormulas, LengthIsContinuousAt1mps) {
  EXPECT_DOUBLE_EQ(tentacle_length(kDefault, 1.0), 2.0);
  EXPECT_NEAR(tentacle_length(kDefault, 1.0 + 1e-9), 2.0, 1e-7);
}

TEST(Vh2008, SixteenSetsOf81ArcsOrderedRightToLeft) {
  for (double v = 0; v <= 15; v += 0.5) {
    const Fan fan = make_fan(Family::vh2008, kDefault, v, 0.0);
    ASSERT_EQ(fan.tentacles.size(), 81u);
    EXPECT_GE(fan.speed_set, 0);
    EXPECT_LT(fan.speed_set, 16);
    for (std::size_t i = 1; i < 81; ++i)
      EXPECT_LE(fan.tentacles[i - 1].kappa0, fan.tentacles[i].kappa0);
    EXPECT_EQ(fan.tentacles[40].kappa0, 0.0);
  }
  // Set 0 at v_s: base length 8 m and seed radius 8/(1.2π/2) m.
  const Fan slow = make_fan(Family::vh2008, kDefault, 0.25, 0.0);
  EXPECT_EQ(slow.speed_set, 0);
  EXPECT_DOUBLE_EQ(slow.length, 8.0);
  EXPECT_NEAR(slow.tentacles.back().kappa0, 1.2 * M_PI / 2 / 8.0, 1e-12);
  EXPECT_NEAR(slow.tentacles[39].kappa0, -1.2 * M_PI / 2 / 8.0 / std::pow(1.15, 39), 1e-12);
  // The fastest set is straight.
  EXPECT_EQ(make_fan(Family::vh2008, kDefault, 10.0, 0.0).speed_set, 15);
}

void expect_input_error(auto&& f, const std::string& fragment) {
  try {
    f();
    ADD_FAILURE() << "no InputError, expected one mentioning '" << fragment << "'";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(fragment), std::string::npos) << e.what();
  }
}

TEST(FanBadInput, RefusedWithTheParameterAndValue) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  expect_input_error([] { make_fan(Family::clothoid, kDefault, 31, 0); }, "speed = 31");
  expect_input_error([] { make_fan(Family::clothoid, kDefault, -0.1, 0); }, "speed = -0.1");
  expect_input_error([] { make_fan(Family::clothoid, kDefault, 5, 0.51); }, "steer = 0.51");
  expect_input_error([] { make_fan(Family::circular, kDefault, 5, -0.6); }, "steer = -0.6");
  expect_input_error([&] { make_fan(Family::clothoid, kDefault, nan, 0); }, "speed = nan");
  expect_input_error([&] { make_fan(Family::clothoid, kDefault, 5, inf); }, "steer = inf");
  auto with = [](auto mutate) {
    FanParams p;
    mutate(p);
    return p;
  };
  const std::vector<std::pair<FanParams, std::string>> bad = {
      {with([](FanParams& p) { p.count = 1; }), "count = 1"},
      {with([](FanParams& p) { p.count = -5; }), "count = -5"},
      {with([](FanParams& p) { p.wheelbase = 0; }), "wheelbase = 0"},
      {with([](FanParams& p) { p.wheelbase = -2.6; }), "wheelbase = -2.6"},
      {with([&](FanParams& p) { p.wheelbase = nan; }), "wheelbase = nan"},
      {with([](FanParams& p) { p.t0 = 0; }), "t0 = 0"},
      {with([](FanParams& p) { p.L0 = -1; }), "L0 = -1"},
      {with([](FanParams& p) { p.vehicle_width = 0; }), "vehicle_width = 0"},
      {with([](FanParams& p) { p.lateral_accel_max = -3; }), "lateral_accel_max = -3"},
      {with([](FanParams& p) { p.comfort_decel_max = 0; }), "comfort_decel_max = 0"},
      {with([&](FanParams& p) { p.comfort_decel_max = inf; }), "comfort_decel_max = inf"},
      {with([](FanParams& p) { p.collision_distance_min = 0; }), "collision_distance_min = 0"},
      {with([](FanParams& p) { p.steer_max = 2.0; }), "steer_max = 2"},
  };
  for (const auto& item : bad) {
    const FanParams& p = item.first;
    expect_input_error([&] { make_fan(Family::clothoid, p, 5, 0); }, item.second);
  }
  // A length that becomes non-positive through t0 and L0.
  expect_input_error(
      [&] { make_fan(Family::clothoid, with([](FanParams& p) { p.L0 = 20; }), 2, 0); },
      "tentacle length");
  expect_input_error([] { parse_family("spiral"); }, "family = 'spiral'");
}

}  // namespace
