#include "run_jobs.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <mutex>
#include <numeric>
#include <string>

#include "mpi_runs.hpp"
#include "tentacles/base/error.hpp"
#include "tentacles/base/lru_cache.hpp"
#include "tentacles/formats/run.hpp"
#include "tentacles/formats/scenario_reader.hpp"
#include "tentacles/sim/agents.hpp"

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

// How long each scenario and family last took [s], kept across calls: a tuner runs the same
// scenarios every evaluation, and starting the longest first keeps the threads from waiting on
// one long run at the end (longest processing time first). Only the order changes, not a result.
class RunTimes {
 public:
  // Job indices, the longest known first; unknown ones before them all, in job order.
  std::vector<std::size_t> order(const std::vector<Job>& jobs) {
    std::vector<double> cost(jobs.size());
    {
      const std::lock_guard<std::mutex> lock(mutex_);
      for (std::size_t k = 0; k < jobs.size(); ++k) {
        const auto it = seconds_.find(key(jobs[k]));
        cost[k] = it == seconds_.end() ? INFINITY : it->second;
      }
    }
    std::vector<std::size_t> order(jobs.size());
    std::iota(order.begin(), order.end(), std::size_t{0});
    std::stable_sort(order.begin(), order.end(),
                     [&](std::size_t a, std::size_t b) { return cost[a] > cost[b]; });
    return order;
  }
  void record(const std::vector<Job>& jobs, const std::vector<RunMetrics>& out) {
    const std::lock_guard<std::mutex> lock(mutex_);
    for (std::size_t k = 0; k < jobs.size(); ++k) seconds_[key(jobs[k])] = out[k].wall_seconds;
  }

 private:
  static std::string key(const Job& j) { return j.scenario->source + "\n" + agent_name(j.config); }
  std::mutex mutex_;
  std::map<std::string, double> seconds_;
};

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

  static RunTimes times;
  const std::vector<std::size_t> order = times.order(jobs);
  const int n = static_cast<int>(jobs.size());
  std::vector<RunMetrics> out(jobs.size());
  std::vector<std::string> errors(jobs.size());
#pragma omp parallel for num_threads(threads) schedule(dynamic) if (threads > 1)
  for (int i = 0; i < n; ++i) {
    const std::size_t k = order[static_cast<std::size_t>(i)];
    try {
      out[k] = run_one(k);
    } catch (const std::exception& e) {
      errors[k] = e.what();
    }
  }
  for (std::size_t k = 0; k < errors.size(); ++k)
    if (!errors[k].empty()) throw InputError(jobs[k].scenario->source + ": " + errors[k]);
  times.record(jobs, out);
  return out;
}

}  // namespace tentacles::studies
