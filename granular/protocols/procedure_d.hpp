#pragma once
// Procedure D (paper Sec. II.B.2): simple shear at constant rate gdot = I sqrt(aP/m) through the
// Lees-Edwards cell, L1 and L3 fixed, L2 free so that sigma_22 = P (or L2 fixed: the fixed-volume
// variant), from a procedure-O configuration. Time series of the stress, mu = |sigma_12|/sigma_22,
// Phi, z and delta_e_c (Eq. 3: kinetic energy of the velocity fluctuations per grain); automatic
// end of the transient; steady-state averages with blocking errors, relative fluctuations and
// top-percentile means (Table III); fabric (Eq. 20) and rattlers at the sampling times.
// Checkpoints (exact engine state + the samples so far) make a resumed run identical to an
// uninterrupted one.
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include <cmath>

#include "granular/observe/analysis.hpp"
#include "granular/engine/engine.hpp"

namespace fl::granular {

// control_ok's absolute bounds (procedure_d.cpp): |<sigma_22>/P - 1| and sigma_22's relative fluctuation
inline constexpr double kControlMiss = 0.05, kControlFluct = 0.5;

struct ShearOptions {
  double I = 1e-2;                // inertial number = gdot in reduced units
  double strain = 5.0;            // total shear strain to reach
  bool fixed_volume = false;      // hold L2 (default: sigma_22 = P)
  double sample_strain = 0;       // strain between samples (0: 1e-3, at least every 10 steps)
  double relax_time = 0.01, max_rate = 1e-3;  // first-order sigma_22 law (faster than procedure O's: the shear drives it)
  CellLaw cell_law = CellLaw::Inertial;       // the sigma_22 law (engine.hpp)
  double cell_mass = 0.01, cell_damping = 0.05;  // inertial law: c_W, zeta_c (docs/validation.md, cell law)
  double control_tol = 1e-2;      // control_ok = false when |<sigma_22>/P - 1| > control_tol + 3 (its blocking error),
                                  // or > kControlMiss, or its relative fluctuation > kControlFluct
  int profile_slices = 0;         // > 0: average velocity profile v1(x2) over the steady state (and each sample's)
  bool bond_order = false;        // Q4, Q6, fcc/hcp fractions of the final state (Appendix)
  int force_bins = 0;             // > 0: p(f), f = F_N / <F_N>, histogram at the samples of the steady state
  std::string checkpoint;         // checkpoint file (empty: none)
  double checkpoint_strain = 0;   // strain between checkpoints (0: none)
};

struct Sample {
  double strain, t, s11, s22, s33, s12, s13, s23, phi, z, de, F12, F11_F22, F33, F13, F23, rattlers, p0;
};

// The one table of a sample's fields: the checkpoint's `fields` line, its column order, and the
// series CSV (`--series`) take their names, units and order from here. `v1` is the name in samples
// files of format v1 (read, so that older checkpoints resume).
struct SampleField {
  const char* name;
  const char* unit;
  double Sample::*member;
  const char* v1;
  const char* what;
};
inline constexpr SampleField kSampleFields[] = {
    {"strain", "1", &Sample::strain, "strain", "shear strain gamma since the shear began"},
    {"t", "sqrt(m/(aP))", &Sample::t, "t", "time"},
    {"sigma11", "P", &Sample::s11, "s11", "stress (compressive positive)"},
    {"sigma22", "P", &Sample::s22, "s22", ""},
    {"sigma33", "P", &Sample::s33, "s33", ""},
    {"sigma12", "P", &Sample::s12, "s12", ""},
    {"sigma13", "P", &Sample::s13, "s13", ""},
    {"sigma23", "P", &Sample::s23, "s23", ""},
    {"phi", "1", &Sample::phi, "phi", "solid fraction"},
    {"z", "1", &Sample::z, "z", "coordination number"},
    {"delta_e_c", "P a^3", &Sample::de, "de", "kinetic energy of the velocity fluctuations per grain (Eq. 3)"},
    {"F12", "1", &Sample::F12, "F12", "fabric (Eq. 20)"},
    {"F11_F22", "1", &Sample::F11_F22, "F11_F22", ""},
    {"F33", "1", &Sample::F33, "F33", "F33 - 1/3"},
    {"F13", "1", &Sample::F13, "F13", ""},
    {"F23", "1", &Sample::F23, "F23", ""},
    {"rattler_fraction_recursive", "1", &Sample::rattlers, "rattlers", "grains with fewer than 4 force-carrying contacts, recursively"},
    {"p0", "1", &Sample::p0, "p0", "grains without contact"},
};

// Steady-state statistics of one series (NaN where undefined: fewer than 2 samples).
struct SeriesStats {
  double mean = NAN, err = NAN;   // blocking error of the mean
  double rel_fluct = NAN;         // standard deviation / |mean| (Table III's Delta x / x)
  double rel_fluct_err = NAN;     // its blocking error (fluctuation_error: of the squared deviations)
  double top1 = NAN;              // mean of the top percentile (Table III's x^{,100})
  double top1_err = NAN;          // its error (top_fraction_error; NaN below one independent excursion)
  double top1_excursions = NAN;   // independent excursions into the top percentile
  bool plateau = false;           // the blocking analysis found its plateau
};

// The instantaneous velocity profile at one sample of this invocation (Figs. 3-4).
struct ProfileSample {
  double strain, L2;
  std::vector<double> v1;  // slice k spans x2 in [k, k+1) L2 / K
};

struct ShearProgress { double strain, strain_total, mu, phi, z, eta_s; };

struct ShearResult {
  // the run
  std::size_t N = 0;
  double I = 0;
  HertzContact contact;
  unsigned long long seed = 0;
  ShearOptions options;
  double dt = 0, wall_s = 0, skin = 0;
  bool wall_s_whole_run = true;  // false: resumed from a checkpoint without its wall time (wall_s is this invocation's)
  long steps = 0, steps_per_sample = 0;
  int threads = 1;
  // the steady state (after strain_transient)
  double strain_total = 0, strain_transient = 0;
  std::size_t samples_steady = 0;
  SeriesStats mu, phi, z, delta_e_norm, sigma22, sigma12_abs;  // delta_e_norm = delta_e / (m a^2 gdot^2)
  bool blocking_plateau = false;   // mu and Phi both
  double sigma11_rel = 0, sigma33_rel = 0;
  double F12 = 0, F11_F22 = 0, F33 = 0, F13 = 0, F23 = 0;  // fabric (Eq. 20)
  double rattler_fraction = 0, rattler_fraction_recursive = 0;
  bool control_ok = true;          // <sigma_22> = P within control_tol + 3 errors (always true at fixed volume)
  std::vector<double> velocity_profile;  // with profile_slices
  std::vector<double> pf;                // with force_bins (bin width 6 / force_bins)
  bool has_bond_order = false;
  BondOrder bond;
  std::vector<Sample> samples;           // all, including a resumed run's earlier ones
  std::vector<ProfileSample> profiles;   // this invocation's (with profile_slices)
};

// e: engine built from the configuration (control is set here). start_samples: samples of an
// interrupted run (resume). progress: called about every 2 s.
// The checks that need only the options (ranges, enough samples): procedure_d runs them first, and a
// command line (or a campaign's --dry-run) runs them as it is parsed, before any pack is made.
// Throws std::invalid_argument naming the flag.
void check_shear_options(const ShearOptions& o);
// The cell control procedure D shears with: `base` (the pack's own, for what D leaves alone) with the
// options' sigma_22 law, its parameters and the shear rate. A resume compares a checkpoint's with it.
CellControl shear_control(CellControl base, const ShearOptions& o);
ShearResult procedure_d(Engine& e, const ShearOptions& o, unsigned long long seed,
                        std::vector<Sample> start_samples = {}, long start_step = -1,
                        const std::function<void(const ShearProgress&)>& progress = {}, double wall_before = 0);

// Checkpoint: configuration file + "<file>.samples" (hex floats, with the step the shear began, its
// inertial number and the wall seconds the run has taken so far over all its invocations; I and
// wall_s, when given, receive the latter two: NaN for files that lack them).
void write_checkpoint(const std::string& path, const Engine& e, unsigned long long seed,
                      const std::vector<Sample>& samples, long start_step, double I, double wall_s);
std::vector<Sample> read_samples(const std::string& path, long& start_step, double* I = nullptr, double* wall_s = nullptr);

}  // namespace fl::granular
