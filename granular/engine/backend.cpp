#include "granular/engine/backend.hpp"

namespace fl::granular {

Backend resolve_backend(const BackendSettings& s) {
  Backend b;
  try {
    b.simd = simd_target_named(s.simd);
  } catch (const std::invalid_argument& e) {
    throw ParameterError("simd", e.what());
  }
  try {
    b.kernel = pair_kernel_named(s.kernel, b.simd);
  } catch (const std::invalid_argument& e) {
    throw ParameterError("kernel", e.what());
  }
  try {
    b.roots = root_placement_named(s.roots);
  } catch (const std::invalid_argument& e) {
    throw ParameterError("roots", e.what());
  }
  try {
    b.team = TeamSchedule::policy_named(s.team);
  } catch (const std::invalid_argument& e) {
    throw ParameterError("team", e.what());
  }
  return b;
}

std::string describe(const Backend& b) {
  const char* team = b.team == TeamSchedule::Policy::Team ? "team" : b.team == TeamSchedule::Policy::Solo ? "solo" : "auto";
  return std::string("simd_target ") + to_string(b.simd) + ", kernel " + to_string(b.kernel) + ", roots " +
         to_string(b.roots) + ", team " + team;
}

}  // namespace fl::granular
