#include "run_jobs.hpp"

#include <map>
#include <string>

#include "mpi_runs.hpp"
#include "tentacles/error.hpp"
#include "tentacles/lru_cache.hpp"
#include "tentacles/run.hpp"
#include "tentacles/scenario_reader.hpp"

namespace tentacles::studies {

namespace {

// Tables of the last few configurations, kept across calls: a tuner that changes only the
// weights (or a sweep over them) reuses the zones already built; a comparison of the five family
// specs keeps all five.
constexpr std::size_t kCachedTableSets = 8;

std::shared_ptr<FanTables> cached_tables(const std::string& key, const SimConfig& c) {
  static LruCache<FanTables> cache(kCachedTableSets);
  return cache.get(key, [&] { return make_tables(c); });
}

}  // namespace

std::vector<RunMetrics> run_jobs(const std::vector<Job>& jobs, int threads) {
  // One table set per configuration of the batch, whatever the cache's size: the jobs of one
  // configuration share the bins as they are built.
  std::map<std::string, std::shared_ptr<FanTables>> sets;
  std::vector<std::shared_ptr<FanTables>> tables;
  for (const Job& j : jobs) {
    const std::string key = tables_key(j.config);
    auto it = sets.find(key);
    if (it == sets.end()) it = sets.emplace(key, cached_tables(key, j.config)).first;
    tables.push_back(it->second);
  }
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
