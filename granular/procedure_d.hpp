#pragma once
// Procedure D (paper Sec. II.B.2): simple shear at constant rate gdot = I sqrt(aP/m) through the
// Lees-Edwards cell, L1 and L3 fixed, L2 free so that sigma_22 = P (or L2 fixed: the fixed-volume
// variant), from a procedure-O configuration. Time series of the stress, mu = |sigma_12|/sigma_22,
// Phi, z and delta_e_c (Eq. 6: kinetic energy of the velocity fluctuations per grain); automatic
// end of the transient; steady-state averages with blocking errors, relative fluctuations and
// top-percentile means (Table III); fabric (Eq. 17) and rattlers at the sampling times.
// Checkpoints (exact engine state + the samples so far) make a resumed run identical to an
// uninterrupted one.
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "common/io.hpp"
#include "engine.hpp"

namespace fl::granular {

struct ShearOptions {
  double I = 1e-2;                // inertial number = gdot in reduced units
  double strain = 5.0;            // total shear strain to reach
  bool fixed_volume = false;      // hold L2 (default: sigma_22 = P)
  double sample_strain = 0;       // strain between samples (0: 1e-3, at least every 10 steps)
  double dt = 0;                  // 0: keep the configuration's material default
  int threads = 1;
  double relax_time = 0.01, max_rate = 1e-3;  // first-order sigma_22 law (faster than procedure O's: the shear drives it)
  CellLaw cell_law = CellLaw::Inertial;       // the sigma_22 law (engine.hpp)
  double cell_mass = 0.01, cell_damping = 0.05;  // inertial law: c_W, zeta_c (docs/validation.md, cell law)
  double control_tol = 1e-2;      // control_ok = false when |<sigma_22>/P - 1| > control_tol + 3 (its blocking error)
  int profile_slices = 0;         // > 0: average velocity profile v1(x2) over the steady state
  std::string profile_series;     // with profile_slices: every sample's profile (CSV; this invocation's samples)
  bool bond_order = false;        // Q4, Q6, fcc/hcp fractions of the final state (Appendix)
  int force_bins = 0;             // > 0: p(f), f = F_N / <F_N>, histogram at the samples of the steady state
  std::string series;             // CSV time series (empty: none written; the summary still uses the samples)
  std::string checkpoint;         // checkpoint file (empty: none)
  double checkpoint_strain = 0;   // strain between checkpoints (0: none)
};

struct Sample {
  double strain, t, s11, s22, s33, s12, s13, s23, phi, z, de, F12, F11_F22, F33, F13, F23, rattlers, p0;
};

struct ShearSummary {
  json j;
  std::vector<Sample> samples;
};

// e: engine built from the configuration (control is set here). start_samples: samples of an
// interrupted run (resume). progress: called about every 2 s.
ShearSummary procedure_d(Engine& e, const ShearOptions& o, unsigned long long seed,
                         std::vector<Sample> start_samples = {}, long start_step = -1,
                         const std::function<void(const std::string&)>& progress = {});

// Checkpoint: configuration file + "<file>.samples" (hex floats, with the step the shear began).
void write_checkpoint(const std::string& path, const Engine& e, unsigned long long seed,
                      const std::vector<Sample>& samples, long start_step);
std::vector<Sample> read_samples(const std::string& path, long& start_step);

}  // namespace fl::granular
