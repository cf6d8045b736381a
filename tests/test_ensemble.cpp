// Ensembles of runs (granular/observe/ensemble.hpp): the per-size table of procedure S with Eq. 14, and
// the fits of a procedure-D sweep (Eqs. 6 and 11), on data with known answers.
#include <catch2/catch.hpp>
#include <cmath>
#include <random>
#include <vector>

#include "granular/observe/ensemble.hpp"

using namespace fl::granular;

TEST_CASE("per-size table: mean, standard deviation and standard error; ordered samples left out on request") {
  const std::vector<StaticSample> runs{{256, 0.20, 0.64, false}, {256, 0.24, 0.63, false}, {256, 0.53, 0.66, true},
                                       {500, 0.18, 0.64, false}};
  const auto rows = static_by_size(runs, true);
  REQUIRE(rows.size() == 2);
  CHECK(rows[0].N == 256);
  CHECK(rows[0].samples == 2);
  CHECK(rows[0].mean == Approx(0.22));
  CHECK(rows[0].std == Approx(std::sqrt(0.0008)));
  CHECK(rows[0].sem == Approx(0.02));
  CHECK(rows[0].phi_mean == Approx(0.635));
  CHECK(std::isnan(rows[1].std));  // one sample: no spread
  CHECK(static_by_size(runs, false)[0].samples == 3);
}

TEST_CASE("Eq. 14 fit recovers mu_inf and d from exact data, leaving out sizes without a spread") {
  std::vector<SizeRow> rows;
  for (long N : {256L, 500L, 1372L, 4000L}) rows.push_back({N, 4, 0.091 + 2.87 / std::sqrt(double(N)), 0.01, 0.005, 0.64});
  const Eq14Fit f = fit_eq14(rows);
  REQUIRE(f.ok);
  CHECK(f.mu_inf == Approx(0.091).margin(1e-9));
  CHECK(f.d == Approx(2.87).margin(1e-7));
  CHECK(f.chi2 == Approx(0).margin(1e-12));
  CHECK(f.dof == 2);
  // a size with one sample has no error bar: left out, the other three still fit
  rows[1].samples = 1;
  rows[1].sem = NAN;
  rows[1].mean = 9.0;  // (would pull the line far off if it were used)
  const Eq14Fit g = fit_eq14(rows);
  REQUIRE(g.ok);
  CHECK(g.sizes == 3);
  CHECK(g.mu_inf == Approx(0.091).margin(1e-9));
  for (int k : {2, 3}) { rows[k].samples = 1; rows[k].sem = NAN; }
  CHECK_FALSE(fit_eq14(rows).ok);  // one size with a spread is not a fit
}

TEST_CASE("Eq. 14: a size whose samples all fell on one staircase step weighs as delta tau / sqrt(12 n), not infinitely or not at all") {
  std::vector<SizeRow> rows;
  for (long N : {256L, 500L, 1372L, 4000L}) rows.push_back({N, 4, 0.091 + 2.87 / std::sqrt(double(N)), 0.01, 0.005, 0.64});
  rows[3].std = 0;  // four samples on the same step: no measured spread
  rows[3].sem = 0;
  rows[3].mean += 0.004;  // and off the line by less than a step
  CHECK(fit_eq14(rows).sizes == 3);  // without a resolution it cannot be weighed: left out
  for (auto& r : rows) r.resolution = 0.005;
  const Eq14Fit f = fit_eq14(rows);
  REQUIRE(f.ok);
  CHECK(f.sizes == 4);
  // its error 0.005 / sqrt 48 = 0.0007 is 7x smaller than the others' (0.005): the curve goes
  // through it (within 2 of its errors), where without it it would pass 0.004 below
  const double e = 0.005 / std::sqrt(48.0), at4000 = f.mu_inf + f.d / std::sqrt(4000.0);
  INFO("mu_inf " << f.mu_inf << ", d " << f.d << ", curve at N = 4000 " << at4000 << ", point " << rows[3].mean);
  CHECK(std::abs(at4000 - rows[3].mean) < 2 * e);
  CHECK(std::isfinite(f.mu_inf_err));
  CHECK(f.mu_inf_err > 0);
}

TEST_CASE("sweep fits recover the paper's Eq. 6 and Eq. 11 parameters from exact points with I <= 0.01") {
  std::vector<ShearPoint> pts;
  for (double I : {1e-5, 3.2e-5, 1e-4, 3.2e-4, 1e-3, 3.2e-3, 1e-2, 0.1}) {
    const double mu = I > 0.01 ? 9.0 : 0.101 + 0.37 * std::pow(I, 0.38);  // the I > 0.01 point must be ignored
    const double phi = 1.0 / (1.0 / 0.641 + 0.32 * std::pow(I, 0.85));
    pts.push_back({I, mu, 1e-4, phi, 1e-5});
  }
  const SweepFits f = fit_sweep(pts);
  REQUIRE(f.ok);
  CHECK(f.points == 7);
  CHECK(f.mu0 == Approx(0.101).margin(1e-5));
  CHECK(f.alpha == Approx(0.38).margin(1e-4));
  CHECK(f.phi0 == Approx(0.641).margin(1e-6));
  CHECK(f.nu == Approx(0.85).margin(1e-4));
  pts.resize(3);
  CHECK_FALSE(fit_sweep(pts).ok);
}

