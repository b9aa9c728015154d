// Lookup tables of fans and their zones, precomputed per (speed bin, steering bin) for one grid
// geometry. Bin centres: v_k = speed_max·k/K (K = speed_max/speed_step), δ_m = δmax·m/M
// (M = δmax/steer_step), so that the outermost bins sit exactly on the limits and δ_−m = −δ_m.
// When the grid is symmetric in y (ego-centred, dyadic resolution), the zones of δ_−m are the
// mirror of those of δ_m and are stored once.
#pragma once

#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "tentacles/base/field_table.hpp"
#include "tentacles/planner/zone_table.hpp"

namespace tentacles {

struct BinSpec {
  double speed_step{0.5};   // [m/s]
  double speed_max{15.0};   // [m/s] the highest bin
  double steer_step{0.02};  // [rad]
};

const FieldTable<BinSpec>& bin_fields();  // field_table.hpp
void validate(const BinSpec& b);

class FanTables {
 public:
  FanTables(Family family, const FanParams& fan, double sample_step, const GridSpec& grid,
            const BinSpec& bins);
  // Tables built from the same arguments are the same: this key names them (a cache's key).
  static std::string key(Family family, const FanParams& fan, double sample_step,
                         const GridSpec& grid, const BinSpec& bins);

  int speed_bins() const { return K_ + 1; }
  int steer_bins() const { return 2 * M_ + 1; }
  double speed_at(int k) const;  // bin centre [m/s]
  double steer_at(int m) const;  // bin centre [rad], m in [−M, M]
  int nearest_speed(double v) const;
  int nearest_steer(double steer) const;

  struct Bin {
    const Fan* fan;
    const std::vector<Pose>* poses;  // criterion poses of the fan
    TableView view;
  };
  // The bin (k, m), built on first use (thread-safe).
  Bin bin(int k, int m);
  // Builds every bin, on `threads` threads; returns the wall time [s].
  double build_all(int threads);

  std::size_t bytes() const;  // zones, fans and poses held now
  struct Memory {
    std::size_t runs, chunks, offsets, unions, fans;  // [bytes], the parts
    std::size_t total;        // [bytes] everything held: fans, zone tables, the slot array
    std::size_t zones_total;  // [bytes] the zone tables whole (ZoneTable::bytes())
  };
  Memory memory() const;
  std::size_t built_tables() const;
  bool mirrored() const { return mirror_; }
  Family family() const { return family_; }
  const GridSpec& grid() const { return grid_; }

 private:
  struct Slot {
    std::once_flag once;
    Fan fan;
    std::vector<Pose> poses;
    std::shared_ptr<const ZoneTable> zones;  // shared by mirrored and steering-free bins
    bool mirrored{false};
  };
  Slot& slot(int k, int m) {
    return *slots_[static_cast<std::size_t>(k) * (2 * M_ + 1) + (m + M_)];
  }
  void build(int k, int m);

  Family family_;
  FanParams fan_params_;
  double sample_step_;
  GridSpec grid_;
  BinSpec bins_;
  int K_{0}, M_{0};
  bool mirror_{false};
  std::vector<std::unique_ptr<Slot>> slots_;
};

}  // namespace tentacles
