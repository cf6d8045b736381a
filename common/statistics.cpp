#include "statistics.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <stdexcept>
#include <string>

namespace fl {

void RunningStats::add(double x) {
  ++n_;
  if (n_ == 1) { min_ = max_ = x; }
  min_ = std::min(min_, x);
  max_ = std::max(max_, x);
  const double d = x - mean_;
  mean_ += d / static_cast<double>(n_);
  m2_ += d * (x - mean_);
}
double RunningStats::variance() const { return n_ > 1 ? m2_ / static_cast<double>(n_ - 1) : 0.0; }
double RunningStats::stddev() const { return std::sqrt(variance()); }

namespace {
// 99 % quantile of the chi-square distribution with k degrees of freedom (Wilson-Hilferty).
double chi2_q99(double k) {
  const double z = 2.3263478740408408;
  const double a = 2.0 / (9.0 * k);
  return k * std::pow(1.0 - a + z * std::sqrt(a), 3);
}
}  // namespace

BlockingResult blocking_error(std::span<const double> x) {
  if (x.size() < 2) throw std::invalid_argument("blocking_error: need at least 2 samples");
  BlockingResult r;
  std::vector<double> b(x.begin(), x.end());
  r.mean = std::accumulate(b.begin(), b.end(), 0.0) / static_cast<double>(b.size());
  // Per level: variance s2 (biased, 1/n) and lag-1 autocovariance g, for Jonsson's statistic.
  std::vector<double> s2v, gv;
  std::vector<std::size_t> nv;
  while (b.size() >= 2) {
    const std::size_t n = b.size();
    double m = std::accumulate(b.begin(), b.end(), 0.0) / static_cast<double>(n);
    double s2 = 0, g = 0;
    for (std::size_t i = 0; i < n; ++i) s2 += (b[i] - m) * (b[i] - m);
    for (std::size_t i = 0; i + 1 < n; ++i) g += (b[i] - m) * (b[i + 1] - m);
    s2 /= static_cast<double>(n);
    g /= static_cast<double>(n);
    const double err = std::sqrt(s2 / static_cast<double>(n - 1));
    r.levels.push_back({n, err, err / std::sqrt(2.0 * static_cast<double>(n - 1))});
    s2v.push_back(s2); gv.push_back(g); nv.push_back(n);
    std::vector<double> nb(n / 2);
    for (std::size_t i = 0; i < n / 2; ++i) nb[i] = 0.5 * (b[2 * i] + b[2 * i + 1]);
    b.swap(nb);
  }
  const std::size_t d = r.levels.size();
  // Jonsson's test statistic M_j = sum_{k >= j} n_k (gamma_k / s_k^2)^2 is chi-square with d - j
  // degrees of freedom when blocks at level j are uncorrelated: the smallest such j is the plateau.
  std::size_t chosen = d;  // none
  for (std::size_t j = 0; j < d; ++j) {
    double M = 0;
    for (std::size_t k = j; k < d; ++k) {
      if (s2v[k] <= 0) continue;
      const double nk = static_cast<double>(nv[k]);
      M += nk * std::pow(gv[k] / s2v[k], 2);
    }
    if (M < chi2_q99(static_cast<double>(d - j))) { chosen = j; break; }
  }
  // A level with fewer than 16 blocks is too noisy to be a trustworthy plateau.
  if (chosen < d && r.levels[chosen].blocks >= 16) {
    r.plateau = true;
  } else {
    // fall back to the largest error among levels with >= 16 blocks (a lower bound)
    chosen = 0;
    for (std::size_t k = 0; k < d; ++k)
      if (r.levels[k].blocks >= 16 && r.levels[k].error > r.levels[chosen].error) chosen = k;
    r.plateau = false;
  }
  r.level = chosen;
  r.error = r.levels[chosen].error;
  r.error_of_error = r.levels[chosen].error_of_error;
  const double e0 = r.levels[0].error;
  r.correlation_time = e0 > 0 ? 0.5 * std::pow(r.error / e0, 2) : 0.0;
  return r;
}

FluctuationResult fluctuation_error(std::span<const double> x) {
  if (x.size() < 2) throw std::invalid_argument("fluctuation_error: need at least 2 samples");
  RunningStats r;
  for (double v : x) r.add(v);
  std::vector<double> d(x.size());
  for (std::size_t i = 0; i < x.size(); ++i) d[i] = (x[i] - r.mean()) * (x[i] - r.mean());
  const BlockingResult b = blocking_error(d);
  FluctuationResult f;
  f.sd = r.stddev();
  f.error = f.sd > 0 ? b.error / (2.0 * f.sd) : 0.0;
  f.plateau = b.plateau;
  return f;
}

std::size_t transient_end(std::span<const double> x, std::size_t batch) {
  if (batch == 0) batch = 1;
  const std::size_t nb = x.size() / batch;
  if (nb < 4) return 0;
  std::vector<double> z(nb);
  for (std::size_t i = 0; i < nb; ++i) {
    double s = 0;
    for (std::size_t k = 0; k < batch; ++k) s += x[i * batch + k];
    z[i] = s / static_cast<double>(batch);
  }
  // suffix sums for O(n) evaluation of MSER(d) = sum_{i>=d} (z_i - zbar_d)^2 / (n - d)^2
  std::vector<double> S(nb + 1, 0.0), Q(nb + 1, 0.0);
  for (std::size_t i = nb; i-- > 0;) { S[i] = S[i + 1] + z[i]; Q[i] = Q[i + 1] + z[i] * z[i]; }
  double best = std::numeric_limits<double>::infinity();
  std::size_t best_d = 0;
  for (std::size_t d = 0; d <= nb / 2; ++d) {
    const double m = static_cast<double>(nb - d);
    const double ss = Q[d] - S[d] * S[d] / m;
    const double mser = ss / (m * m);
    if (mser < best) { best = mser; best_d = d; }
  }
  return best_d * batch;
}

namespace {
// The k = max(1, round(fraction n)) largest values: their smallest q (the threshold) and their mean.
struct TopValues { std::size_t k; double q, mean; };
TopValues top_values(std::span<const double> x, double fraction, const char* who) {
  if (x.empty()) throw std::invalid_argument(std::string(who) + ": empty series");
  if (!(fraction > 0 && fraction <= 1)) throw std::invalid_argument(std::string(who) + ": fraction must be in (0, 1]");
  const std::size_t k = std::max<std::size_t>(1, static_cast<std::size_t>(std::llround(fraction * static_cast<double>(x.size()))));
  std::vector<double> v(x.begin(), x.end());
  std::nth_element(v.begin(), v.begin() + (v.size() - k), v.end());
  const double sum = std::accumulate(v.end() - static_cast<std::ptrdiff_t>(k), v.end(), 0.0);
  return {k, v[v.size() - k], sum / static_cast<double>(k)};
}
}  // namespace

double top_fraction_mean(std::span<const double> x, double fraction) {
  return top_values(x, fraction, "top_fraction_mean").mean;
}

TopFractionResult top_fraction_error(std::span<const double> x, double fraction, const BlockingResult* x_blocking) {
  if (x.size() < 2) throw std::invalid_argument("top_fraction_error: need at least 2 samples");
  const auto [k, q, mean] = top_values(x, fraction, "top_fraction_error");
  // ties at q: (x_i - q)_+ is 0 for them, so psi's mean is the top-k mean whichever of them is "in"
  const double scale = static_cast<double>(x.size()) / static_cast<double>(k);
  std::vector<double> psi(x.size());
  for (std::size_t i = 0; i < x.size(); ++i) psi[i] = q + scale * std::max(0.0, x[i] - q);
  const BlockingResult b = blocking_error(psi);
  TopFractionResult t;
  t.mean = mean;
  t.error = b.error;
  t.plateau = b.plateau;
  const double tau = x_blocking ? x_blocking->correlation_time : blocking_error(x).correlation_time;
  t.excursions = static_cast<double>(k) / (2.0 * std::max(0.5, tau));
  return t;
}

namespace {
FitResult finish_fit(const Eigen::MatrixXd& J, const Eigen::VectorXd& r, const Eigen::VectorXd& p, bool absolute) {
  FitResult f;
  const int n = static_cast<int>(r.size()), m = static_cast<int>(p.size());
  f.dof = n - m;
  f.chi2 = r.squaredNorm();
  Eigen::MatrixXd C = (J.transpose() * J).inverse();
  if (!absolute && f.dof > 0) C *= f.chi2 / f.dof;
  f.params.assign(p.data(), p.data() + m);
  f.covariance.assign(m, std::vector<double>(m));
  for (int i = 0; i < m; ++i) {
    f.errors.push_back(std::sqrt(std::max(0.0, C(i, i))));
    for (int j = 0; j < m; ++j) f.covariance[i][j] = C(i, j);
  }
  return f;
}
void check_sizes(std::size_t nx, std::size_t ny, std::size_t ns, std::size_t npar) {
  if (nx != ny) throw std::invalid_argument("fit: x and y differ in length");
  if (ns && ns != ny) throw std::invalid_argument("fit: sigma and y differ in length");
  if (ny < npar) throw std::invalid_argument("fit: fewer points than parameters");
}
}  // namespace

FitResult linear_fit(std::span<const double> u, std::span<const double> y, std::span<const double> sigma) {
  check_sizes(u.size(), y.size(), sigma.size(), 2);
  const int n = static_cast<int>(y.size());
  Eigen::MatrixXd J(n, 2);
  Eigen::VectorXd b(n);
  for (int i = 0; i < n; ++i) {
    const double w = sigma.empty() ? 1.0 : 1.0 / sigma[i];
    J(i, 0) = w; J(i, 1) = w * u[i]; b(i) = w * y[i];
  }
  Eigen::VectorXd p = J.colPivHouseholderQr().solve(b);
  FitResult f = finish_fit(J, b - J * p, p, !sigma.empty());
  f.converged = true;
  return f;
}

FitResult fit_inverse_sqrt(std::span<const double> N, std::span<const double> y, std::span<const double> sigma) {
  std::vector<double> u(N.size());
  for (std::size_t i = 0; i < N.size(); ++i) {
    if (!(N[i] > 0)) throw std::invalid_argument("fit_inverse_sqrt: N must be > 0");
    u[i] = 1.0 / std::sqrt(N[i]);
  }
  return linear_fit(u, y, sigma);
}

FitResult fit_power_law(std::span<const double> x, std::span<const double> y, std::span<const double> sigma,
                        double alpha_guess) {
  check_sizes(x.size(), y.size(), sigma.size(), 3);
  for (double xi : x) if (!(xi > 0)) throw std::invalid_argument("fit_power_law: x must be > 0");
  const int n = static_cast<int>(y.size());
  auto weight = [&](int i) { return sigma.empty() ? 1.0 : 1.0 / sigma[i]; };
  auto residuals = [&](const Eigen::Vector3d& p, Eigen::VectorXd& r, Eigen::MatrixXd* J) {
    for (int i = 0; i < n; ++i) {
      const double w = weight(i), xa = std::pow(x[i], p(2));
      r(i) = w * (y[i] - p(0) - p(1) * xa);
      if (J) { (*J)(i, 0) = w; (*J)(i, 1) = w * xa; (*J)(i, 2) = w * p(1) * xa * std::log(x[i]); }
    }
  };
  // start: for the guessed alpha the model is linear in (y0, c); scan alpha for the best start
  Eigen::Vector3d p = Eigen::Vector3d::Zero();
  double best = std::numeric_limits<double>::infinity();
  for (double a : {alpha_guess, 0.25, 0.5, 0.75, 1.0, 1.5, 2.0}) {
    std::vector<double> u(n);
    for (int i = 0; i < n; ++i) u[i] = std::pow(x[i], a);
    FitResult lf = linear_fit(u, y, sigma);
    if (lf.chi2 < best) { best = lf.chi2; p << lf.params[0], lf.params[1], a; }
  }
  Eigen::VectorXd r(n), rt(n);
  Eigen::MatrixXd J(n, 3);
  double lambda = 1e-3;
  residuals(p, r, &J);
  double chi2 = r.squaredNorm();
  bool converged = false;
  for (int it = 0; it < 500; ++it) {
    Eigen::Matrix3d A = J.transpose() * J;
    Eigen::Vector3d g = J.transpose() * r;
    Eigen::Matrix3d Ad = A;
    for (int k = 0; k < 3; ++k) Ad(k, k) *= 1.0 + lambda;
    Eigen::Vector3d dp = Ad.ldlt().solve(g);
    Eigen::Vector3d pt = p + dp;
    residuals(pt, rt, nullptr);
    const double chi2t = rt.squaredNorm();
    if (std::isfinite(chi2t) && chi2t <= chi2) {
      const bool small = (chi2 - chi2t) <= 1e-14 * (chi2 + 1e-300) && dp.norm() <= 1e-10 * (p.norm() + 1e-10);
      p = pt; chi2 = chi2t; lambda = std::max(lambda * 0.3, 1e-12);
      residuals(p, r, &J);
      if (small || dp.norm() <= 1e-12 * (p.norm() + 1e-12)) { converged = true; break; }
    } else {
      lambda *= 10;
      if (lambda > 1e12) { converged = true; break; }  // no further decrease possible: at the minimum
    }
  }
  FitResult f = finish_fit(J, r, p, !sigma.empty());
  f.converged = converged;
  return f;
}

}  // namespace fl
