#pragma once
// Statistics shared by both models: running moments, the blocking error of the mean of a
// correlated series (Flyvbjerg & Petersen, J. Chem. Phys. 91, 461 (1989); automatic plateau
// choice of Jonsson, Phys. Rev. E 98, 043304 (2018)), the end of an initial transient (MSER,
// White 1997), the top-percentile mean (the paper's mu^{*,100}, Sec. III.B) and least-squares fits
// y = y0 + c x^alpha (paper Eqs. 6, 11) and y = y_inf + d N^{-1/2} (Eq. 14).
#include <cstddef>
#include <span>
#include <vector>

namespace fl {

// Welford's one-pass mean and variance.
class RunningStats {
public:
  void add(double x);
  std::size_t count() const { return n_; }
  double mean() const { return mean_; }
  double variance() const;  // unbiased (n - 1)
  double stddev() const;
  double min() const { return min_; }
  double max() const { return max_; }

private:
  std::size_t n_ = 0;
  double mean_ = 0, m2_ = 0, min_ = 0, max_ = 0;
};

struct BlockingLevel {
  std::size_t blocks;  // number of blocks n_k
  double error;        // sqrt(var_k / (n_k - 1)), estimate of the standard error of the mean
  double error_of_error;  // error / sqrt(2 (n_k - 1))
};

struct BlockingResult {
  double mean = 0;
  double error = 0;          // standard error of the mean at the plateau
  double error_of_error = 0;
  std::size_t level = 0;     // chosen blocking level (block length 2^level)
  bool plateau = false;      // false: series too short for the correlation time, error is a lower bound
  double correlation_time = 0;  // integrated autocorrelation time estimate, in samples: (err/err0)^2 / 2
  std::vector<BlockingLevel> levels;
};

// Blocking analysis. Requires at least 2 samples.
BlockingResult blocking_error(std::span<const double> x);

// The standard deviation of a correlated series and its error (Table III's Delta x, Eq. 5): the
// blocking error of the mean of the squared deviations d_i = (x_i - xbar)^2 is the error of the
// variance, and d(sd) = d(var) / (2 sd). Requires at least 2 samples.
struct FluctuationResult {
  double sd = 0, error = 0;
  bool plateau = false;  // the blocking of d_i found its plateau (false: the error is a lower bound)
};
FluctuationResult fluctuation_error(std::span<const double> x);

// Index at which the initial transient ends (MSER-m: minimise the marginal standard error of the
// mean of the remaining batch means over truncation points in the first half of the series).
std::size_t transient_end(std::span<const double> x, std::size_t batch = 5);

// Mean of the values at or above the (1 - fraction) quantile (fraction = 0.01: top percentile).
double top_fraction_mean(std::span<const double> x, double fraction = 0.01);

// The top-fraction mean and its error for a correlated series (Table III's x^{,100}). With q the
// smallest of the k = fraction n largest values, the mean is T = q + sum_i (x_i - q)_+ / k (Rockafellar
// & Uryasev 2000); q is a minimiser of that expression, so to first order T's fluctuations are those
// of the mean of psi_i = q + (n / k) (x_i - q)_+, and the blocking error of psi's mean is T's error.
// The error needs the top fraction to hold independent excursions: excursions = k / (2 tau), tau
// the series' integrated correlation time in samples (blocking); below ~1 it is low by up to 4x
// (tests/test_statistics.cpp) and only the scatter between independent series can give one.
// Requires at least 2 samples.
struct TopFractionResult {
  double mean = 0, error = 0;
  double excursions = 0;  // k / (2 tau): independent excursions into the top fraction
  bool plateau = false;   // the blocking of psi found its plateau (false: the error is a lower bound)
};
// x_blocking: x's own blocking analysis where the caller has made it (its correlation time is reused).
TopFractionResult top_fraction_error(std::span<const double> x, double fraction = 0.01,
                                     const BlockingResult* x_blocking = nullptr);

struct FitResult {
  std::vector<double> params;
  std::vector<double> errors;               // one standard deviation
  std::vector<std::vector<double>> covariance;
  double chi2 = 0;                          // weighted sum of squared residuals
  int dof = 0;
  bool converged = false;
};

// Weighted least squares y = p0 + p1 * u(x). sigma empty: unit weights and errors scaled by the
// residual variance (chi2 / dof); sigma given: absolute errors.
FitResult linear_fit(std::span<const double> u, std::span<const double> y, std::span<const double> sigma = {});

// y = y_inf + d N^{-1/2} (paper Eq. 14): params {y_inf, d}.
FitResult fit_inverse_sqrt(std::span<const double> N, std::span<const double> y, std::span<const double> sigma = {});

// y = y0 + c x^alpha by Levenberg-Marquardt from a linearised start: params {y0, c, alpha}.
// x must be > 0. Error convention as in linear_fit.
FitResult fit_power_law(std::span<const double> x, std::span<const double> y, std::span<const double> sigma = {},
                        double alpha_guess = 0.5);

}  // namespace fl
