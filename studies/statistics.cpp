#include "statistics.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>

#include "tentacles/base/error.hpp"

namespace tentacles::studies {

Interval wilson_interval(int successes, int n, double z) {
  if (n < 0 || successes < 0 || successes > n)
    throw InputError("wilson_interval: " + std::to_string(successes) + " successes out of " +
                     std::to_string(n));
  if (n == 0) return {0.0, 1.0};
  const double p = static_cast<double>(successes) / n, z2 = z * z, nn = n;
  const double denom = 1.0 + z2 / nn;
  const double centre = (p + z2 / (2.0 * nn)) / denom;
  const double half = z * std::sqrt(p * (1.0 - p) / nn + z2 / (4.0 * nn * nn)) / denom;
  return {std::max(0.0, centre - half), std::min(1.0, centre + half)};
}

double median(std::vector<double> v) {
  if (v.empty()) throw InputError("median of no values");
  const std::size_t mid = v.size() / 2;
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(mid), v.end());
  const double upper = v[mid];
  if (v.size() % 2 == 1) return upper;
  return 0.5 * (*std::max_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(mid)) + upper);
}

namespace {

// The q-quantile of sorted values, interpolated linearly between order statistics (R's type 7).
double quantile(const std::vector<double>& sorted, double q) {
  const double h = q * static_cast<double>(sorted.size() - 1);
  const auto lo = static_cast<std::size_t>(std::floor(h));
  const std::size_t hi = std::min(lo + 1, sorted.size() - 1);
  return sorted[lo] + (h - static_cast<double>(lo)) * (sorted[hi] - sorted[lo]);
}

// A uniform index in [0, n) from one 64-bit draw: exact arithmetic, the same on every platform
// (std::uniform_int_distribution's algorithm differs between standard libraries).
__extension__ typedef unsigned __int128 Wide;  // GCC and Clang on 64-bit targets
std::size_t draw_index(std::mt19937_64& rng, std::size_t n) {
  return static_cast<std::size_t>((static_cast<Wide>(rng()) * n) >> 64);
}

}  // namespace

Interval bootstrap_median_interval(const std::vector<double>& d, int resamples, std::uint64_t seed,
                                   double level) {
  if (d.empty()) throw InputError("bootstrap of no values");
  if (resamples < 1) fail_value("bootstrap resamples", resamples, "must be >= 1");
  if (!(level > 0.0 && level < 1.0)) fail_value("bootstrap level", level, "must be in (0, 1)");
  std::mt19937_64 rng(seed);
  std::vector<double> medians(static_cast<std::size_t>(resamples)), sample(d.size());
  for (double& m : medians) {
    for (double& x : sample) x = d[draw_index(rng, d.size())];
    m = median(sample);
  }
  std::sort(medians.begin(), medians.end());
  const double tail = 0.5 * (1.0 - level);
  return {quantile(medians, tail), quantile(medians, 1.0 - tail)};
}

double sign_test_p(int positive, int negative) {
  if (positive < 0 || negative < 0)
    throw InputError("sign test: " + std::to_string(positive) + " positive, " +
                     std::to_string(negative) + " negative");
  const int m = positive + negative, k = std::min(positive, negative);
  if (m == 0) return 1.0;
  // P(X ≤ k), X ~ Binomial(m, ½), summed in log space so that m in the thousands is fine.
  double tail = 0.0;
  for (int i = 0; i <= k; ++i)
    tail += std::exp(std::lgamma(m + 1.0) - std::lgamma(i + 1.0) - std::lgamma(m - i + 1.0) -
                     m * std::log(2.0));
  return std::min(1.0, 2.0 * tail);
}

PairedSummary summarize_pairs(const std::vector<double>& d, std::uint64_t seed, int resamples) {
  PairedSummary s;
  s.n = static_cast<int>(d.size());
  for (const double x : d) {
    if (!std::isfinite(x)) fail_value("paired difference", x, "must be a finite number");
    s.positive += x > 0.0;
    s.negative += x < 0.0;
    s.ties += x == 0.0;
  }
  s.sign_p = sign_test_p(s.positive, s.negative);
  if (d.empty()) return s;
  s.median = median(d);
  s.interval = bootstrap_median_interval(d, resamples, seed);
  return s;
}

std::string brief(double v, int digits) {
  char b[32];
  std::snprintf(b, sizeof b, "%.*g", digits, v);
  return b;
}

Verdict verdict(const PairedSummary& s, Claimed claimed, int min_pairs) {
  const std::string ci = "median " + brief(s.median) + ", 95 % interval [" + brief(s.interval.lo) +
                         ", " + brief(s.interval.hi) + "], n = " + std::to_string(s.n);
  if (s.n == 0) return {"undetermined", "no comparable pairs"};
  const bool below = s.interval.hi<0.0, above = s.interval.lo> 0.0;
  const bool on_claimed = claimed == Claimed::negative ? below : above;
  const bool on_other = claimed == Claimed::negative ? above : below;
  if (on_other) return {"fails", ci + ": excludes 0 against the claim"};
  if (!on_claimed) return {"undetermined", ci + ": contains 0"};
  if (s.n < min_pairs)
    return {"undetermined", ci + ": excludes 0 as claimed, but n < " + std::to_string(min_pairs)};
  return {"holds", ci + ": excludes 0 as claimed"};
}

}  // namespace tentacles::studies
