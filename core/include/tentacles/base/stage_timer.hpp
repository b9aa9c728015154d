// Where a loop's time goes: the real time of each stage, split by laps placed after each.
#pragma once

#include <chrono>

namespace tentacles {

// [s] per stage of the closed loop (simulation.hpp), the agent's and the simulator's.
struct StageSeconds {
  double sense{0}, predict{0}, pack{0}, plan{0}, policy{0}, track{0}, check{0}, measure{0}, step{0};
};

// [µs] the real time since t0: every latency the project reports is read with it.
inline double microseconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t0).count();
}

// Adds the real time since its last lap to a stage's total: laps placed after each stage split
// a loop's time between its stages.
class StageTimer {
 public:
  // Off, laps add nothing: a clock read per stage is a few per cent of a short run's time.
  explicit StageTimer(bool on = true) : on_(on), last_(std::chrono::steady_clock::now()) {}
  void lap(double& seconds) {
    if (!on_) return;
    const auto now = std::chrono::steady_clock::now();
    seconds += std::chrono::duration<double>(now - last_).count();
    last_ = now;
  }

 private:
  bool on_;
  std::chrono::steady_clock::time_point last_;
};

}  // namespace tentacles
