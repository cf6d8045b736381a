#include "granular/simd/simd_target.hpp"

#include <stdexcept>

namespace fl::granular {

SimdTarget widest_simd_target() {
#if defined(FL_MULTI_TARGET)
  __builtin_cpu_init();
  if (__builtin_cpu_supports("x86-64-v4")) return SimdTarget::Avx512;
  if (__builtin_cpu_supports("x86-64-v3")) return SimdTarget::Avx2;
#endif
  return SimdTarget::Baseline;
}

SimdTarget simd_target_named(const std::string& want) {
  if (want != "auto" && want != "baseline" && want != "avx2" && want != "avx512")
    throw std::invalid_argument("the instruction set must be auto, baseline, avx2 or avx512, got '" + want + "'");
  if (want == "auto") return widest_simd_target();
  if (want == "baseline") return SimdTarget::Baseline;
#if defined(FL_MULTI_TARGET)
  __builtin_cpu_init();
  if (want == "avx512" && !__builtin_cpu_supports("x86-64-v4")) throw std::invalid_argument("avx512, but this CPU has no AVX-512");
  if (want == "avx2" && !__builtin_cpu_supports("x86-64-v3")) throw std::invalid_argument("avx2, but this CPU has no AVX2+FMA");
  return want == "avx2" ? SimdTarget::Avx2 : SimdTarget::Avx512;
#else
  throw std::invalid_argument(want + ", but this build has only the baseline loops");
#endif
}

const char* to_string(SimdTarget t) {
  return t == SimdTarget::Avx512 ? "avx512" : t == SimdTarget::Avx2 ? "avx2" : "baseline";
}

}  // namespace fl::granular
