// tentacles_bench: per-stage and per-cycle microbenchmarks (Google Benchmark).
#include <benchmark/benchmark.h>

#include "tentacles/fan.hpp"

namespace {

using namespace tentacles;

// Exact fan generation (no tables): 41 saturated clothoids, sampled every 0.25 m.
void fan_exact(benchmark::State& state, Family family, double speed) {
  const FanParams params;
  for (auto _ : state) {
    const Fan fan = make_fan(family, params, speed, 0.1);
    std::size_t points = 0;
    for (const Tentacle& t : fan.tentacles) points += sample(t.path, 0.25).size();
    benchmark::DoNotOptimize(points);
  }
  state.SetItemsProcessed(state.iterations() * params.count);
}

const bool registered = [] {
  for (const Family family : {Family::clothoid, Family::circular})
    for (const double v : {3.0, 6.0, 10.0, 15.0})
      benchmark::RegisterBenchmark(
          ("FanExact/" + to_string(family) + "/v" + std::to_string(static_cast<int>(v))).c_str(),
          fan_exact, family, v)
          ->Unit(benchmark::kMicrosecond);
  return true;
}();

}  // namespace

BENCHMARK_MAIN();
