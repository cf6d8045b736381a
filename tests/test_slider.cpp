// The slider toy model (paper Sec. III.E; docs/slider.md): its physical claims.
#include <catch2/catch.hpp>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>

#include "common/statistics.hpp"
#include "slider/slider_run.hpp"

using namespace fl;
using namespace fl::slider;

namespace {
RunConfig piston(const std::string& profile, double I, double damping = 1.0, int periods = 12) {
  RunConfig c;
  c.profile.kind = profile;
  c.profile.H = 0.1;
  c.profile.lambda = 1.0;
  c.params.drive = Drive::Piston;
  c.I_s = I;
  c.damping = damping;
  c.periods = periods;
  c.transient = 2;
  c.integ.method = "cvode-adams";
  c.integ.rtol = 1e-10;
  c.integ.atol = 1e-12;
  return c;
}
}  // namespace

TEST_CASE("sine profile: mu_S = pi H / lambda") {
  RunConfig c = piston("sine", 1e-2);
  c.params.drive = Drive::Static;
  RunSummary s = run_experiment(c);
  CHECK(std::abs(s.mu_S - M_PI * 0.1) < 1e-9);
  CHECK(s.psi_deg == Approx(std::atan(M_PI * 0.1) * 180 / M_PI));
  // the numerical maximum-slope search agrees (one-harmonic fourier profile = sine)
  c.profile.kind = "fourier";
  c.profile.harmonics = {{1, 1.0, 0.0}};
  RunSummary f = run_experiment(c);
  CHECK(std::abs(f.mu_S - M_PI * 0.1) < 1e-9);
}

TEST_CASE("with Coulomb friction mu0 the static angle is phi0 + psi (stress-dilatancy)") {
  RunConfig c = piston("triangle", 1e-2);
  c.profile.rise_fraction = 0.6;
  c.params.drive = Drive::Static;
  c.params.mu0 = 0.2;
  RunSummary s = run_experiment(c);
  const double psi = std::atan(0.1 / 0.6), phi0 = std::atan(0.2);
  CHECK(s.mu_S == Approx(std::tan(psi + phi0)).epsilon(1e-12));
  CHECK(s.phi_deg == Approx((psi + phi0) * 180 / M_PI).epsilon(1e-12));
}

TEST_CASE("sine: mu_D -> H/lambda at I_s = 1e-3, within 1%, for dampings spanning a factor 10") {
  for (double zeta : {0.05, 0.15, 0.5}) {
    RunSummary s = run_experiment(piston("sine", 1e-3, zeta));
    INFO("damping " << zeta << ": mu_D = " << s.mu_D);
    CHECK(s.mu_D == Approx(0.1).epsilon(0.01));
  }
}

TEST_CASE("sawtooth: mu_D = mu_S = H/lambda in the slow limit, with the exact finite-V correction") {
  // Pushed up the ramp (F_p = W h' + eta s^2 V), free fall t_f = sqrt(2 H M / W) with the piston
  // touching, plastic landing: mu_D = H/lambda + (eta V s^2 / W) (1 - V t_f / lambda).
  for (double I : {1e-4, 1e-3, 1e-2}) {
    RunConfig c = piston("sawtooth", I, 1.0, 8);
    RunSummary s = run_experiment(c);
    const double hp = 0.1, eta = 1.0, V = s.V, tf = std::sqrt(2 * 0.1);
    const double exact = hp + eta * V * (1 + hp * hp) * (1 - V * tf);
    INFO("I_s = " << I);
    CHECK(s.mu_S == Approx(0.1).epsilon(1e-14));
    CHECK(s.mu_D == Approx(exact).epsilon(1e-8));
  }
  // the excess over H/lambda vanishes linearly with V: 0.03 % at I_s = 1e-5
  RunSummary slow = run_experiment(piston("sawtooth", 1e-5, 1.0, 4));
  CHECK(slow.mu_D == Approx(slow.mu_S).epsilon(5e-4));
}

TEST_CASE("triangle: mu_S = H/(r lambda) and mu_D -> H/lambda") {
  for (double r : {0.3, 0.5, 0.8}) {
    RunConfig c = piston("triangle", 1e-3, 0.2);
    c.profile.rise_fraction = r;
    RunSummary s = run_experiment(c);
    INFO("r = " << r << ": mu_D = " << s.mu_D);
    CHECK(s.mu_S == Approx(0.1 / r).epsilon(1e-14));
    CHECK(s.mu_D == Approx(0.1).epsilon(0.01));
    CHECK(s.mu_D < s.mu_S);
  }
}

