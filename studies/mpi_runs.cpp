#include "mpi_runs.hpp"

#include <cstdint>
#include <cstring>
#include <stdexcept>

#include "tentacles/error.hpp"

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
  const std::string& buf;
  std::size_t at{0};
};

}  // namespace

// Every field of RunMetrics, in declaration order; a new field must be added here too (the MPI
// test compares distributed results with single-process ones field by field via JSON).
std::string serialize(const RunMetrics& m) {
  Out o;
  o.pod(m.collision);
  o.str(m.collision_with);
  o.pod(m.collision_time);
  o.pod(m.collision_speed);
  o.str(m.collision_side);
  o.pod(m.collision_moving);
  o.pod(m.has_goal);
  o.pod(m.goal_reached);
  o.pod(m.goal_time);
  o.pod<std::uint64_t>(m.costs.size());
  for (const auto& [k, v] : m.costs) {
    o.str(k);
    o.pod(v);
  }
  o.pod(m.completed);
  for (const double v : {m.time, m.distance, m.min_clearance}) o.pod(v);
  o.pod<std::uint64_t>(m.lateral_security_distance.size());
  for (const double v : m.lateral_security_distance) o.pod(v);
  for (const double v : {m.rms_lateral_error, m.max_lateral_error, m.rms_yaw_rate, m.max_yaw_rate,
                         m.rms_yaw_accel, m.max_sideslip, m.rms_steering_rate, m.max_lateral_accel,
                         m.rms_jerk, m.rms_accel, m.rms_steer})
    o.pod(v);
  o.pod(m.fallback_cycles);
  o.pod(m.plan_cycles);
  for (const double v : {m.latency_p50_us, m.latency_p99_us, m.latency_max_us, m.wall_seconds})
    o.pod(v);
  return o.buf;
}

RunMetrics deserialize(const std::string& bytes) {
  In in(bytes);
  RunMetrics m;
  m.collision = in.pod<bool>();
  m.collision_with = in.str();
  m.collision_time = in.pod<double>();
  m.collision_speed = in.pod<double>();
  m.collision_side = in.str();
  m.collision_moving = in.pod<bool>();
  m.has_goal = in.pod<bool>();
  m.goal_reached = in.pod<bool>();
  m.goal_time = in.pod<double>();
  const auto nc = in.pod<std::uint64_t>();
  for (std::uint64_t i = 0; i < nc; ++i) {
    std::string k = in.str();
    m.costs.emplace_back(std::move(k), in.pod<double>());
  }
  m.completed = in.pod<bool>();
  for (double* v : {&m.time, &m.distance, &m.min_clearance}) *v = in.pod<double>();
  const auto nl = in.pod<std::uint64_t>();
  for (std::uint64_t i = 0; i < nl; ++i) m.lateral_security_distance.push_back(in.pod<double>());
  for (double* v : {&m.rms_lateral_error, &m.max_lateral_error, &m.rms_yaw_rate, &m.max_yaw_rate,
                    &m.rms_yaw_accel, &m.max_sideslip, &m.rms_steering_rate, &m.max_lateral_accel,
                    &m.rms_jerk, &m.rms_accel, &m.rms_steer})
    *v = in.pod<double>();
  m.fallback_cycles = in.pod<int>();
  m.plan_cycles = in.pod<int>();
  for (double* v : {&m.latency_p50_us, &m.latency_p99_us, &m.latency_max_us, &m.wall_seconds})
    *v = in.pod<double>();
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
