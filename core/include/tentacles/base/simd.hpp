// The one SIMD switch. The level is detected once; every kernel family (grid packing, nearest
// points, the zone scans, the critics' roots, the LIDAR scan, the ground model and the grid of a
// cloud) asks simd_level() at each call and runs the widest code it allows. force_simd_level()
// lowers it for all of them at once, so that tests run every kernel at every level the machine
// can run (tests/test_simd.cpp) and provenance records the level in effect.
#pragma once

#include <string>
#include <vector>

namespace tentacles {

// Each level includes those before it.
enum class SimdLevel {
  portable,  // plain C++, the compiler's baseline x86-64
  avx2,      // AVX2 with BMI2
  avx512,    // AVX-512 F, BW and CD
  vbmi,      // and AVX-512 VBMI (the zone scan's first-offset kernel)
};

std::string to_string(SimdLevel level);
SimdLevel parse_simd_level(const std::string& name);  // InputError naming the choices

SimdLevel simd_supported();  // what this CPU runs (detected once)
SimdLevel simd_level();      // what the kernels use: the supported level, or a lower forced one
inline bool simd_at_least(SimdLevel level) {
  return simd_level() >= level;
}
// Every kernel from now on at `level` at most; InputError above what the CPU supports.
void force_simd_level(SimdLevel level);
void reset_simd_level();               // back to the supported level
std::vector<SimdLevel> simd_levels();  // every level this CPU runs, portable first

}  // namespace tentacles

// A loop that vectorises, written once as `name##_body` (always inline), defined as `name`: the
// body compiled for `isa` (a GCC target string, e.g. "avx512f") at the avx512 level and
// above, and for the baseline below it. `params` is the parameter list, `args` its names.
#define TENTACLES_AVX512_CLONE(isa, ret, name, params, args)                               \
  __attribute__((target(isa))) ret name##_avx512 params {                                  \
    return name##_body args;                                                               \
  }                                                                                        \
  ret name params {                                                                        \
    return ::tentacles::simd_at_least(::tentacles::SimdLevel::avx512) ? name##_avx512 args \
                                                                      : name##_body args;  \
  }
