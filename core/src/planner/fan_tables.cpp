#include "tentacles/planner/fan_tables.hpp"

#include <omp.h>

#include <chrono>
#include <cmath>

#include "tentacles/base/error.hpp"
#include "tentacles/planner/select.hpp"

namespace tentacles {

const FieldTable<BinSpec>& bin_fields() {
  using R = Rule;
  static const FieldTable<BinSpec> t{
      "bins",
      {field("speed_step", &BinSpec::speed_step, "m/s", "between speed bins", R::positive()),
       field("speed_max", &BinSpec::speed_max, "m/s", "the highest speed bin", R::positive()),
       field("steer_step", &BinSpec::steer_step, "rad", "between steering bins", R::positive())}};
  return t;
}

void validate(const BinSpec& b) {
  check_fields(bin_fields(), b);
  if (b.speed_max / b.speed_step > 1000)
    fail_value("bins speed_step", b.speed_step, "gives more than 1000 speed bins");
}

std::string FanTables::key(Family family, const FanParams& fan, double sample_step,
                           const GridSpec& grid, const BinSpec& bins) {
  return nlohmann::json{{"family", to_string(family)},
                        {"fan", to_json(fan_fields(), fan)},
                        {"sample_step", sample_step},
                        {"grid", {grid.nx, grid.ny, grid.resolution, grid.origin_x, grid.origin_y}},
                        {"bins", to_json(bin_fields(), bins)}}
      .dump();
}

FanTables::FanTables(Family family, const FanParams& fan, double sample_step, const GridSpec& grid,
                     const BinSpec& bins)
    : family_(family), fan_params_(fan), sample_step_(sample_step), grid_(grid), bins_(bins) {
  validate(fan);
  validate(grid);
  validate(bins);
  if (bins.speed_max > fan.speed_max)
    fail_value("bins speed_max", bins.speed_max, "must be <= speed_max = " + show(fan.speed_max));
  K_ = std::max(1, static_cast<int>(std::lround(bins.speed_max / bins.speed_step)));
  M_ = std::max(1, static_cast<int>(std::lround(fan.steer_max / bins.steer_step)));
  if (static_cast<double>(K_ + 1) * (2 * M_ + 1) > 200000)
    throw InputError("bins: " + std::to_string(K_ + 1) + " x " + std::to_string(2 * M_ + 1) +
                     " bins is more than 200000");
  // Mirroring is exact when cell centres are symmetric about y = 0 in floating point.
  const double scaled = grid.resolution * 1024.0;
  mirror_ = family == Family::clothoid && grid.origin_y == -0.5 * grid.ny * grid.resolution &&
            scaled == std::floor(scaled);
  slots_.resize(static_cast<std::size_t>(K_ + 1) * (2 * M_ + 1));
  for (auto& s : slots_) s = std::make_unique<Slot>();
}

double FanTables::speed_at(int k) const {
  return bins_.speed_max * k / K_;
}
double FanTables::steer_at(int m) const {
  return fan_params_.steer_max * m / M_;
}

int FanTables::nearest_speed(double v) const {
  return std::clamp(static_cast<int>(std::lround(v / bins_.speed_max * K_)), 0, K_);
}
int FanTables::nearest_steer(double steer) const {
  return std::clamp(static_cast<int>(std::lround(steer / fan_params_.steer_max * M_)), -M_, M_);
}

void FanTables::build(int k, int m) {
  Slot& s = slot(k, m);
  s.fan = make_fan(family_, fan_params_, speed_at(k), steer_at(m));
  s.poses = criterion_poses(s.fan);
  if (family_ != Family::clothoid && m != 0) {
    // Circular and vh2008 arcs do not depend on the steering: share the zones of m = 0.
    bin(k, 0);
    s.zones = slot(k, 0).zones;
  } else if (mirror_ && m < 0) {
    bin(k, -m);
    s.zones = slot(k, -m).zones;
    s.mirrored = true;
  } else {
    s.zones = std::make_shared<const ZoneTable>(build_zone_table(s.fan, sample_step_, grid_));
  }
}

FanTables::Bin FanTables::bin(int k, int m) {
  if (k < 0 || k > K_ || m < -M_ || m > M_)
    throw InputError("bin (" + std::to_string(k) + ", " + std::to_string(m) + ") out of range");
  Slot& s = slot(k, m);
  std::call_once(s.once, [&] { build(k, m); });
  return {&s.fan, &s.poses, {s.zones.get(), s.mirrored}};
}

double FanTables::build_all(int threads) {
  const auto t0 = std::chrono::steady_clock::now();
  const int n = K_ + 1;
  // Positive steering (and m = 0) first: mirrored bins then only alias them.
#pragma omp parallel for num_threads(threads) schedule(dynamic) if (threads > 1)
  for (int k = 0; k < n; ++k)
    for (int m = 0; m <= M_; ++m) bin(k, m);
  for (int k = 0; k < n; ++k)
    for (int m = -M_; m < 0; ++m) bin(k, m);
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

std::size_t FanTables::bytes() const {
  return memory().total;
}

FanTables::Memory FanTables::memory() const {
  Memory mem{0, 0, 0, 0, 0, slots_.capacity() * sizeof(void*)};
  for (int k = 0; k <= K_; ++k)
    for (int m = -M_; m <= M_; ++m) {
      const Slot& s = *slots_[static_cast<std::size_t>(k) * (2 * M_ + 1) + (m + M_)];
      mem.fans += sizeof(Slot) + s.poses.capacity() * sizeof(Pose);
      for (const Tentacle& t : s.fan.tentacles)
        mem.fans += sizeof(Tentacle) + t.path.segments.capacity() * sizeof(Clothoid);
      // Each shared zone table counts once, by its owner: the clothoid bins that are not mirrored,
      // or m = 0 for the steering-free families.
      if (!s.zones || (family_ == Family::clothoid ? s.mirrored : m != 0)) continue;
      mem.zones_total += s.zones->bytes();
      mem.runs += s.zones->runs.capacity() * sizeof(ZoneRun);
      mem.chunks += s.zones->chunks.capacity() * sizeof(ZoneChunk) +
                    s.zones->tentacles.capacity() * sizeof(TentacleZone);
      mem.offsets += s.zones->offsets.capacity();
      mem.unions +=
          s.zones->union_rows.capacity() * sizeof(UnionRow) + s.zones->union_masks.capacity() * 8;
    }
  mem.total += mem.fans + mem.zones_total;
  return mem;
}

std::size_t FanTables::built_tables() const {
  std::size_t n = 0;
  for (const auto& s : slots_) n += s->zones != nullptr;
  return n;
}

}  // namespace tentacles