TEST_CASE("a point's error over packs is the larger of the combined blocking errors and the packs' scatter") {
  // scatter larger than the blocking errors (the ~2x optimism of single runs): the between-pack error wins
  const std::vector<double> v{0.120, 0.124}, e{0.0005, 0.0005};
  const PackMean m = pack_mean(v, e);
  CHECK(m.packs == 2);
  CHECK(m.mean == Approx(0.122));
  CHECK(m.err_blocking == Approx(std::sqrt(2 * 0.0005 * 0.0005) / 2));
  CHECK(m.err_between == Approx(0.002));  // sd 0.002 sqrt(2) over sqrt(2)
  CHECK(m.err == Approx(0.002));
  // agreeing packs: the blocking errors win
  const std::vector<double> v2{0.1220, 0.1221}, e2{0.001, 0.001};
  CHECK(pack_mean(v2, e2).err == Approx(std::sqrt(2e-6) / 2));
  // one pack: its blocking error, no between-pack error
  const std::vector<double> v1{0.3}, e1{0.01};
  CHECK(pack_mean(v1, e1).err == Approx(0.01));
  CHECK(std::isnan(pack_mean(v1, e1).err_between));
}

TEST_CASE("packs that scatter three times their blocking errors give a pooled scatter ratio of three, and a one-pack point's error is scaled by it") {
  // 400 points of 2-4 packs each, each pack's value drawn with an sd 3x the blocking error it reports
  // (errors that differ between packs): the Birge ratio pooled over 799 dof is 3 within ~2.5 % (1 sd)
  std::mt19937_64 rng(7);
  std::normal_distribution<double> g(0, 1);
  std::uniform_real_distribution<double> u(0.5, 2.0);
  ScatterRatio r;
  for (int k = 0; k < 400; ++k) {
    const int n = 2 + k % 3;
    std::vector<double> v, e;
    for (int i = 0; i < n; ++i) {
      e.push_back(1e-4 * u(rng));
      v.push_back(0.64 + 3.0 * e.back() * g(rng));
    }
    r.add(v, e);
  }
  CHECK(r.dof == 134 * 1 + 133 * 2 + 133 * 3);  // n - 1 per point
  CHECK(r.ratio() == Approx(3.0).epsilon(0.05));
  CHECK(r.factor() == r.ratio());
  // packs that agree better than their errors say: the factor stays 1 (errors are never shrunk)
  ScatterRatio tight;
  const std::vector<double> v2{0.6400, 0.6400001}, e2{1e-4, 1e-4};
  tight.add(v2, e2);
  CHECK(tight.ratio() < 0.01);
  CHECK(tight.factor() == 1.0);
  // no point with two packs: nothing measured, factor 1
  ScatterRatio none;
  const std::vector<double> v1{0.3}, e1{0.01};
  none.add(v1, e1);
  CHECK(none.dof == 0);
  CHECK(std::isnan(none.ratio()));
  CHECK(none.factor() == 1.0);
  // a one-pack point takes the scaled blocking error; a two-pack point the larger of that and its scatter
  CHECK(pack_mean(v1, e1, 3.0).err == Approx(0.03));
  const std::vector<double> v3{0.120, 0.124}, e3{0.0005, 0.0005};
  CHECK(pack_mean(v3, e3, 8.0).err == Approx(8.0 * std::sqrt(2 * 0.0005 * 0.0005) / 2));  // 0.0028 > the scatter 0.002
  CHECK(pack_mean(v3, e3, 1.5).err == Approx(0.002));
  CHECK_THROWS(pack_mean(v1, e1, 0.5));
}

namespace {
// Eq. 6 and Eq. 11 points at the paper's seven I <= 0.01 with Gaussian noise of the given errors
std::vector<ShearPoint> noisy_points(std::mt19937_64& rng, double mu_err, double phi_err) {
  std::normal_distribution<double> g(0, 1);
  std::vector<ShearPoint> pts;
  for (double I : {1e-5, 3.2e-5, 1e-4, 3.2e-4, 1e-3, 3.2e-3, 1e-2}) {
    const double mu = 0.101 + 0.40 * std::pow(I, 0.38), phi = 1.0 / (1.0 / 0.6398 + 0.1786 * std::pow(I, 0.39));
    pts.push_back({I, mu + mu_err * g(rng), mu_err, phi + phi_err * g(rng), phi_err});
  }
  return pts;
}
}  // namespace

