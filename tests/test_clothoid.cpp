// Clothoid accuracy against an independent reference: composite Simpson in long double with a fine
// step, and the closed forms of the line and the circle.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "tentacles/base/tolerances.hpp"
#include "tentacles/geometry/clothoid.hpp"

using namespace tentacles;

namespace {

struct RefPoint {
  long double x, y;
};

// ∫0^s (cos, sin)(θ0 + κ0 t + σ t²/2) dt by composite Simpson, 20000 panels per 100 m, in long
// double: error ≈ L h⁴ max|f⁗| / 180, below 1e-12 m for the curvatures tested here.
RefPoint reference(const Clothoid& c, long double s) {
  const int n = 2 * static_cast<int>(std::ceil(s * 100.0L)) + 2;
  const long double h = s / n;
  long double sx = 0, sy = 0;
  for (int i = 0; i <= n; ++i) {
    const long double t = i * h;
    const long double th = c.theta0 + c.kappa0 * t + 0.5L * c.sigma * t * t;
    const long double w = (i == 0 || i == n) ? 1 : (i % 2 ? 4 : 2);
    sx += w * cosl(th);
    sy += w * sinl(th);
  }
  return {c.x0 + sx * h / 3, c.y0 + sy * h / 3};
}

struct Case {
  const char* name;
  Clothoid c;
};

class ClothoidAccuracy : public ::testing::TestWithParam<Case> {};

TEST_P(ClothoidAccuracy, MatchesReferenceOver100m) {
  const Clothoid& c = GetParam().c;
  for (double s = 0.0; s <= 100.0; s += 6.25) {
    SCOPED_TRACE(s);
    const Pose p = c.eval(s);
    const RefPoint r = reference(c, s);
    EXPECT_NEAR(p.x, static_cast<double>(r.x), kClothoidPositionTol);
    EXPECT_NEAR(p.y, static_cast<double>(r.y), kClothoidPositionTol);
    EXPECT_DOUBLE_EQ(p.theta, c.theta(s));
  }
}

INSTANTIATE_TEST_SUITE_P(Cases, ClothoidAccuracy,
                         ::testing::Values(Case{"line", {0, 0, 0, 0, 0, 100}},
                                           Case{"line_tilted", {1, -2, 0.7, 0, 0, 100}},
                                           Case{"near_line", {0, 0, 0, 1e-12, 1e-15, 100}},
                                           Case{"circle", {0, 0, 0, 0.2, 0, 100}},
                                           Case{"circle_right", {0, 0, 0.3, -0.15, 0, 100}},
                                           Case{"near_circle", {0, 0, 0, 0.1, 1e-13, 100}},
                                           Case{"clothoid", {0, 0, 0, 0.0384, -0.00507, 100}},
                                           Case{"clothoid_steep", {3, 4, -1.0, -0.2, 0.004, 100}},
                                           Case{"pure_spiral", {0, 0, 0, 0, 0.001, 100}}),
                         [](const ::testing::TestParamInfo<Case>& tp) {
                           return std::string(tp.param.name);
                         });

TEST(Clothoid, CircleClosedForm) {
  const double k = 0.05;
  const Clothoid c{0, 0, 0, k, 0, 100};
  for (double s = 0; s <= 100; s += 3.3) {
    const Pose p = c.eval(s);
    EXPECT_NEAR(p.x, std::sin(k * s) / k, kClothoidPositionTol);
    EXPECT_NEAR(p.y, (1 - std::cos(k * s)) / k, kClothoidPositionTol);
  }
}

TEST(Clothoid, FromRestartsOnTheSameCurve) {
  const Clothoid c{0, 0, 0.2, 0.03, -0.002, 80};
  const Clothoid d = c.from(30.0);
  const Pose a = c.eval(55.0), b = d.eval(25.0);
  EXPECT_NEAR(a.x, b.x, 1e-12);
  EXPECT_NEAR(a.y, b.y, 1e-12);
  EXPECT_NEAR(a.theta, b.theta, 1e-12);
  EXPECT_NEAR(a.kappa, b.kappa, 1e-15);
}

TEST(SaturatedClothoid, ClothoidThenArcAtTheLimit) {
  const double lim = 0.2, k0 = 0.1, sigma = 0.01, length = 30;
  const ClothoidPath path = saturated_clothoid(k0, sigma, length, lim);
  ASSERT_EQ(path.segments.size(), 2u);
  EXPECT_NEAR(path.segments[0].length, 10.0, 1e-12);
  EXPECT_NEAR(path.length(), length, 1e-12);
  EXPECT_NEAR(path.eval(5).kappa, 0.15, 1e-12);
  EXPECT_NEAR(path.eval(20).kappa, lim, 1e-12);
  // The arc part is a circle of radius 1/lim continuing the clothoid's end pose.
  const Pose e = path.eval(10.0);
  const Pose f = path.eval(25.0);
  const double th = e.theta + lim * 15.0;
  EXPECT_NEAR(f.x, e.x + (std::sin(th) - std::sin(e.theta)) / lim, 1e-9);
  EXPECT_NEAR(f.y, e.y - (std::cos(th) - std::cos(e.theta)) / lim, 1e-9);
  // And the clothoid part matches the reference.
  const RefPoint r = reference(Clothoid{0, 0, 0, k0, sigma, 10}, 10.0L);
  EXPECT_NEAR(e.x, static_cast<double>(r.x), kClothoidPositionTol);
  EXPECT_NEAR(e.y, static_cast<double>(r.y), kClothoidPositionTol);
}

TEST(SaturatedClothoid, NegativeSideAndUnsaturated) {
  EXPECT_EQ(saturated_clothoid(0.0, -0.02, 20, 0.2).segments.size(), 2u);
  EXPECT_NEAR(saturated_clothoid(0.0, -0.02, 20, 0.2).eval(20).kappa, -0.2, 1e-15);
  EXPECT_EQ(saturated_clothoid(0.0, 0.001, 20, 0.2).segments.size(), 1u);
  // Starting at the limit and driven further: an arc from s = 0.
  const ClothoidPath at_limit = saturated_clothoid(0.2, 0.01, 10, 0.2);
  ASSERT_EQ(at_limit.segments.size(), 1u);
  EXPECT_EQ(at_limit.segments[0].sigma, 0.0);
}

TEST(SaturatedClothoid, CurvatureAloneIsTheEvaluatedOne) {
  // The steering command reads κ(s) alone: the same bits as eval(s).kappa, on both segments,
  // at their join, and clamped outside [0, length].
  for (const auto& [k0, sigma] : {std::pair{0.0, 0.02}, {0.1, -0.03}, {-0.05, 0.0}, {0.2, 0.01}}) {
    const ClothoidPath path = saturated_clothoid(k0, sigma, 20, 0.2);
    for (double s = -1.0; s <= 21.0; s += 0.0625)
      ASSERT_EQ(path.kappa(s), path.eval(s).kappa) << "s " << s;
  }
  EXPECT_EQ(ClothoidPath{}.kappa(1.0), 0.0);
}

TEST(Sample, EveryStepAndExactlyAtTheEnd) {
  const ClothoidPath path = saturated_clothoid(0.01, 0.001, 10.1, 0.2);
  const SampledPath sp = sample(path, 0.25);
  ASSERT_EQ(sp.size(), 42u);  // 0, 0.25, ..., 10.0, then 10.1
  EXPECT_EQ(sp.s.front(), 0.0);
  EXPECT_EQ(sp.s.back(), 10.1);
  EXPECT_DOUBLE_EQ(sp.s[40], 10.0);
  for (std::size_t k = 0; k < sp.size(); ++k) {
    const Pose p = path.eval(sp.s[k]);
    EXPECT_NEAR(sp.x[k], p.x, 1e-12);
    EXPECT_NEAR(sp.y[k], p.y, 1e-12);
  }
  const SampledPath exact = sample(saturated_clothoid(0, 0, 37.0, 0.2), 0.25);
  EXPECT_EQ(exact.size(), 149u);
  EXPECT_EQ(exact.s.back(), 37.0);
}

TEST(Sample, AcrossTheSaturationPoint) {
  const ClothoidPath path = saturated_clothoid(-0.1, -0.02, 40, 0.2);
  const SampledPath sp = sample(path, 0.25);
  for (std::size_t k = 0; k < sp.size(); ++k) {
    const Pose p = path.eval(sp.s[k]);
    EXPECT_NEAR(sp.x[k], p.x, 1e-11);
    EXPECT_NEAR(sp.y[k], p.y, 1e-11);
    EXPECT_NEAR(sp.kappa[k], std::max(-0.2, -0.1 - 0.02 * sp.s[k]), 1e-12);
  }
}

}  // namespace
