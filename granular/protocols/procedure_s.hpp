#pragma once
// Procedure S (paper Sec. II.B.3 and III.E): the quasistatic, stress-controlled counterpart of D.
// From a procedure-O configuration, the shear stress tau = |sigma_12| is raised in steps
// delta tau = 0.005 P with sigma_11 = sigma_22 = sigma_33 = P held by the cell; gdot is not
// imposed but follows the shear law of the engine (engine.hpp) that drives sigma_12 to -tau —
// by default the kappa-free creep law gdot = I_S (sigma_12 + tau) / dtau_S.
// At each tau the pack is run until it is in equilibrium with the procedure-O tolerances. The tau
// fails when the shear strain accumulated at it exceeds the fail strain (the pack flows), or when
// the step budget is spent (paper: 5e7 steps, the backstop). The largest tau reached in equilibrium:
//   mu_stat = |tau_max| / P        (paper Sec. III.E.1).
// Since a run is deterministic, a run at fail strain g_f also gives mu_stat for any smaller g_f':
// the first tau whose largest strain at tau (max_strain column) exceeds g_f' fails under g_f'.
#include <functional>
#include <string>
#include <vector>

#include <cmath>

#include "granular/observe/analysis.hpp"
#include "common/io.hpp"
#include "granular/io/configuration.hpp"
#include "granular/engine/engine.hpp"
#include "granular/protocols/fire.hpp"
#include "granular/protocols/procedure_o.hpp"

