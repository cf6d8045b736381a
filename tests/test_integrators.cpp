// Integration layer: convergence orders, energy behaviour, adaptive tolerances (docs/integration.md).
#include <catch2/catch.hpp>
#include <cmath>

#include "common/integrator.hpp"
#include "common/run_loop.hpp"
#include "common/statistics.hpp"
#include "test_systems.hpp"

using namespace fl;
using fl::testing::HarmonicOscillator;

namespace {
double oscillator_error(const std::string& method, double dt, double rtol, double T, long* rhs = nullptr) {
  HarmonicOscillator osc;
  IntegratorOptions opt;
  opt.method = method; opt.dt = dt; opt.rtol = rtol; opt.atol = rtol * 1e-3;
  auto integ = make_integrator(opt);
  std::vector<double> y{1.0, 0.0};
  double t = 0;
  StopRules stop; stop.t_end = T;
  RunResult r = run(osc, *integ, t, y, stop);
  REQUIRE(r.reason == StopReason::EndTime);
  if (rhs) *rhs = r.stats.rhs_evals;
  return std::hypot(y[0] - std::cos(T), y[1] + std::sin(T));
}

double measured_order(const std::string& method, std::vector<double> dts) {
  std::vector<double> lx, ly;
  for (double dt : dts) { lx.push_back(std::log(dt)); ly.push_back(std::log(oscillator_error(method, dt, 0, 10.0))); }
  return linear_fit(lx, ly).params[1];
}
}  // namespace

TEST_CASE("velocity Verlet is second-order accurate on the harmonic oscillator") {
  const double p = measured_order("verlet", {0.1, 0.05, 0.025, 0.0125, 0.00625});
  CHECK(p == Approx(2.0).margin(0.1));
}

TEST_CASE("classic RK4 is fourth-order accurate on the harmonic oscillator") {
  const double p = measured_order("rk4", {0.2, 0.1, 0.05, 0.025, 0.0125});
  CHECK(p == Approx(4.0).margin(0.1));
}

TEST_CASE("Verlet energy error stays bounded over 1e6 steps while RK4 drifts") {
  const double dt = 0.05;
  const long nsteps = 1000000;
  for (std::string method : {"verlet", "rk4"}) {
    HarmonicOscillator osc;
    IntegratorOptions opt; opt.method = method; opt.dt = dt;
    auto integ = make_integrator(opt);
    std::vector<double> y{1.0, 0.0};
    const double E0 = osc.energy(y.data());
    double t = 0, max_first = 0, max_second = 0, at_half = 0;
    Observer obs{dt, [&](double tt, const double* yy) {
      const double dE = std::abs(osc.energy(yy) - E0) / E0;
      if (tt < 0.5 * nsteps * dt) max_first = std::max(max_first, dE); else max_second = std::max(max_second, dE);
      if (std::abs(tt - 0.5 * nsteps * dt) < 0.5 * dt) at_half = osc.energy(yy) - E0;
    }};
    StopRules stop; stop.t_end = nsteps * dt;
    std::vector<Observer> obsv{obs};
    run(osc, *integ, t, y, stop, obsv);
    const double at_end = osc.energy(y.data()) - E0;
    if (method == "verlet") {
      // shadow-Hamiltonian bound: |dE|/E <= (omega dt)^2 / 4, and no growth from the first to the second half
      CHECK(max_first <= 0.25 * dt * dt);
      CHECK(max_second <= 1.01 * max_first);
    } else {
      // RK4 is dissipative on oscillators: energy decays linearly in time (drift, not oscillation)
      CHECK(at_end < 0);
      CHECK(at_end / at_half == Approx(2.0).margin(0.05));
    }
  }
}

TEST_CASE("CVODE and ARKODE global error decreases with rtol and stays within 100 rtol") {
  // Over one period of the oscillator, for rtol in the working range 1e-4 ... 1e-8. (At rtol = 1e-10
  // BDF's error reaches ~90 rtol after one period and ~200 rtol after 10 time units: its global
  // error is not proportional to rtol there; docs/integration.md shows it.)
  for (std::string method : {"cvode-adams", "cvode-bdf", "arkode-erk"}) {
    double prev = 1e300;
    for (double rtol : {1e-4, 1e-6, 1e-8, 1e-10}) {
      long nrhs = 0;
      const double err = oscillator_error(method, 0, rtol, 2 * M_PI, &nrhs);
      INFO(method << " rtol=" << rtol << " err=" << err << " rhs=" << nrhs);
      if (rtol >= 1e-8) CHECK(err < 100 * rtol);
      CHECK(err < prev);
      prev = err;
    }
  }
}

TEST_CASE("unknown integrator names and bad step sizes are rejected") {
  IntegratorOptions opt; opt.method = "euler";
  CHECK_THROWS_WITH(make_integrator(opt), Catch::Contains("unknown integrator"));
  opt.method = "verlet"; opt.dt = -1;
  CHECK_THROWS_AS(make_integrator(opt), std::invalid_argument);
  opt.method = "cvode-bdf"; opt.rtol = 0;
  CHECK_THROWS_AS(make_integrator(opt), std::invalid_argument);
}
