#pragma once
// Ensembles of runs: the per-size table of procedure S with the fit of paper Eq. 14, and the fits
// of a procedure-D sweep (paper Eqs. 6 and 11). Typed in, typed out; JSON is made at the edge
// (granular/cli/report.hpp).
#include <array>
#include <cmath>
#include <cstddef>
#include <span>
#include <string>
#include <vector>

namespace fl::granular {

// ---- procedure S: mu_stat per size N (Table VI) and mu_stat = mu_inf + d N^{-1/2} (Eq. 14)
struct StaticSample {
  long N = 0;
  double mu_stat = 0, phi_at_tau_max = 0;
  bool ordered = false;  // shear-ordered (a crystal, Appendix): left out with skip_ordered
  double resolution = 0;  // the staircase's step delta tau / P: mu_stat is known to within it
};
struct SizeRow {
  long N = 0;
  long samples = 0;
  double mean = 0;
  double std = 0, sem = 0;  // NaN with a single sample
  double phi_mean = 0;
  double resolution = 0;  // the largest staircase step among the samples
};
std::vector<SizeRow> static_by_size(std::span<const StaticSample> runs, bool skip_ordered);

struct Eq14Fit {
  bool ok = false;  // false: fewer than 2 sizes with at least 2 samples (and a spread) each
  // sizes: the sizes fitted (those with a spread; a size with one sample is left out)
  double mu_inf = 0, mu_inf_err = 0, d = 0, d_err = 0, chi2 = 0;
  int dof = 0;
  std::size_t sizes = 0;
};
// Weighted by the standard errors of the means; sizes with fewer than 2 samples are left out.
Eq14Fit fit_eq14(std::span<const SizeRow> rows);

// ---- procedure D sweep: mu*(I) = mu*_0 + c I^alpha (Eq. 6), 1/Phi(I) = 1/Phi*_0 + e I^nu (Eq. 11)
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

// ---- how far the runs' blocking errors understate the scatter between independent packs, measured
// on the points of one group that have >= 2 packs: chi2 = sum over points and packs of
// (x_i - xbar_w)^2 / e_i^2 about each point's weighted mean, n - 1 degrees of freedom per point,
// pooled over the points (one material and protocol). ratio = sqrt(chi2 / dof), the Birge ratio:
// ~1 when the blocking errors describe the packs' scatter, > 1 when they are optimistic (Phi here:
// docs/validation.md, "Why the Phi errors are scaled"). factor: what the blocking errors are multiplied by,
// max(1, ratio) (never shrunk), 1 without a point of two packs.
struct ScatterRatio {
  double chi2 = 0;
  int dof = 0;
  // one point's packs; returns the chi2 it added (the point's share)
  double add(std::span<const double> values, std::span<const double> blocking_errors);
  double ratio() const { return dof > 0 ? std::sqrt(chi2 / dof) : NAN; }
  double factor() const { return dof > 0 && chi2 > dof ? ratio() : 1.0; }
};

// ---- one point of a campaign: the mean over its independent packs (seeds). Its error is the larger
// of the runs' blocking errors combined, sqrt(sum e_i^2) / n, times the group's scatter factor
// (ScatterRatio: a point with one pack gets an error that includes the run-to-run scatter measured on
// the others), and the packs' own standard error (the brief's "honest error bars").
struct PackMean {
  int packs = 0;
  double mean = 0, err = 0;
  double err_blocking = 0;   // sqrt(sum e_i^2) / n, as the runs report it
  double err_between = NAN;  // NaN with one pack: err is then the scaled blocking error alone
};
PackMean pack_mean(std::span<const double> values, std::span<const double> blocking_errors, double scatter_factor = 1.0);

// ---- Eq. 6, mu* = mu*_0 + c I^alpha, and Eq. 11, 1/Phi = 1/Phi_0 + e I^nu, on the points with
// I <= I_max, weighted by their errors (absolute: chi2 / dof says whether they are right). Free: all
// three parameters (>= 4 points); exponent fixed (a finite value given): linear in (mu*_0, c) or
// (1/Phi_0, e) (>= 3 points), the exponent's error 0. params/errors: {mu*_0, c, alpha} or
// {Phi_0, e, nu} (Phi_0's error and correlations propagated from 1/Phi_0).
struct CurveFit {
  bool ok = false;
  std::string why;  // when not ok
  std::size_t points = 0;
  double I_max = 0.01;
  bool exponent_fixed = false;
  std::array<double, 3> params{}, errors{};
  std::array<std::array<double, 3>, 3> correlation{};
  double chi2 = 0;
  int dof = 0;
};
CurveFit fit_eq6(std::span<const ShearPoint> points, double I_max = 0.01, double alpha_fixed = NAN);
CurveFit fit_eq11(std::span<const ShearPoint> points, double I_max = 0.01, double nu_fixed = NAN);

// chi2 of the points with I <= I_max against a given curve (the paper's Tables IV, V): no parameter
// is fitted, so dof = points; the worst point's z and I are named.
struct CurveChi2 {
  std::size_t points = 0;
  double chi2 = 0, max_abs_z = 0, I_worst = 0;
};
CurveChi2 chi2_eq6(std::span<const ShearPoint> points, double I_max, double mu0, double c, double alpha);
CurveChi2 chi2_eq11(std::span<const ShearPoint> points, double I_max, double phi0, double e, double nu);

}  // namespace fl::granular
