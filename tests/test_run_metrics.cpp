// The run's metrics (run_metrics.cpp): the percentile the latency figures quote.
#include <vector>

#include "tentacles/sim/run_metrics.hpp"
#include "test_support.hpp"

using namespace tentacles;

TEST(Metrics, PercentileTakesTheElementAtTheQuantile) {
  const std::vector<double> v = {1, 2, 3, 4, 5, 6, 7, 8, 9, 10};
  EXPECT_EQ(percentile(v, 0.5), 6.0);
  EXPECT_EQ(percentile(v, 0.99), 10.0);
  EXPECT_EQ(percentile(v, 0.0), 1.0);
  EXPECT_EQ(percentile(v, 1.0), 10.0);
  EXPECT_EQ(percentile({}, 0.5), 0.0);
}
