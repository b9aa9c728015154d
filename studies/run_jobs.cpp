#include "run_jobs.hpp"

#include <list>
#include <mutex>
#include <string>

#include "mpi_runs.hpp"
#include "tentacles/error.hpp"
#include "tentacles/scenario_io.hpp"

namespace tentacles::studies {

namespace {

// Tables of the last few configurations, kept across calls: a tuner that changes only the
// weights (or a sweep over them) reuses the zones already built. Bounded, most recent first.
constexpr std::size_t kCachedTableSets = 4;

std::shared_ptr<FanTables> cached_tables(const SimConfig& c) {
  static std::mutex mutex;
  static std::list<std::pair<std::string, std::shared_ptr<FanTables>>> cache;
  const std::string key = tables_key(c);
  const std::lock_guard<std::mutex> lock(mutex);
  for (auto it = cache.begin(); it != cache.end(); ++it)
    if (it->first == key) {
      cache.splice(cache.begin(), cache, it);
      return cache.front().second;
    }
  cache.emplace_front(key, make_tables(c));
  if (cache.size() > kCachedTableSets) cache.pop_back();
  return cache.front().second;
}

}  // namespace

std::vector<RunMetrics> run_jobs(const std::vector<Job>& jobs, int threads) {
  std::vector<std::shared_ptr<FanTables>> tables;
  for (const Job& j : jobs) tables.push_back(cached_tables(j.config));
  auto run_one = [&](std::size_t i) {
    return simulate(*jobs[i].scenario, jobs[i].config, tables[i]).metrics;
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
