#pragma once
// Which instruction set the engine's hot loops run with (pair_forces.cpp, grain_kernels.cpp): each
// loop is compiled three times - baseline x86-64, AVX2+FMA (x86-64-v3), AVX-512 (x86-64-v4) - and
// the widest the CPU has is the default. A program may force one (granular: FRICTIONLESS_SIMD =
// baseline | avx2 | avx512, backend.hpp; tests run every path on one machine; a user can replay
// another machine's path). Off x86-64 or without GCC there is one version, the baseline.
// A run is bit-reproducible for a given target; two targets differ in rounding (fused multiply-adds,
// lane order of sums), which a chaotic trajectory amplifies - statistics agree, not bits.
#include <string>

namespace fl::granular {

enum class SimdTarget { Baseline, Avx2, Avx512 };
SimdTarget widest_simd_target();                      // the widest this CPU and build run
SimdTarget simd_target_named(const std::string& want);  // auto | baseline | avx2 | avx512; throws
                                                        // std::invalid_argument for another or an unsupported one
const char* to_string(SimdTarget t);

}  // namespace fl::granular

#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__) && !defined(__SANITIZE_ADDRESS__)
#define FL_MULTI_TARGET 1
#define FL_TARGET_AVX2 __attribute__((target("arch=x86-64-v3")))
#define FL_TARGET_AVX512 __attribute__((target("arch=x86-64-v4")))
#endif
