// Statistics shared by both models (docs/integration.md).
#include <catch2/catch.hpp>
#include <cmath>
#include <random>

#include "common/statistics.hpp"

using namespace fl;

namespace {
std::vector<double> ar1(double phi, std::size_t n, unsigned seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> eps(0.0, 1.0);
  std::vector<double> x(n);
  double v = eps(rng) / std::sqrt(1 - phi * phi);  // start in the stationary distribution
  for (auto& xi : x) { v = phi * v + eps(rng); xi = v; }
  return x;
}
}  // namespace

TEST_CASE("running mean and variance match the two-pass values") {
  RunningStats s;
  std::vector<double> v{1e9 + 4, 1e9 + 7, 1e9 + 13, 1e9 + 16};
  for (double x : v) s.add(x);
  CHECK(s.mean() == Approx(1e9 + 10));
  CHECK(s.variance() == Approx(30.0));
  CHECK(s.min() == 1e9 + 4);
  CHECK(s.max() == 1e9 + 16);
}

TEST_CASE("blocking error of AR(1) series equals the analytic standard error of the mean within 15%") {
  for (double phi : {0.5, 0.9, 0.98}) {
    const std::size_t n = 1 << 19;
    auto x = ar1(phi, n, 42);
    BlockingResult b = blocking_error(x);
    // Var(mean) = sigma_x^2 / n * (1 + phi) / (1 - phi), sigma_x^2 = 1 / (1 - phi^2)
    const double exact = std::sqrt(1.0 / (1 - phi * phi) / n * (1 + phi) / (1 - phi));
    INFO("phi=" << phi << " blocking=" << b.error << " exact=" << exact << " level=" << b.level);
    CHECK(b.plateau);
    CHECK(b.error == Approx(exact).epsilon(0.15));
  }
}

TEST_CASE("blocking error of i.i.d. data equals sigma / sqrt(n) within 10%") {
  std::mt19937_64 rng(7);
  std::normal_distribution<double> d(3.0, 2.0);
  std::vector<double> x(100000);
  for (auto& xi : x) xi = d(rng);
  BlockingResult b = blocking_error(x);
  CHECK(b.plateau);
  CHECK(b.error == Approx(2.0 / std::sqrt(100000.0)).epsilon(0.10));
  CHECK(b.mean == Approx(3.0).margin(4 * b.error));
}

TEST_CASE("the error of an AR(1) series' standard deviation equals the analytic one within 15% (the fluctuations of Table III and Eq. 5)") {
  for (double phi : {0.0, 0.9}) {
    const std::size_t n = 1 << 19;
    auto x = ar1(phi, n, 11);
    const FluctuationResult f = fluctuation_error(x);
    // Gaussian AR(1): Var(s^2) = 2 sigma^4 / n (1 + phi^2) / (1 - phi^2), so d(sd) = sigma sqrt((1 + phi^2) / (2 n (1 - phi^2)))
    const double sigma = std::sqrt(1.0 / (1 - phi * phi));
    const double exact = sigma * std::sqrt((1 + phi * phi) / (2.0 * n * (1 - phi * phi)));
    INFO("phi=" << phi << " sd=" << f.sd << " error=" << f.error << " exact=" << exact);
    CHECK(f.plateau);
    CHECK(f.sd == Approx(sigma).margin(4 * exact));
    CHECK(f.error == Approx(exact).epsilon(0.15));
  }
  CHECK_THROWS(fluctuation_error(std::vector<double>{1.0}));
}

TEST_CASE("blocking flags a series too short for its correlation time") {
  auto x = ar1(0.999, 2000, 3);
  BlockingResult b = blocking_error(x);
  CHECK_FALSE(b.plateau);
}

