#include "run_jobs.hpp"

#include <string>

#include "mpi_runs.hpp"
#include "tentacles/error.hpp"
#include "tentacles/lru_cache.hpp"
#include "tentacles/run.hpp"
#include "tentacles/scenario_reader.hpp"

namespace tentacles::studies {

namespace {

// Tables of the last few configurations, kept across calls: a tuner that changes only the
// weights (or a sweep over them) reuses the zones already built.
constexpr std::size_t kCachedTableSets = 4;

std::shared_ptr<FanTables> cached_tables(const SimConfig& c) {
  static LruCache<FanTables> cache(kCachedTableSets);
  return cache.get(tables_key(c), [&] { return make_tables(c); });
}

}  // namespace

std::vector<RunMetrics> run_jobs(const std::vector<Job>& jobs, int threads) {
  std::vector<std::shared_ptr<FanTables>> tables;
  for (const Job& j : jobs) tables.push_back(cached_tables(j.config));
  auto run_one = [&](std::size_t i) {
    return run_scenario(*jobs[i].scenario, jobs[i].config, tables[i]).metrics;
  };
  if (mpi::active()) return mpi::run_distributed(jobs.size(), run_one);

  const int n = static_cast<int>(jobs.size());
  std::vector<RunMetrics> out(jobs.size());
  std::vector<std::string> errors(jobs.size());
#pragma omp parallel for num_threads(threads) schedule(dynamic) if (threads > 1)
  for (int i = 0; i < n; ++i) {
    const auto k = static_cast<std::size_t>(i);
    try {
      out[k] = run_one(k);
    } catch (const std::exception& e) {
      errors[k] = e.what();
    }
  }
  for (std::size_t k = 0; k < errors.size(); ++k)
    if (!errors[k].empty()) throw InputError(jobs[k].scenario->source + ": " + errors[k]);
  return out;
}

}  // namespace tentacles::studies
