// The run loop: stopping rules and observers that cost nothing when absent.
#include <catch2/catch.hpp>
#include <cmath>

#include "common/integrator.hpp"
#include "common/run_loop.hpp"
#include "test_systems.hpp"

using namespace fl;
using fl::testing::HarmonicOscillator;

TEST_CASE("observers sample at their own interval, including the start and the end") {
  HarmonicOscillator osc;
  IntegratorOptions opt; opt.method = "cvode-adams"; opt.rtol = 1e-9; opt.atol = 1e-12;
  auto integ = make_integrator(opt);
  std::vector<double> y{1, 0};
  double t = 0;
  std::vector<double> ta, tb;
  std::vector<Observer> obs{{0.5, [&](double tt, const double*) { ta.push_back(tt); }},
                            {2.0, [&](double tt, const double* yy) {
                               tb.push_back(tt);
                               CHECK(yy[0] == Approx(std::cos(tt)).margin(1e-6));
                             }}};
  StopRules stop; stop.t_end = 10;
  run(osc, *integ, t, y, stop, obs);
  CHECK(ta.size() == 21);
  CHECK(tb.size() == 6);
  CHECK(tb.back() == Approx(10.0));
}

TEST_CASE("a run that records nothing takes the same adaptive steps as one that records") {
  auto steps_with = [](bool record) {
    HarmonicOscillator osc;
    IntegratorOptions opt; opt.method = "cvode-bdf"; opt.rtol = 1e-8; opt.atol = 1e-10;
    auto integ = make_integrator(opt);
    std::vector<double> y{1, 0};
    double t = 0;
    long samples = 0;
    std::vector<Observer> obs;
    if (record) obs.push_back({0.01, [&](double, const double*) { ++samples; }});
    StopRules stop; stop.t_end = 20;
    return run(osc, *integ, t, y, stop, obs).stats.steps;
  };
  CHECK(steps_with(false) == steps_with(true));
}

TEST_CASE("stopping rules: step limit and predicate") {
  HarmonicOscillator osc;
  IntegratorOptions opt; opt.method = "verlet"; opt.dt = 1e-3;
  {
    auto integ = make_integrator(opt);
    std::vector<double> y{1, 0};
    double t = 0;
    StopRules stop; stop.max_steps = 1234;
    RunResult r = run(osc, *integ, t, y, stop);
    CHECK(r.reason == StopReason::MaxSteps);
    CHECK(r.stats.steps == 1234);
    CHECK(t == Approx(1.234));
  }
  {
    auto integ = make_integrator(opt);
    std::vector<double> y{1, 0};
    double t = 0;
    StopRules stop; stop.t_end = 100;
    stop.until = [](double, const double* yy) { return yy[0] < 0; };  // first quarter period
    stop.until_interval = 1e-3;
    RunResult r = run(osc, *integ, t, y, stop);
    CHECK(r.reason == StopReason::Predicate);
    CHECK(t == Approx(M_PI / 2).margin(1.1e-3));
  }
  {
    auto integ = make_integrator(opt);
    std::vector<double> y{1, 0};
    double t = 0;
    CHECK_THROWS_AS(run(osc, *integ, t, y, StopRules{}), std::invalid_argument);
  }
}
