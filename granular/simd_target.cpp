#include "simd_target.hpp"

#include <cstdlib>
#include <stdexcept>

namespace fl::granular {

namespace {
SimdTarget choose() {
  const char* env = std::getenv("FRICTIONLESS_SIMD");
  const std::string want = env ? env : "";
  if (!want.empty() && want != "baseline" && want != "avx2" && want != "avx512")
    throw std::invalid_argument("FRICTIONLESS_SIMD must be baseline, avx2 or avx512, got '" + want + "'");
  if (want == "baseline") return SimdTarget::Baseline;
#if defined(FL_MULTI_TARGET)
  __builtin_cpu_init();
  const bool v4 = __builtin_cpu_supports("x86-64-v4"), v3 = __builtin_cpu_supports("x86-64-v3");
  if (want == "avx512" && !v4) throw std::invalid_argument("FRICTIONLESS_SIMD=avx512, but this CPU has no AVX-512");
  if (want == "avx2" && !v3) throw std::invalid_argument("FRICTIONLESS_SIMD=avx2, but this CPU has no AVX2+FMA");
  if (want == "avx2") return SimdTarget::Avx2;
  if (v4) return SimdTarget::Avx512;
  if (v3) return SimdTarget::Avx2;
#else
  if (!want.empty())
    throw std::invalid_argument("FRICTIONLESS_SIMD=" + want + ", but this build has only the baseline loops");
#endif
  return SimdTarget::Baseline;
}
}  // namespace

SimdTarget simd_target() {
  static const SimdTarget t = choose();
  return t;
}

const char* to_string(SimdTarget t) {
  return t == SimdTarget::Avx512 ? "avx512" : t == SimdTarget::Avx2 ? "avx2" : "baseline";
}

}  // namespace fl::granular
