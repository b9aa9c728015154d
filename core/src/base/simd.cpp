#include "tentacles/base/simd.hpp"

#include <atomic>

#include "tentacles/base/error.hpp"

namespace tentacles {

namespace {

constexpr const char* kNames[] = {"portable", "avx2", "avx512", "vbmi"};

SimdLevel detect() {
  __builtin_cpu_init();
  if (!(__builtin_cpu_supports("avx2") && __builtin_cpu_supports("bmi2")))
    return SimdLevel::portable;
  if (!(__builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512bw") &&
        __builtin_cpu_supports("avx512cd")))
    return SimdLevel::avx2;
  if (!__builtin_cpu_supports("avx512vbmi")) return SimdLevel::avx512;
  return SimdLevel::vbmi;
}

std::atomic<int>& active() {
  static std::atomic<int> level{static_cast<int>(simd_supported())};
  return level;
}

}  // namespace

std::string to_string(SimdLevel level) {
  return kNames[static_cast<int>(level)];
}

SimdLevel parse_simd_level(const std::string& name) {
  for (int k = 0; k < 4; ++k)
    if (name == kNames[k]) return static_cast<SimdLevel>(k);
  throw InputError("simd level = '" + name + "' is not one of portable, avx2, avx512, vbmi");
}

SimdLevel simd_supported() {
  static const SimdLevel level = detect();
  return level;
}

SimdLevel simd_level() {
  return static_cast<SimdLevel>(active().load(std::memory_order_relaxed));
}

void force_simd_level(SimdLevel level) {
  if (level > simd_supported())
    throw InputError("simd level = '" + to_string(level) + "' is above what this CPU runs (" +
                     to_string(simd_supported()) + ")");
  active().store(static_cast<int>(level), std::memory_order_relaxed);
}

void reset_simd_level() {
  active().store(static_cast<int>(simd_supported()), std::memory_order_relaxed);
}

std::vector<SimdLevel> simd_levels() {
  std::vector<SimdLevel> out;
  for (int k = 0; k <= static_cast<int>(simd_supported()); ++k)
    out.push_back(static_cast<SimdLevel>(k));
  return out;
}

}  // namespace tentacles
