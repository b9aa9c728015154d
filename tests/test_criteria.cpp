// The three criteria of the paper's eq. 7-9 (criteria.cpp): the clearance with its misprint fixed,
// the curvature change and the distance to the reference.
#include <cmath>

#include "tentacles/planner/criteria.hpp"
#include "tentacles/planner/planner.hpp"
#include "test_support.hpp"

using namespace tentacles;

namespace {

const FanParams kFan{};

}  // namespace

TEST(Criteria, ClearanceHalfDistanceAndLimits) {
  EXPECT_DOUBLE_EQ(clearance_criterion(std::nullopt, 20.0), 0.0);
  EXPECT_DOUBLE_EQ(clearance_criterion(0.0, 20.0), 1.0);
  EXPECT_NEAR(clearance_criterion(20.0, 20.0), 0.5, 1e-15);  // V(L_0.5) = 0.5, the misprint fixed
  EXPECT_LT(clearance_criterion(500.0, 20.0), 1e-10);
  EXPECT_GT(clearance_criterion(10.0, 20.0), clearance_criterion(11.0, 20.0));
}

TEST(Criteria, CurvatureAndTrajectory) {
  // κ0 = 0: the outermost tentacles have |σ| = κmax/Lc, i.e. V = 0.5; the middle one 0.
  const Fan fan = make_fan(Family::clothoid, kFan, 6.0, 0.0);
  EXPECT_NEAR(
      curvature_criterion(fan.tentacles[0].sharpness, fan.kappa_max, fan.collision_distance), 0.5,
      1e-12);
  EXPECT_NEAR(
      curvature_criterion(fan.tentacles[20].sharpness, fan.kappa_max, fan.collision_distance), 0.0,
      1e-12);
  const ReferencePath ref{{{0, 1}, {10, 1}}};
  EXPECT_NEAR(trajectory_distance({5, 3, 0, 0}, ref, 0.3), 2.0, 1e-12);
  EXPECT_NEAR(trajectory_distance({5, 1, M_PI / 2, 0}, ref, 0.3), 0.3 * M_PI / 2, 1e-12);
  EXPECT_NEAR(trajectory_distance({5, 1, -3 * M_PI / 2 - 2 * M_PI, 0}, ref, 0.3), 0.3 * M_PI / 2,
              1e-12);
  EXPECT_NEAR(trajectory_distance({12, 1, M_PI, 0}, ref, 0.3), 2.0 + 0.3 * M_PI,
              1e-12);  // past the end
}
