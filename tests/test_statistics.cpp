// The comparison's statistics against hand-computed cases, and the verdict rules on synthetic
// paired data: a clear win, a clear loss, noise, and too few pairs.
#include <gtest/gtest.h>

#include <random>

#include "statistics.hpp"
#include "tentacles/base/error.hpp"

namespace tentacles::studies {
namespace {

TEST(Statistics, WilsonIntervalMatchesHandComputedCases) {
  // 8 of 10: p = 0.8, z² = 3.8415; centre (0.8 + 0.19207)/1.38415 = 0.71675, half-width
  // 1.96·sqrt(0.016 + 0.0096037)/1.38415 = 0.22658.
  const Interval a = wilson_interval(8, 10);
  EXPECT_NEAR(a.lo, 0.49016, 1e-4);
  EXPECT_NEAR(a.hi, 0.94333, 1e-4);
  // 0 of 10: [0, z²/(n + z²)] = [0, 3.8415/13.8415].
  const Interval b = wilson_interval(0, 10);
  EXPECT_NEAR(b.lo, 0.0, 1e-12);
  EXPECT_NEAR(b.hi, 0.27753, 1e-4);
  const Interval c = wilson_interval(10, 10);  // the mirror image
  EXPECT_NEAR(c.lo, 1.0 - 0.27753, 1e-4);
  EXPECT_NEAR(c.hi, 1.0, 1e-12);
  EXPECT_EQ(wilson_interval(0, 0).hi, 1.0);  // no runs: nothing known
  EXPECT_THROW(wilson_interval(11, 10), InputError);
}

TEST(Statistics, MedianAndSignTestMatchHandComputedCases) {
  EXPECT_EQ(median({3, 1, 2}), 2.0);
  EXPECT_EQ(median({4, 1, 3, 2}), 2.5);
  EXPECT_THROW(median({}), InputError);
  // 9 of 10 one way: 2·(C(10,0) + C(10,1))/2^10 = 22/1024.
  EXPECT_NEAR(sign_test_p(9, 1), 22.0 / 1024.0, 1e-12);
  EXPECT_NEAR(sign_test_p(1, 9), 22.0 / 1024.0, 1e-12);
  EXPECT_EQ(sign_test_p(5, 5), 1.0);  // capped at 1
  EXPECT_EQ(sign_test_p(0, 0), 1.0);
  EXPECT_NEAR(sign_test_p(30, 0), 2.0 / std::pow(2.0, 30), 1e-20);
}

TEST(Statistics, BootstrapMatchesTheExactResamplingDistribution) {
  // Resampling {1, 2, 3}: of the 27 equally likely resamples, 7 have median 1, 13 median 2 and
  // 7 median 3 (p = 0.26 each side), so the 2.5 % and 97.5 % quantiles are 1 and 3.
  const Interval a = bootstrap_median_interval({1, 2, 3}, 10000, 7);
  EXPECT_EQ(a.lo, 1.0);
  EXPECT_EQ(a.hi, 3.0);
  // At 40 % the interval is the 30 % and 70 % quantiles: both 2.
  const Interval b = bootstrap_median_interval({1, 2, 3}, 10000, 7, 0.40);
  EXPECT_EQ(b.lo, 2.0);
  EXPECT_EQ(b.hi, 2.0);
  const Interval c = bootstrap_median_interval({4.5, 4.5, 4.5}, 100, 1);
  EXPECT_EQ(c.lo, 4.5);
  EXPECT_EQ(c.hi, 4.5);
  // Seeded: the same seed gives the same interval, bit for bit.
  std::vector<double> d;
  std::mt19937_64 rng(3);
  std::normal_distribution<double> noise(0.0, 1.0);
  for (int i = 0; i < 50; ++i) d.push_back(noise(rng));
  const Interval e = bootstrap_median_interval(d, 2000, 11),
                 f = bootstrap_median_interval(d, 2000, 11);
  EXPECT_EQ(e.lo, f.lo);
  EXPECT_EQ(e.hi, f.hi);
  EXPECT_LE(e.lo, median(d));
  EXPECT_GE(e.hi, median(d));
  EXPECT_THROW(bootstrap_median_interval({}, 10, 1), InputError);
  EXPECT_THROW(bootstrap_median_interval({1.0}, 0, 1), InputError);
}

// n paired differences: `shift` plus unit normal noise, seeded.
std::vector<double> pairs(int n, double shift, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> noise(0.0, 1.0);
  std::vector<double> d;
  for (int i = 0; i < n; ++i) d.push_back(shift + noise(rng));
  return d;
}

TEST(Statistics, TheVerdictComesFromTheInterval) {
  // A clear win where the claim predicts a lower value (d < 0), and a clear loss.
  const PairedSummary win = summarize_pairs(pairs(40, -2.0, 1), 5);
  EXPECT_LT(win.interval.hi, 0.0);
  EXPECT_LT(win.sign_p, 1e-6);
  EXPECT_EQ(verdict(win, Claimed::negative).verdict, "holds");
  EXPECT_EQ(verdict(win, Claimed::positive).verdict, "fails");
  // Noise without a side: each difference with its mirror image, so the interval contains 0.
  std::vector<double> symmetric = pairs(20, 0.0, 2);
  for (int i = 0; i < 20; ++i) symmetric.push_back(-symmetric[static_cast<std::size_t>(i)]);
  const PairedSummary noise = summarize_pairs(symmetric, 5);
  EXPECT_LT(noise.interval.lo, 0.0);
  EXPECT_GT(noise.interval.hi, 0.0);
  const Verdict v = verdict(noise, Claimed::negative);
  EXPECT_EQ(v.verdict, "undetermined");
  EXPECT_NE(v.reason.find("contains 0"), std::string::npos);
  // A clear win on too few pairs is not yet a verdict.
  const PairedSummary few = summarize_pairs(pairs(12, -2.0, 3), 5);
  EXPECT_LT(few.interval.hi, 0.0);
  const Verdict w = verdict(few, Claimed::negative);
  EXPECT_EQ(w.verdict, "undetermined");
  EXPECT_NE(w.reason.find("n < 30"), std::string::npos);
  EXPECT_EQ(verdict(summarize_pairs({}, 1), Claimed::negative).verdict, "undetermined");
  // Ties count toward n but not toward the sign test.
  const PairedSummary tied = summarize_pairs({0.0, 0.0, 1.0, -1.0}, 1);
  EXPECT_EQ(tied.ties, 2);
  EXPECT_EQ(tied.positive, 1);
  EXPECT_EQ(tied.negative, 1);
  EXPECT_THROW(summarize_pairs({1.0, NAN}, 1), InputError);
}

}  // namespace
}  // namespace tentacles::studies
