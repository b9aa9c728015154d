// One planning cycle: fan → classification → critics → selection, with the engine of choice.
#pragma once

#include <memory>
#include <optional>
#include <string>
#include <utility>

#include "tentacles/perception/grid.hpp"
#include "tentacles/planner/fan.hpp"
#include "tentacles/planner/fan_tables.hpp"
#include "tentacles/planner/planner_params.hpp"
#include "tentacles/planner/select.hpp"

namespace tentacles {

enum class Engine { reference, scalar, fast };
template <>
struct EnumNames<Engine> {
  static constexpr std::array<const char*, 3> names{"reference", "scalar", "fast"};
};
inline Engine parse_engine(const std::string& name) {
  return parse_enum<Engine>(name, "engine");
}

// What the table engines do with a state between bin centres: plan from the nearest bin's fan
// (table speed, with the geometric error the engine study reports), or classify the exact fan of
// the state directly as the reference engine does (no error, reference speed; the default).
enum class OffBin { exact, nearest };
template <>
struct EnumNames<OffBin> {
  static constexpr std::array<const char*, 2> names{"exact", "nearest"};
};
inline OffBin parse_off_bin(const std::string& name) {
  return parse_enum<OffBin>(name, "off-bin");
}

// The reference engine, literally: sample the fan, walk each sample's disk, score, select.
Decision plan_reference(const Fan& fan, const BitGrid& grid, const ReferencePath& reference,
                        const PlannerParams& params);

struct EngineConfig {
  Engine engine{Engine::reference};
  int threads{1};  // OpenMP threads of the fast engine
  OffBin off_bin{OffBin::exact};
  BinSpec bins;
};

class Planner {
 public:
  // `tables` may be shared between planners of the same family, parameters and grid geometry;
  // when null, the table engines make their own (bins built on first use).
  Planner(Family family, const FanParams& fan, const PlannerParams& params, const GridSpec& grid,
          const EngineConfig& engine, std::shared_ptr<FanTables> tables = nullptr);

  Decision plan(const BitGrid& grid, double speed, double steer, const ReferencePath& reference);
  // The cells plan() reads of the grid for this state (clipped to the grid): cells outside it
  // take no part in the decision, so the world need only be rasterised there.
  CellBox reach(double speed, double steer);
  // The fan the last plan() decided on (the bin's fan when it planned from the nearest bin).
  const Fan& fan() const { return *fan_; }
  bool last_on_bin() const { return on_bin_; }
  const std::shared_ptr<FanTables>& tables() const { return tables_; }

 private:
  Family family_;
  FanParams fan_params_;
  PlannerParams params_;
  GridSpec grid_;
  EngineConfig engine_;
  std::shared_ptr<FanTables> tables_;
  ClearanceTable clearance_;
  // The table bin (k, m) that plans a state; none when its exact fan does (the reference
  // engine, or an off-bin state under OffBin::exact).
  std::optional<std::pair<int, int>> table_bin(double speed, double steer) const;
  const Fan& exact_fan(double speed, double steer);  // built and sampled once per state

  Fan exact_fan_;  // the fan of the last off-bin (or reference-engine) state
  std::vector<SampledPath> exact_samples_;  // exact_fan_ every params_.sample_step
  bool exact_valid_{false};
  double exact_speed_{0.0}, exact_steer_{0.0};
  const Fan* fan_{nullptr};
  bool on_bin_{false};
};

}  // namespace tentacles
