#pragma once
// A LAMMPS input deck for a configuration (`granular export-lammps`): the same state, force law and
// time step in LAMMPS 29Sep2021's pair_style granular, so that the two codes can be run side by side
// (scripts/peer/ holds the states the benchmarks run this way).
//   Hertz:  LAMMPS F = kn sqrt(R_eff) h^{3/2} with R_eff = a/4, so kn = 2 E~/3 gives Eq. 1's
//           F_e = (E~/3) sqrt(a) h^{3/2}.
//   Damping: LAMMPS tsuji F_v = alpha sqrt(m_eff kn sqrt(R_eff h)) hdot = alpha sqrt(E~/6) h^{1/4} hdot
//           (m_eff = m/2); ours (Eq. 2) is zeta f sqrt(E~) h^{1/4} hdot with f = 1 (tangent reading)
//           or sqrt(2/3) (secant), so alpha = sqrt(6) f zeta: sqrt(6) zeta or 2 zeta.
//   LAMMPS takes alpha through a "coefficient of restitution" and a fixed 6th-order polynomial
//   alpha(cor) (no range check); tsuji_cor() inverts it on its decreasing branch.
#include <string>

#include "granular/io/configuration.hpp"

namespace fl::granular {

// The polynomial LAMMPS 29Sep2021 (pair_granular.cpp, tsuji) maps cor to alpha with.
double tsuji_alpha(double cor);
// The cor whose alpha(cor) is `alpha` (Newton on the decreasing branch; throws if none in (-1, 1)).
double tsuji_cor(double alpha);

struct LammpsDeckOptions {
  std::string data_file = "state.data";  // the data file the deck reads (written next to it)
  double dt = 0;                          // 0: the material's default
  double skin = 0.1;
  long steps = 0;                         // 0: forces and pressure of the state only (run 0)
  int thermo_every = 100;
  // procedure D (shear_I > 0): Lees-Edwards shear at gdot = I (fix deform xy, remap v) for `strain`,
  // sigma_yy held at P by the first-order law of procedure D (docs/granular.md) on a running mean:
  // d ln L2 / dt = (<sigma_yy>_50 - P) / (kappa P tau_c), |rate| <= max(max_rate, I); L1, L3 fixed.
  double shear_I = 0, strain = 0;
  double relax_time = 0.01, max_rate = 1e-3;
  bool control_sigma22 = true;  // false: fixed volume
  std::string series_file = "series.dat";  // strain, Phi, sigma_yy, sigma_xy, mu every sample_strain
  double sample_strain = 1e-3;
};

// The input deck (text): units lj (a = m = P = 1), atom_style sphere, the contact law above, no
// tangential force, fix nve (velocity Verlet, as ours). Without shear_I: the box stays fixed, the
// virial pressure tensor in the thermo output (the state and its NVE continuation). With shear_I:
// procedure D as above; stresses from the peculiar velocities (compute temp/deform) and the virial,
// the time series in series_file. The affine velocity profile of the new rate is added to the data
// file's velocities (ours carry their own streaming velocity, gdot x2 from x2 = ylo).
std::string lammps_input_deck(const Configuration& c, const LammpsDeckOptions& o);

}  // namespace fl::granular
