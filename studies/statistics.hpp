// The statistics a family comparison is judged by: success rates with their Wilson interval, and
// for a claim the paired per-scenario differences between two families, summarised by their
// median with a seeded bootstrap interval and an exact sign test. The verdict comes from the
// interval, never from a point value.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace tentacles::studies {

struct Interval {
  double lo{0.0}, hi{0.0};
};

inline constexpr double kZ95 = 1.959963984540054;  // the standard normal's 97.5 % quantile

// The Wilson score interval of a binomial proportion: `successes` out of n, at z (95 %: kZ95).
// [0, 1] when n = 0. Refuses successes outside [0, n].
Interval wilson_interval(int successes, int n, double z = kZ95);

// The median of v (the mean of the middle two for an even count). Refuses an empty v.
double median(std::vector<double> v);

// The percentile bootstrap interval of the median of d at `level` (0.95: the 2.5 % and 97.5 %
// quantiles of the resampled medians), from `resamples` resamples drawn with a generator
// seeded by `seed`: the same inputs give the same interval on every machine.
Interval bootstrap_median_interval(const std::vector<double>& d, int resamples, std::uint64_t seed,
                                   double level = 0.95);

// The exact two-sided sign-test p-value of `positive` against `negative` differences (ties are
// left out before): 2·P(X ≤ min) for X ~ Binomial(positive + negative, ½), at most 1.
double sign_test_p(int positive, int negative);

// The paired differences of one claim's metric over the scenarios both families completed
// comparably (d = first family − second).
struct PairedSummary {
  int n{0};
  int positive{0}, negative{0}, ties{0};
  double median{0.0};
  Interval interval;  // bootstrap, of the median
  double sign_p{1.0};
};
inline constexpr int kBootstrapResamples = 10000;
PairedSummary summarize_pairs(const std::vector<double>& d, std::uint64_t seed,
                              int resamples = kBootstrapResamples);

// Which sign of d = first − second the claim predicts.
enum class Claimed { negative, positive };

struct Verdict {
  std::string verdict;  // "holds" | "fails" | "undetermined"
  std::string reason;   // why, with the figures
};
inline constexpr int kMinPairs = 30;
// "holds" when the interval excludes 0 on the claimed side and n ≥ min_pairs; "fails" when it
// excludes 0 on the other side; "undetermined" otherwise.
Verdict verdict(const PairedSummary& s, Claimed claimed, int min_pairs = kMinPairs);

// v with `digits` significant digits, for a figure a reader scans in a reason or a table.
std::string brief(double v, int digits = 4);

}  // namespace tentacles::studies