namespace fl::granular {

// How each tau is relaxed: Dynamics - the damped dynamics of the grains and the cell laws below;
// Fire - FIRE minimisation of the enthalpy at fixed stress (fire.hpp) over the grains and the
// inertial cell (axes and shear, no cell damping): the protocol-free reference.
enum class StaticMethod { Dynamics, Fire };
StaticMethod parse_static_method(const std::string& s);  // "dynamics" | "fire"
const char* to_string(StaticMethod m);

struct StaticOptions {
  StaticMethod method = StaticMethod::Dynamics;
  double tau_step = 0.005;      // delta tau / P
  double tau_limit = 1.0;       // stop (without failure) once this tau / P is in equilibrium
  long step_budget = 50000000;  // steps allowed at each tau before it counts as failed (paper: 5e7)
  // a tau fails once the shear strain accumulated at it exceeds this; 0.5 from the calibration
  // (docs/validation.md: mu_stat(g_f) levels off between 0.2 and 0.5 at N = 500, still rises at 256)
  double fail_strain = 0.5;
  EquilibriumTolerances tol;    // procedure O's
  // cell control of the axes: tau_c = 0.02 equilibrates each tau 5x faster than procedure O's 0.1 and
  // is still stable (docs/granular.md, procedure S); rate_max bounds every cell rate
  double relax_time = 0.02, max_rate = 1e-3;
  CellLaw cell_law = CellLaw::FirstOrder;
  double cell_mass = 0.01, cell_damping = 0.05; // inertial law: c_W, zeta_c
  // the shear: kappa-free creep gdot = I_S (sigma_12 + tau) / dtau_S (ShearLaw::Cell: the axes' law)
  ShearLaw shear_law = ShearLaw::Creep;
  double creep_rate = 1e-4, creep_stress = 0.01;
  int check_interval = 100;     // steps between equilibrium tests
  int force_bins = 0;           // > 0: p(f) of the state at tau_max, bins on [0, 6)
  bool bond_order = false;      // Q4, Q6, fcc/hcp-like fractions at tau = 0 and tau_max (Appendix)
  std::string checkpoint;       // written after every equilibrated tau (empty: none); see StaticCheckpoint
  // with checkpoint, method dynamics: also inside a tau every this many of its steps (a multiple of
  // check_interval; 0: only after each equilibrated tau), and at SIGINT/SIGTERM. FIRE's own state is
  // not saved, so a FIRE staircase checkpoints after each equilibrated tau only.
  long checkpoint_steps = 1000000;
};

// One equilibrated state of the staircase.
struct TauRecord {
  double tau, phi, gamma, z, z_backbone, rattlers, F12;
  double sigma11, sigma22, sigma33, sigma12;
  long steps;   // steps spent at this tau
  double t;     // engine time at equilibrium (or at failure)
  double strain;      // shear strain accumulated at this tau (gamma at the end - gamma at its start)
  double max_strain;  // the largest |strain| seen at the equilibrium tests at this tau
  bool equilibrium;   // false: the failed tau (the last record of failed_record)
};

// The one table of a tau record's numbers: the --table CSV's columns (after sample, N, tau's
// equilibrium flag) and the checkpoint's record lines (after the steps), with their names and units.
struct TauField {
  const char* name;
  const char* unit;
  double TauRecord::*member;
};
inline constexpr TauField kTauFields[] = {
    {"tau", "P", &TauRecord::tau},
    {"phi", "1", &TauRecord::phi},
    {"gamma", "1", &TauRecord::gamma},
    {"strain_at_tau", "1", &TauRecord::strain},
    {"max_strain_at_tau", "1", &TauRecord::max_strain},
    {"z", "1", &TauRecord::z},
    {"z_backbone", "1", &TauRecord::z_backbone},
    {"rattler_fraction", "1", &TauRecord::rattlers},
    {"F12", "1", &TauRecord::F12},
    {"sigma11", "P", &TauRecord::sigma11},
    {"sigma22", "P", &TauRecord::sigma22},
    {"sigma33", "P", &TauRecord::sigma33},
    {"sigma12", "P", &TauRecord::sigma12},
    {"t", "sqrt(m/(aP))", &TauRecord::t},
};

struct StaticResult {
  std::size_t N = 0;
  HertzContact contact;
  unsigned long long seed = 0;
  StaticOptions options;
  double mu_stat = 0;            // |tau_max| / P
  bool failed = false;           // false: tau_limit was reached in equilibrium (mu_stat is then a lower bound)
  double failed_tau = NAN, strain_in_failed_tau = NAN;
  std::string failure;           // "strain" (fail strain exceeded) or "budget" (step budget spent)
  TauRecord failed_record{};     // the state when the failed tau was given up (with failed)
  double phi_iso = 0;
  std::vector<TauRecord> records;  // tau = 0, delta tau, ..., tau_max
  Configuration at_max;            // the equilibrium state at tau_max (for --out)
  std::vector<double> pf_at_tau_max;  // with force_bins
  bool has_bond_order = false;
  BondOrder bond_tau0, bond_tau_max;
  double dt = 0, wall_s = 0;
  long steps = 0;
  int threads = 1;
  long tau_steps() const { return static_cast<long>(records.size()) - 1; }  // equilibrated increments above tau = 0
  bool ordered() const { return has_bond_order && bond_tau_max.ordered(); }
};

// What a long staircase reports while it runs (formatted at the edge).
struct StaticProgress {
  std::size_t N;
  unsigned long long seed;
  double tau;
  bool equilibrated;       // false: a report during the relaxation at tau; true: tau was reached
  long steps_at_tau, budget;
  double gamma, gdot, phi, z;
  double sigma_err[3], sigma12, max_force, kinetic_per_grain;
};

// A checkpoint of a staircase, written after every equilibrated tau: the configuration file `path`
// (the equilibrium at the last tau, hex floats: exact) and `path.static` (the records so far, the
// run's origin and the options that shape the staircase, the configuration's step count as a
// consistency check). Inside a tau (checkpoint_steps, or a signal) `path` is the state at that step,
// `path.static` adds where the tau began (in_tau) and `path.at_max` keeps the equilibrium at the last
// tau (with its step count in the .static). A run resumed from either continues exactly as the
// uninterrupted run.
struct StaticCheckpoint {
  long next_k = 0;             // the tau index to run next (tau = next_k delta tau)
  long step0 = 0;              // the engine's step count at the start of the staircase
  double gamma0 = 0, phi_iso = 0, wall_s = 0;
  std::vector<TauRecord> records;
  bool has_bond_order = false;
  BondOrder bond_tau0;         // its scalars (mean Q4, Q6, fcc and hcp fractions)
  // inside tau next_k: its start (step count, shear strain) and the largest strain seen so far
  bool in_tau = false;
  long tau_start_step = 0;
  double tau_start_gamma = 0, tau_max_strain = 0;
  long at_max_steps = -1;      // with in_tau: the step count of path.at_max, the equilibrium at the last tau
  Configuration at_max;        // read with in_tau
};
// Reads path.static; throws naming the file and the field, or the option that differs from `o`.
StaticCheckpoint read_static_checkpoint(const std::string& path, const StaticOptions& o, long config_steps, double dt);

// Throws std::invalid_argument naming the command-line option of a bad value.
void check_static_options(const StaticOptions& o);

// e: engine built from a procedure-O configuration (its control is replaced here).
// progress: called about every 2 s with a line of text.
// resume: a checkpoint read by read_static_checkpoint, e built from its configuration.
StaticResult procedure_s(Engine& e, const StaticOptions& o, unsigned long long seed,
                         const std::function<void(const StaticProgress&)>& progress = {},
                         const StaticCheckpoint* resume = nullptr);

// mu_stat that a smaller fail strain would have given (exact: the run is deterministic; NAN when
// fail_strain is not below the run's own, or the run did not fail).
double mu_stat_at_fail_strain(const StaticResult& r, double fail_strain);

// The per-tau table as CSV (one file; `sample` = the seed, so several runs can share a file;
// `equilibrium` = 0 on the failed tau's row).
std::vector<Column> static_table_columns();
std::vector<double> static_table_row(unsigned long long seed, std::size_t N, const TauRecord& r);

}  // namespace fl::granular
