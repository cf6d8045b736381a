#pragma once
// Ensembles of runs: the per-size table of procedure S with the fit of paper Eq. 13, and the fits
// of a procedure-D sweep (paper Eqs. 8 and 11). Typed in, typed out; JSON is made at the edge
// (granular/cli/report.hpp).
#include <cstddef>
#include <span>
#include <vector>

namespace fl::granular {

// ---- procedure S: mu_stat per size N (Table IV) and mu_stat = mu_inf + d N^{-1/2} (Eq. 13)
struct StaticSample {
  long N = 0;
  double mu_stat = 0, phi_at_tau_max = 0;
  bool ordered = false;  // shear-ordered (a crystal, Appendix): left out with skip_ordered
};
struct SizeRow {
  long N = 0;
  long samples = 0;
  double mean = 0;
  double std = 0, sem = 0;  // NaN with a single sample
  double phi_mean = 0;
};
std::vector<SizeRow> static_by_size(std::span<const StaticSample> runs, bool skip_ordered);

struct Eq13Fit {
  bool ok = false;  // false: fewer than 2 sizes with at least 2 samples (and a spread) each
  double mu_inf = 0, mu_inf_err = 0, d = 0, d_err = 0, chi2 = 0;
  int dof = 0;
  std::size_t sizes = 0;
};
// Weighted by the standard errors of the means.
Eq13Fit fit_eq13(std::span<const SizeRow> rows);

// ---- procedure D sweep: mu*(I) = mu*_0 + c I^alpha (Eq. 8), 1/Phi(I) = 1/Phi*_0 + e I^nu (Eq. 11)
struct ShearPoint {
  double I = 0, mu = 0, mu_err = 0, phi = 0, phi_err = 0;
};
struct SweepFits {
  bool ok = false;  // false: fewer than 4 points with I <= I_max
  std::size_t points = 0;
  double I_max = 0.01;
  double mu0 = 0, mu0_err = 0, c = 0, c_err = 0, alpha = 0, alpha_err = 0;
  double phi0 = 0, phi0_err = 0, e = 0, nu = 0, nu_err = 0;
};
SweepFits fit_sweep(std::span<const ShearPoint> points, double I_max = 0.01);

}  // namespace fl::granular