TEST_CASE("mu_D increases with I_s in the slow regime (I_s <= 1e-2)") {
  double prev = 0;
  for (double I : {1e-4, 3e-4, 1e-3, 3e-3, 1e-2}) {
    RunSummary s = run_experiment(piston("sine", I, 0.5));
    INFO("I_s = " << I << ": mu_D = " << s.mu_D);
    CHECK(s.mu_D > prev);
    prev = s.mu_D;
  }
}

TEST_CASE("at larger I_s the motion changes regime and mu_D is not monotonic") {
  // damping 1: pushed over the crests (I_s = 0.18) -> flying over them (I_s = 0.32, 1)
  RunSummary a = run_experiment(piston("sine", 0.1778, 1.0));
  RunSummary b = run_experiment(piston("sine", 0.3162, 1.0));
  RunSummary c = run_experiment(piston("sine", 1.0, 1.0, 40));
  CHECK(a.fractions.pushed == Approx(1.0));
  CHECK(a.fractions.flight == 0.0);
  CHECK(b.fractions.flight > 0.5);
  CHECK(c.fractions.flight > 0.9);
  CHECK(b.mu_D < a.mu_D);
  CHECK(c.mu_D < b.mu_D);
}

TEST_CASE("too little damping: the object passes crests and mu_D falls below H/lambda") {
  RunSummary s = run_experiment(piston("sine", 0.1, 0.1));
  INFO("mu_D = " << s.mu_D << ", ahead of the piston " << s.fractions.surface);
  CHECK(s.mu_D < 0.1);
  CHECK(s.fractions.surface > 0.9);  // it runs ahead of the piston over many crests
}

TEST_CASE("no net dilatancy: the mean height drift vanishes") {
  for (const char* prof : {"sine", "sawtooth", "triangle"}) {
    for (double I : {1e-3, 1e-2}) {
      RunSummary s = run_experiment(piston(prof, I, 0.5));
      INFO(prof << " I_s = " << I);
      CHECK(std::abs(s.height_drift) < 1e-9);
      CHECK(std::abs(s.mean_height) < 0.05);
    }
  }
}

TEST_CASE("delta_e / (M V^2) scales like 1/I_s for small I_s") {
  std::vector<double> lx, ly;
  for (double I : {1e-4, 2e-4, 5e-4, 1e-3}) {
    RunSummary s = run_experiment(piston("sine", I, 0.5, 6));
    lx.push_back(std::log(I));
    ly.push_back(std::log(s.delta_e_norm));
  }
  FitResult f = linear_fit(lx, ly);
  INFO("log-log slope " << f.params[1]);
  CHECK(f.params[1] == Approx(-1.0).margin(0.1));
}

TEST_CASE("event method: energy residual < 1e-8 relative, and impacts never create energy") {
  for (const char* prof : {"sine", "sawtooth", "triangle"}) {
    for (double I : {1e-3, 1e-2, 0.3}) {
      RunSummary s = run_experiment(piston(prof, I, 0.5));
      INFO(prof << " I_s = " << I << " residual " << s.energy_residual);
      CHECK(std::abs(s.energy_residual) < 1e-8);
      CHECK(s.impact_loss_fraction >= 0);
    }
  }
}

TEST_CASE("soft method converges to the event method as stiffness grows (first order in 1/kappa_s)") {
  const double ref = run_experiment(piston("sine", 1e-2, 1.0, 4)).mu_D;
  std::vector<double> lk, ld;
  for (double k : {1e2, 1e3, 1e4}) {
    RunConfig c = piston("sine", 1e-2, 1.0, 4);
    c.method = "soft";
    c.stiffness = k;
    c.integ.method = "rk4";
    c.dt_given = true;
    c.integ.dt = 2 * M_PI * std::sqrt(1.0 / (k * 10.0)) / 100;  // contact period / 100
    RunSummary s = run_experiment(c);
    INFO("kappa_s = " << k << ": mu_D - mu_D(event) = " << s.mu_D - ref);
    lk.push_back(std::log(k));
    ld.push_back(std::log(std::abs(s.mu_D - ref)));
  }
  CHECK(ld[1] < ld[0]);
  CHECK(ld[2] < ld[1]);
  FitResult f = linear_fit(lk, ld);
  INFO("measured order " << -f.params[1]);
  CHECK(-f.params[1] == Approx(1.0).margin(0.25));
}