TEST_CASE("transient detection removes the initial bias of a relaxing series") {
  std::mt19937_64 rng(11);
  std::normal_distribution<double> noise(0.0, 1.0);
  const std::size_t n = 20000;
  std::vector<double> x(n);
  for (std::size_t i = 0; i < n; ++i) x[i] = 5.0 * std::exp(-double(i) / 300.0) + noise(rng);
  const std::size_t d = transient_end(x);
  double m_all = 0, m_cut = 0;
  for (std::size_t i = 0; i < n; ++i) m_all += x[i];
  for (std::size_t i = d; i < n; ++i) m_cut += x[i];
  m_all /= n; m_cut /= double(n - d);
  const double sem = 1.0 / std::sqrt(double(n - d));
  INFO("transient end " << d);
  CHECK(std::abs(m_all) > 3 * sem);  // keeping the transient biases the mean ...
  CHECK(std::abs(m_cut) < 3 * sem);  // ... cutting it removes the bias
  CHECK(d < n / 4);                  // without discarding the steady part
  // a stationary series has (almost) no transient
  std::vector<double> s(n);
  for (auto& v : s) v = noise(rng);
  CHECK(transient_end(s) < n / 10);
}

TEST_CASE("top-percentile mean") {
  std::vector<double> v(1000);
  for (int i = 0; i < 1000; ++i) v[i] = i + 1;
  CHECK(top_fraction_mean(v, 0.01) == Approx((991 + 1000) / 2.0));
  CHECK(top_fraction_mean(v, 1.0) == Approx(500.5));
  CHECK_THROWS(top_fraction_mean(v, 0.0));
  CHECK(top_fraction_error(v, 0.01).mean == top_fraction_mean(v, 0.01));
  CHECK_THROWS(top_fraction_error(std::vector<double>{1.0}, 0.01));
  // the caller's blocking analysis of x, reused, gives the excursions the function's own gives
  std::mt19937 rng(3);
  std::normal_distribution<double> g;
  std::vector<double> c(4000);
  double y = 0;
  for (auto& x : c) x = y = 0.9 * y + g(rng);
  const BlockingResult b = blocking_error(c);
  const TopFractionResult own = top_fraction_error(c, 0.01), reused = top_fraction_error(c, 0.01, &b);
  CHECK(own.excursions > 0.0);
  CHECK(reused.excursions == own.excursions);
  CHECK(reused.error == own.error);
}

namespace {
// Over R independent AR(1) series of length n: the scatter of their top-percentile means and the rms
// of the errors each series reports (the scatter is itself known to 1 / sqrt(2 R) = 3.5 % at R = 400).
struct TopScatter { double scatter, estimate, excursions; };
TopScatter top_percentile_scatter(double phi, std::size_t n, std::size_t R = 400) {
  RunningStats t, e2, x;
  for (std::size_t r = 0; r < R; ++r) {
    const TopFractionResult f = top_fraction_error(ar1(phi, n, static_cast<unsigned>(1000 + r)), 0.01);
    t.add(f.mean);
    e2.add(f.error * f.error);
    x.add(f.excursions);
  }
  return {t.stddev(), std::sqrt(e2.mean()), x.mean()};
}
}  // namespace

TEST_CASE("the error of a top-percentile mean equals its scatter over independent series within 15% (Table III's x^{,100})") {
  // uncorrelated at a run's length (2000 samples), and correlated (phi = 0.9: ~19 samples per
  // independent value) when the series holds many independent excursions into its top percentile
  for (auto [phi, n] : {std::pair{0.0, std::size_t{2000}}, std::pair{0.0, std::size_t{1} << 15}, std::pair{0.9, std::size_t{1} << 15}}) {
    const TopScatter s = top_percentile_scatter(phi, n);
    INFO("phi=" << phi << " n=" << n << " scatter=" << s.scatter << " rms error=" << s.estimate);
    CHECK(s.estimate == Approx(s.scatter).epsilon(0.15));
  }
}

