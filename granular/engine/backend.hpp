#pragma once
// How a run's hot loops are compiled and scheduled - never what they compute: every backend runs
// the same physics, and a run is bit-reproducible for a given backend, thread count and seed. Each
// program chooses it once, at its edge (granular's main: the FRICTIONLESS_* environment, recorded
// in the provenance), and hands it to the engine in EngineOptions: the library reads no environment
// and keeps no process-wide choice.
//   simd    the instruction set of the grain and pair loops (simd_target.hpp): auto = the widest
//           this CPU and build run; baseline | avx2 | avx512
//   kernel  the force loop (pair_forces.hpp): auto = simd on AVX-512, else the scalar reference;
//           scalar | simd | simd-rsqrt (AVX-512 only)
//   roots   where the AVX-512 loop takes its square roots: auto = mixed on Intel, else divider
//   team    how a thread team runs (team_schedule.hpp): auto = timed; team | solo
#include <stdexcept>
#include <string>

#include "granular/kernels/pair_forces.hpp"
#include "granular/simd/simd_target.hpp"
#include "granular/engine/team_schedule.hpp"

namespace fl::granular {

// A library error about one parameter: `parameter` is its name in the library ("simd", "kernel",
// ...); a program maps it to its own flag or variable (granular/cli/environment.hpp).
struct ParameterError : std::invalid_argument {
  ParameterError(std::string name, const std::string& what) : std::invalid_argument(what), parameter(std::move(name)) {}
  std::string parameter;
};

// The settings as words ("auto" or a name), as a program reads them.
struct BackendSettings {
  std::string simd = "auto", kernel = "auto", roots = "auto", team = "auto";
};

struct Backend {
  SimdTarget simd = widest_simd_target();
  PairKernel kernel = auto_pair_kernel(simd);
  RootPlacement roots = auto_root_placement();
  TeamSchedule::Policy team = TeamSchedule::Policy::Auto;
};

// The variables a program reads the settings from (granular's main and the test programs): one list.
struct BackendVariable { const char* parameter; const char* variable; std::string BackendSettings::*field; };
inline const BackendVariable kBackendVariables[] = {
    {"simd", "FRICTIONLESS_SIMD", &BackendSettings::simd},
    {"kernel", "FRICTIONLESS_KERNEL", &BackendSettings::kernel},
    {"roots", "FRICTIONLESS_ROOTS", &BackendSettings::roots},
    {"team", "FRICTIONLESS_TEAM", &BackendSettings::team},
};
// The settings from a program's lookup of those variables (std::getenv: the library calls none itself).
template <class Lookup>
BackendSettings backend_settings(Lookup lookup) {
  BackendSettings s;
  for (const auto& v : kBackendVariables)
    if (const char* e = lookup(v.variable)) s.*v.field = e;
  return s;
}

// The backend the settings name on this CPU and build; throws ParameterError naming the setting
// (an unknown name, or an instruction set the CPU or the build lacks).
Backend resolve_backend(const BackendSettings& s);

// "simd_target avx512, kernel simd, roots mixed, team auto": what a run's provenance records.
std::string describe(const Backend& b);

}  // namespace fl::granular
