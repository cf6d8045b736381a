#pragma once
// Procedure O (paper Sec. II.B.1): a random non-overlapping gas at low solid fraction is
// compressed isotropically with sigma_11 = sigma_22 = sigma_33 = P and gamma = 0 until mechanical
// equilibrium with the paper's criteria: net force on every grain < 1e-4 P a^2, each sigma_aa = P
// within 1e-4 relative, kinetic energy per grain < 1e-8 P a^3.
#include <functional>
#include <memory>
#include <random>

#include "granular/engine/engine.hpp"

namespace fl::granular {

struct EquilibriumTolerances {
  double force = 1e-4;    // P a^2
  double stress = 1e-4;   // relative
  double kinetic = 1e-8;  // P a^3 per grain
};

// The equilibrium test of procedures O and S: every stress-controlled component at its target
// (diagonal: relative error; shear, when controlled: |sigma_12 + tau| / P), forces, kinetic energy.
struct EquilibriumState {
  double max_force, max_stress_error, kinetic_per_grain;
  bool reached;
};
EquilibriumState equilibrium(const Engine& e, const EquilibriumTolerances& tol);

// Random sequential placement of N non-overlapping unit spheres in a cube at solid fraction phi0.
std::vector<Vec3> random_gas(std::size_t N, double phi0, std::mt19937_64& rng, double& L);

struct PrepareOptions {
  std::size_t N = 256;
  unsigned long long seed = 1;
  double phi0 = 0.3;
  HertzContact contact;
  double dt = 0;  // 0: default_dt
  double skin = 0.1;
  int threads = 1;
  double relax_time = 0.1, max_rate = 1e-3;
  // the inertial law (issue 11): at N = 4000 the same Phi_iso as the first-order law within the
  // paper's spread, in 36 % fewer steps at kappa1 (docs/validation.md, procedure O)
  CellLaw cell_law = CellLaw::Inertial;
  double cell_mass = 0.01, cell_damping = 0.05;
  EquilibriumTolerances tol;
  long max_steps = 20000000;
  int check_interval = 100;
  Backend backend;  // how the loops run (backend.hpp): never the pack
};

struct PrepareResult {
  std::unique_ptr<Engine> engine;
  EquilibriumState eq;
  double wall_s = 0;
};

// progress(engine, eq) is called about every 2 s of wall time (may be empty); sample(engine) every
// sample_interval steps from step 0 (none when sample is empty or sample_interval <= 0).
PrepareResult procedure_o(const PrepareOptions& o,
                          const std::function<void(const Engine&, const EquilibriumState&)>& progress = {},
                          const std::function<void(const Engine&)>& sample = {}, long sample_interval = 0);

}  // namespace fl::granular