TEST_CASE("the error of a top-percentile mean is a lower bound, by at most a third, when the series holds about one independent excursion into it") {
  // phi = 0.9, n = 2000 (a run's mu series: lag-1 autocorrelation 0.83, ~1900 samples): n f / (2 tau) ~ 1
  const TopScatter s = top_percentile_scatter(0.9, 2000);
  INFO("scatter=" << s.scatter << " rms error=" << s.estimate << " excursions=" << s.excursions);
  CHECK(s.estimate < s.scatter);
  CHECK(s.estimate > 0.67 * s.scatter);
  // ~1 excursion (20 values / 19 samples per independent one; blocking's tau of 2000 samples reads low):
  // at the threshold above which the error is reported
  CHECK(s.excursions >= 1.0);
  CHECK(s.excursions < 3.0);
}

TEST_CASE("a series with less than one independent excursion into its top percentile says so, and its error would be low by more than 40%") {
  // phi = 0.99, n = 2000 (a slow run's Phi series: lag-1 autocorrelation 0.99, ~1900 samples)
  const TopScatter slow = top_percentile_scatter(0.99, 2000);
  INFO("scatter=" << slow.scatter << " rms error=" << slow.estimate << " excursions=" << slow.excursions);
  CHECK(slow.excursions < 1.0);
  CHECK(slow.estimate < 0.6 * slow.scatter);
  // uncorrelated: every value in the top percentile is its own excursion
  const TopFractionResult iid = top_fraction_error(ar1(0.0, 2000, 5), 0.01);
  CHECK(iid.excursions == Approx(20.0).epsilon(0.3));
}

TEST_CASE("power-law fit y = y0 + c x^alpha recovers known parameters within its reported errors") {
  const double y0 = 0.1, c = 0.6, alpha = 0.4, sig = 0.002;
  std::vector<double> x;
  for (int i = 0; i < 12; ++i) x.push_back(std::pow(10.0, -5 + 4.0 * i / 11));
  std::mt19937_64 rng(5);
  std::normal_distribution<double> noise(0.0, sig);
  int inside[3] = {0, 0, 0};
  const int reps = 400;
  for (int r = 0; r < reps; ++r) {
    std::vector<double> y, s(x.size(), sig);
    for (double xi : x) y.push_back(y0 + c * std::pow(xi, alpha) + noise(rng));
    FitResult f = fit_power_law(x, y, s);
    REQUIRE(f.converged);
    const double truth[3] = {y0, c, alpha};
    for (int k = 0; k < 3; ++k) {
      if (r == 0) CHECK(std::abs(f.params[k] - truth[k]) < 3 * f.errors[k]);
      if (std::abs(f.params[k] - truth[k]) < f.errors[k]) ++inside[k];
    }
  }
  // the reported one-sigma errors are honest: ~68% coverage
  for (int k = 0; k < 3; ++k) {
    INFO("parameter " << k << " coverage " << double(inside[k]) / reps);
    CHECK(double(inside[k]) / reps == Approx(0.683).margin(0.07));
  }
}

TEST_CASE("fit y = y_inf + d N^-1/2 recovers the large-N limit") {
  std::vector<double> N{256, 500, 1372, 4000, 8000}, y, s;
  std::mt19937_64 rng(9);
  std::normal_distribution<double> noise(0.0, 0.003);
  for (double n : N) { y.push_back(0.1 + 2.3 / std::sqrt(n) + noise(rng)); s.push_back(0.003); }
  FitResult f = fit_inverse_sqrt(N, y, s);
  CHECK(std::abs(f.params[0] - 0.1) < 3 * f.errors[0]);
  CHECK(std::abs(f.params[1] - 2.3) < 3 * f.errors[1]);
  CHECK(f.dof == 3);
}

TEST_CASE("fits reject malformed input") {
  std::vector<double> a{1, 2}, b{1, 2, 3};
  CHECK_THROWS(linear_fit(a, b));
  std::vector<double> xneg{-1, 1, 2}, y{1, 2, 3};
  CHECK_THROWS(fit_power_law(xneg, y));
  CHECK_THROWS(blocking_error(std::vector<double>{1.0}));
}