TEST_CASE("with the exponent fixed at the true one, Eq. 6 and Eq. 11 are linear fits that recover the other two parameters") {
  std::mt19937_64 rng(1);
  auto pts = noisy_points(rng, 0.0, 0.0);
  for (auto& p : pts) { p.mu_err = 1e-3; p.phi_err = 1e-4; }
  const CurveFit m = fit_eq6(pts, 0.01, 0.38), p = fit_eq11(pts, 0.01, 0.39);
  REQUIRE(m.ok);
  REQUIRE(p.ok);
  CHECK(m.exponent_fixed);
  CHECK(m.params[0] == Approx(0.101).margin(1e-12));
  CHECK(m.params[1] == Approx(0.40).margin(1e-11));
  CHECK(m.params[2] == 0.38);
  CHECK(m.errors[2] == 0);
  CHECK(m.dof == 5);
  CHECK(m.chi2 == Approx(0).margin(1e-18));
  CHECK(p.params[0] == Approx(0.6398).margin(1e-12));
  CHECK(p.params[1] == Approx(0.1786).margin(1e-11));
  // three points are enough with the exponent fixed, not for the free fit
  pts.resize(3);
  CHECK(fit_eq6(pts, 0.01, 0.38).ok);
  CHECK_FALSE(fit_eq6(pts, 0.01).ok);
  CHECK_FALSE(fit_eq6(pts, 0.01).why.empty());
}

TEST_CASE("the free fits' errors are the parameters' scatter over noisy replicas, and their correlation matrix is symmetric with a unit diagonal") {
  // 400 replicas of the seven points with the errors of a campaign (2e-3 on mu*, 1e-4 on Phi): the
  // reported errors must match the scatter of the fitted parameters (within the ~7 % sampling error
  // of a standard deviation from 400 draws, plus the small nonlinearity), and chi2 must average dof
  std::mt19937_64 rng(12345);
  const int R = 400;
  std::vector<double> mu0, alpha, phi0, nu;
  double chi2_mu = 0, chi2_phi = 0, err_mu0 = 0, err_alpha = 0, err_phi0 = 0, corr_sum = 0;
  for (int r = 0; r < R; ++r) {
    const auto pts = noisy_points(rng, 2e-3, 1e-4);
    const CurveFit m = fit_eq6(pts), p = fit_eq11(pts);
    REQUIRE(m.ok);
    REQUIRE(p.ok);
    mu0.push_back(m.params[0]); alpha.push_back(m.params[2]);
    phi0.push_back(p.params[0]); nu.push_back(p.params[2]);
    chi2_mu += m.chi2 / R; chi2_phi += p.chi2 / R;
    err_mu0 += m.errors[0] / R; err_alpha += m.errors[2] / R; err_phi0 += p.errors[0] / R;
    corr_sum += m.correlation[0][2] / R;
    for (int i = 0; i < 3; ++i) {
      CHECK(m.correlation[i][i] == 1.0);
      for (int j = 0; j < 3; ++j) {
        CHECK(m.correlation[i][j] == Approx(m.correlation[j][i]));
        CHECK(std::abs(p.correlation[i][j]) <= 1.0 + 1e-12);
      }
    }
  }
  auto sd = [](const std::vector<double>& x) {
    double m = 0, s = 0;
    for (double v : x) m += v / double(x.size());
    for (double v : x) s += (v - m) * (v - m);
    return std::sqrt(s / double(x.size() - 1));
  };
  CHECK(err_mu0 == Approx(sd(mu0)).epsilon(0.2));
  CHECK(err_alpha == Approx(sd(alpha)).epsilon(0.2));
  CHECK(err_phi0 == Approx(sd(phi0)).epsilon(0.2));
  CHECK(chi2_mu == Approx(4.0).epsilon(0.15));  // 7 points, 3 parameters
  CHECK(chi2_phi == Approx(4.0).epsilon(0.15));
  CHECK(corr_sum > 0.5);  // mu*_0 and alpha rise together: a larger alpha lowers c I^alpha, mu*_0 makes up
}

TEST_CASE("chi2 against the true curve averages the number of points; a wrong curve is named by its worst point") {
  std::mt19937_64 rng(7);
  double mean = 0;
  for (int r = 0; r < 400; ++r) {
    const auto pts = noisy_points(rng, 2e-3, 1e-4);
    mean += chi2_eq6(pts, 0.01, 0.101, 0.40, 0.38).chi2 / 400;
  }
  CHECK(mean == Approx(7.0).epsilon(0.12));
  const auto pts = noisy_points(rng, 0.0, 0.0);
  std::vector<ShearPoint> p2 = pts;
  for (auto& p : p2) { p.mu_err = 1e-3; p.phi_err = 1e-4; }
  const CurveChi2 wrong = chi2_eq11(p2, 0.01, 0.6410, 0.1786, 0.39);  // Phi_0 off by 1.2e-3
  CHECK(wrong.points == 7);
  CHECK(wrong.I_worst == 1e-5);  // where Phi is closest to Phi_0, the offset weighs most
  CHECK(wrong.max_abs_z > 10);
  CHECK(chi2_eq11(p2, 0.01, 0.6398, 0.1786, 0.39).chi2 == Approx(0).margin(1e-16));
}
