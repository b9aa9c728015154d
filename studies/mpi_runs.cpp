#include "mpi_runs.hpp"

#include <cstdint>
#include <cstring>
#include <stdexcept>

#include "tentacles/base/error.hpp"

#ifdef TENTACLES_HAVE_MPI
#include <mpi.h>
#endif

namespace tentacles::studies::mpi {

namespace {

bool g_active = false;
int g_rank = 0, g_size = 1;

class Out {
 public:
  template <typename T>
  void pod(const T& v) {
    buf.append(reinterpret_cast<const char*>(&v), sizeof v);
  }
  void str(const std::string& s) {
    pod<std::uint64_t>(s.size());
    buf += s;
  }
  // One metric of each kind for_each_metric() lists.
  void put(bool v) { pod(v); }
  void put(int v) { pod(v); }
  void put(double v) { pod(v); }
  void put(const std::string& v) { str(v); }
  void put(const std::vector<double>& v) {
    pod<std::uint64_t>(v.size());
    for (const double d : v) pod(d);
  }
  void put(const Costs& costs) {
    pod<std::uint64_t>(costs.size());
    for (const auto& [k, v] : costs) {
      str(k);
      pod(v);
    }
  }
  std::string buf;
};

class In {
 public:
  explicit In(const std::string& b) : buf(b) {}
  template <typename T>
  T pod() {
    if (at + sizeof(T) > buf.size()) throw std::runtime_error("mpi: truncated metrics message");
    T v;
    std::memcpy(&v, buf.data() + at, sizeof v);
    at += sizeof v;
    return v;
  }
  std::string str() {
    const auto n = pod<std::uint64_t>();
    if (at + n > buf.size()) throw std::runtime_error("mpi: truncated metrics message");
    std::string s = buf.substr(at, n);
    at += n;
    return s;
  }
  void get(bool& v) { v = pod<bool>(); }
  void get(int& v) { v = pod<int>(); }
  void get(double& v) { v = pod<double>(); }
  void get(std::string& v) { v = str(); }
  void get(std::vector<double>& v) {
    const auto n = pod<std::uint64_t>();
    for (std::uint64_t i = 0; i < n; ++i) v.push_back(pod<double>());
  }
  void get(Costs& costs) {
    const auto n = pod<std::uint64_t>();
    for (std::uint64_t i = 0; i < n; ++i) {
      std::string k = str();
      costs.emplace_back(std::move(k), pod<double>());
    }
  }
  const std::string& buf;
  std::size_t at{0};
};

}  // namespace

// Every field of RunMetrics, in the order for_each_metric() lists them.
std::string serialize(const RunMetrics& m) {
  Out o;
  for_each_metric(m, [&](const MetricField&, const auto& v) { o.put(v); });
  return o.buf;
}

RunMetrics deserialize(const std::string& bytes) {
  In in(bytes);
  RunMetrics m;
  for_each_metric(m, [&](const MetricField&, auto& v) { in.get(v); });
  if (in.at != bytes.size()) throw std::runtime_error("mpi: metrics message too long");
  return m;
}

#ifdef TENTACLES_HAVE_MPI

bool available() {
  return true;
}

void start(int* argc, char*** argv) {
  if (g_active) return;
  int provided = 0;
  MPI_Init_thread(argc, argv, MPI_THREAD_FUNNELED, &provided);
  MPI_Comm_rank(MPI_COMM_WORLD, &g_rank);
  MPI_Comm_size(MPI_COMM_WORLD, &g_size);
  g_active = true;
}

void barrier() {
  if (g_active) MPI_Barrier(MPI_COMM_WORLD);
}

void stop() {
  if (!g_active) return;
  MPI_Finalize();
  g_active = false;
}

std::vector<RunMetrics> run_distributed(std::size_t n,
                                        const std::function<RunMetrics(std::size_t)>& f) {
  // The next job index lives on rank 0; each rank fetches and increments it until none is left.
  long* counter = nullptr;
  MPI_Win win;
  MPI_Win_allocate(g_rank == 0 ? sizeof(long) : 0, sizeof(long), MPI_INFO_NULL, MPI_COMM_WORLD,
                   &counter, &win);
  if (g_rank == 0) *counter = 0;
  MPI_Barrier(MPI_COMM_WORLD);
  std::string mine;  // index, ok flag, payload (metrics or the error message), per job
  MPI_Win_lock_all(0, win);
  for (;;) {
    const long one = 1;
    long next = 0;
    MPI_Fetch_and_op(&one, &next, MPI_LONG, 0, 0, MPI_SUM, win);
    MPI_Win_flush(0, win);
    if (next < 0 || static_cast<std::size_t>(next) >= n) break;
    std::string payload;
    bool ok = true;
    try {
      payload = serialize(f(static_cast<std::size_t>(next)));
    } catch (const std::exception& e) {
      ok = false;
      payload = "rank " + std::to_string(g_rank) + ": " + e.what();
    }
    Out o;
    o.pod<std::uint64_t>(static_cast<std::uint64_t>(next));
    o.pod(ok);
    o.str(payload);
    mine += o.buf;
  }
  MPI_Win_unlock_all(win);
  MPI_Win_free(&win);

  // Everyone gets everything.
  const int len = static_cast<int>(mine.size());
  std::vector<int> lens(static_cast<std::size_t>(g_size)), offs(static_cast<std::size_t>(g_size));
  MPI_Allgather(&len, 1, MPI_INT, lens.data(), 1, MPI_INT, MPI_COMM_WORLD);
  long total = 0;
  for (int r = 0; r < g_size; ++r) {
    offs[static_cast<std::size_t>(r)] = static_cast<int>(total);
    total += lens[static_cast<std::size_t>(r)];
  }
  if (total > 2'000'000'000L) throw InputError("mpi: results exceed 2 GB in one exchange");
  std::string all(static_cast<std::size_t>(total), '\0');
  MPI_Allgatherv(mine.data(), len, MPI_CHAR, all.data(), lens.data(), offs.data(), MPI_CHAR,
                 MPI_COMM_WORLD);
  std::vector<RunMetrics> out(n);
  std::vector<bool> seen(n, false);
  std::string first_error;
  In in(all);
  while (in.at < all.size()) {
    const auto idx = static_cast<std::size_t>(in.pod<std::uint64_t>());
    const bool ok = in.pod<bool>();
    const std::string payload = in.str();
    if (idx >= n) throw std::runtime_error("mpi: job index out of range");
    seen[idx] = true;
    if (ok)
      out[idx] = deserialize(payload);
    else if (first_error.empty())
      first_error = payload;
  }
  if (!first_error.empty()) throw InputError(first_error);
  for (std::size_t i = 0; i < n; ++i)
    if (!seen[i]) throw std::runtime_error("mpi: job " + std::to_string(i) + " was not run");
  return out;
}

#else

bool available() {
  return false;
}
void start(int*, char***) {
  throw InputError("--mpi: this build has no MPI (install libopenmpi-dev and reconfigure)");
}
void stop() {}
void barrier() {}
std::vector<RunMetrics> run_distributed(std::size_t,
                                        const std::function<RunMetrics(std::size_t)>&) {
  throw InputError("--mpi: this build has no MPI");
}

#endif

bool active() {
  return g_active;
}
int rank() {
  return g_rank;
}
int size() {
  return g_size;
}

}  // namespace tentacles::studies::mpi
