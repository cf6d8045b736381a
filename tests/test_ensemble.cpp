// Ensembles of runs (granular/ensemble.hpp): the per-size table of procedure S with Eq. 13, and
// the fits of a procedure-D sweep (Eqs. 8 and 11), on data with known answers.
#include <catch2/catch.hpp>
#include <cmath>
#include <vector>

#include "granular/ensemble.hpp"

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

TEST_CASE("Eq. 13 fit recovers mu_inf and d from exact data, and refuses sizes without a spread") {
  std::vector<SizeRow> rows;
  for (long N : {256L, 500L, 1372L, 4000L}) rows.push_back({N, 4, 0.091 + 2.87 / std::sqrt(double(N)), 0.01, 0.005, 0.64});
  const Eq13Fit f = fit_eq13(rows);
  REQUIRE(f.ok);
  CHECK(f.mu_inf == Approx(0.091).margin(1e-9));
  CHECK(f.d == Approx(2.87).margin(1e-7));
  CHECK(f.chi2 == Approx(0).margin(1e-12));
  CHECK(f.dof == 2);
  rows[1].samples = 1;
  rows[1].sem = NAN;
  CHECK_FALSE(fit_eq13(rows).ok);
}

TEST_CASE("sweep fits recover the paper's Eq. 8 and Eq. 11 parameters from exact points with I <= 0.01") {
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