TEST_CASE("force drive: arrest below mu_S W, sliding above, runaway is an error") {
  RunConfig c = piston("sine", 1e-2);
  c.params.drive = Drive::Force;
  c.params.F = 0.25;  // < pi H / lambda = 0.314
  RunSummary a = run_experiment(c);
  CHECK(a.arrested);
  c.params.F = 0.4;
  RunSummary b = run_experiment(c);
  CHECK_FALSE(b.arrested);
  CHECK(b.mean_velocity > 0);
  c.params.F = 50;
  c.damping = 0.01;
  CHECK_THROWS_WITH(run_experiment(c), Catch::Contains("runs away"));
}

TEST_CASE("Coulomb friction raises mu_D and keeps the energy balance") {
  RunSummary f0 = run_experiment(piston("sine", 1e-2, 0.5));
  RunConfig c = piston("sine", 1e-2, 0.5);
  c.params.mu0 = 0.1;
  RunSummary f1 = run_experiment(c);
  // friction work per unit distance is mu0 N s |dx| / dx >= mu0 W on the pushed part (about half the path)
  INFO("mu_D without friction " << f0.mu_D << ", with mu0 = 0.1: " << f1.mu_D);
  CHECK(f1.mu_D > f0.mu_D + 0.03);
  CHECK(f1.mu_D < f0.mu_D + 0.1 * 1.2);
  // the residual is integration error: 4e-8 at rtol = 1e-10 (the friction term has a kink at
  // every stop), below 1e-8 at rtol = 1e-12
  c.integ.rtol = 1e-12;
  c.integ.atol = 1e-14;
  RunSummary f2 = run_experiment(c);
  CHECK(std::abs(f2.energy_residual) < 1e-8);
  CHECK(std::abs(f2.energy_residual) < std::abs(f1.energy_residual));
  CHECK(f2.mu_D == Approx(f1.mu_D).epsilon(1e-7));
}

TEST_CASE("a table sampled from a sine reproduces the sine") {
  const std::string path = (std::filesystem::temp_directory_path() / "fl_sine_table.csv").string();
  {
    std::ofstream f(path);
    f << "x,h\n";
    for (int i = 0; i <= 64; ++i) f << i / 64.0 << "," << 0.05 * std::sin(2 * M_PI * i / 64.0) << "\n";
  }
  RunConfig c = piston("table", 1e-2);
  c.profile.table_file = path;
  RunSummary t = run_experiment(c);
  RunSummary s = run_experiment(piston("sine", 1e-2));
  CHECK(t.H == Approx(0.1).epsilon(1e-4));
  CHECK(t.mu_S == Approx(M_PI * 0.1).epsilon(1e-4));
  CHECK(t.mu_D == Approx(s.mu_D).epsilon(1e-3));
  std::filesystem::remove(path);
}

TEST_CASE("bad input gives a clear error") {
  RunConfig c = piston("sine", 1e-2);
  c.profile.H = -1;
  CHECK_THROWS_WITH(run_experiment(c), Catch::Contains("--H"));
  c = piston("zigzag", 1e-2);
  CHECK_THROWS_WITH(run_experiment(c), Catch::Contains("unknown profile"));
  const std::string path = (std::filesystem::temp_directory_path() / "fl_bad_table.csv").string();
  {
    std::ofstream f(path);
    f << "0,0\n0.3,1\n0.6,0.5\n1.0,0.2\n";
  }
  c = piston("table", 1e-2);
  c.profile.table_file = path;
  CHECK_THROWS_WITH(run_experiment(c), Catch::Contains("not periodic"));
  std::filesystem::remove(path);
  c = piston("sine", 1e-2);
  c.params.e = 2;
  CHECK_THROWS_WITH(run_experiment(c), Catch::Contains("--restitution"));
  CHECK_THROWS(parse_harmonics("1:0.5,x"));
}
