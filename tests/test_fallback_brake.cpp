// The fallback brake (agent/fallback_brake.hpp): the planner's deceleration, at least the
// holding brake, at most what the vehicle can brake; none while a tentacle is navigable.
#include <gtest/gtest.h>

#include "tentacles/agent/fallback_brake.hpp"

using namespace tentacles;

TEST(FallbackBrake, ThePlannersDecelerationBetweenTheHoldAndTheVehiclesLimit) {
  VehicleParams v;
  Decision d;
  d.deceleration = 3.0;
  EXPECT_EQ(fallback_brake(d, v), 0.0);  // a tentacle is navigable
  d.fallback = true;
  EXPECT_EQ(fallback_brake(d, v), 3.0);
  d.deceleration = 0.0;  // stopped: the holding brake
  EXPECT_EQ(fallback_brake(d, v), kHoldDecel);
  d.deceleration = 50.0;  // more than the car can
  EXPECT_EQ(fallback_brake(d, v), v.decel_max);
}
